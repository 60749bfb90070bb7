// The limit-equilibrium estimates, frictional and with the bend gain (anchorage_capacity.hpp).
#include "core/anchorage/anchorage_capacity.hpp"

#include <cmath>
#include <numbers>

namespace geospar::core {

AnchorageCapacity anchorage_capacity(const AnchorageGeometry& g, const SoilStresses& soil, double tan_delta,
                                     double head_angle) {
  const double H = g.cover_height, L = g.runout_length, D = g.trench_depth, B = g.trench_width;
  const double k0 = 1.0 - std::sin(soil.soil_friction);
  const double sigma_mid = soil.unit_weight * (H + 0.5 * D) + soil.surcharge;  // σv at the legs' mid-depth
  const auto gain = [tan_delta](double bend) { return std::exp(tan_delta * bend); };
  AnchorageCapacity c;
  c.runout = 2.0 * (soil.unit_weight * H + soil.surcharge) * L * tan_delta;
  double bent = 0.0;  // the legs' contribution with the bends' gain
  switch (g.shape) {
    case AnchorageShape::runout:
      break;
    case AnchorageShape::l_shaped:
      c.legs = 2.0 * k0 * sigma_mid * D * tan_delta;
      bent = gain(0.5 * std::numbers::pi) * c.legs;
      break;
    case AnchorageShape::v_shaped: {
      const double leg = std::hypot(D, 0.5 * B);
      const double cos_theta = 0.5 * B / leg, sin_theta = D / leg;
      const double sigma_n = sigma_mid * (cos_theta * cos_theta + k0 * sin_theta * sin_theta);
      c.legs = 4.0 * leg * sigma_n * tan_delta;
      bent = gain(std::atan2(sin_theta, cos_theta)) * c.legs;  // the lip only: none at the apex
      break;
    }
  }
  c.total = (c.runout + c.legs) / std::cos(head_angle);
  c.with_bend_gain = (c.runout + bent) / std::cos(head_angle);
  return c;
}

}  // namespace geospar::core
