// The limit-equilibrium estimates, frictional and with the bend gain (anchorage_capacity.hpp).
#include "core/anchorage/anchorage_capacity.hpp"

#include <cmath>
#include <numbers>

namespace geospar::core {

double lip_bend_angle(const AnchorageGeometry& g) {
  switch (g.shape) {
    case AnchorageShape::runout:
      return 0.0;
    case AnchorageShape::l_shaped:
      return 0.5 * std::numbers::pi;
    case AnchorageShape::v_shaped:
      return std::atan2(g.trench_depth, 0.5 * g.trench_width);
  }
  return 0.0;
}

double assumed_leg_pressure(const AnchorageGeometry& g, const SoilStresses& soil) {
  const double k0 = 1.0 - std::sin(soil.soil_friction);
  switch (g.shape) {
    case AnchorageShape::runout:
      return 0.0;
    case AnchorageShape::l_shaped:
      return k0;
    case AnchorageShape::v_shaped: {
      const double theta = lip_bend_angle(g);
      return std::cos(theta) * std::cos(theta) + k0 * std::sin(theta) * std::sin(theta);
    }
  }
  return 0.0;
}

AnchorageCapacity frictional_capacity(const AnchorageGeometry& g, const SoilStresses& soil, double friction,
                                      const std::array<double, 2>& leg_pressure, double head_angle) {
  const double H = g.cover_height, L = g.runout_length, D = g.trench_depth, B = g.trench_width;
  const double sigma_mid = soil.unit_weight * (H + 0.5 * D) + soil.surcharge;  // σv at the legs' mid-depth
  AnchorageCapacity c;
  c.runout = 2.0 * (soil.unit_weight * H + soil.surcharge) * L * friction;
  switch (g.shape) {
    case AnchorageShape::runout:
      break;
    case AnchorageShape::l_shaped:
      c.legs = 2.0 * leg_pressure[0] * sigma_mid * D * friction;
      break;
    case AnchorageShape::v_shaped:
      c.legs = 2.0 * std::hypot(D, 0.5 * B) * sigma_mid * (leg_pressure[0] + leg_pressure[1]) * friction;
      break;
  }
  // The lip's gain only: none at the V's apex.
  const double bent = std::exp(friction * lip_bend_angle(g)) * c.legs;
  c.total = (c.runout + c.legs) / std::cos(head_angle);
  c.with_bend_gain = (c.runout + bent) / std::cos(head_angle);
  return c;
}

AnchorageCapacity anchorage_capacity(const AnchorageGeometry& g, const SoilStresses& soil, double tan_delta,
                                     double head_angle) {
  const double k = assumed_leg_pressure(g, soil);
  return frictional_capacity(g, soil, tan_delta, {k, k}, head_angle);
}

}  // namespace geospar::core
