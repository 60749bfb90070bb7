// The frictional limit-equilibrium estimate (core/anchorage/anchorage_capacity.hpp)
// against hand-computed values of its formulas.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/anchorage/anchorage_capacity.hpp"

using namespace geospar::core;

namespace {
constexpr double degree = std::numbers::pi / 180.0;
}

TEST_CASE("a run-out holds T = 2·(γH + q)·L·tan δ", "[anchorage]") {
  AnchorageGeometry g;
  g.shape = AnchorageShape::runout;
  g.runout_length = 1.0;
  g.cover_height = 0.3;
  const double tan_delta = std::tan(34.0 * degree);
  const AnchorageCapacity c = anchorage_capacity(g, {16.7e3, 0.0, 41.0 * degree}, tan_delta, 0.0);
  CHECK(c.runout == Approx(2.0 * 16.7e3 * 0.3 * 1.0 * tan_delta));  // 6.758 kN/m
  CHECK(c.legs == 0.0);
  CHECK(c.total == Approx(6758.2).epsilon(1e-4));
  CHECK(c.with_bend_gain == c.total);  // no bend
  // A surcharge adds 2·q·L·tan δ; a head angle divides by cos β.
  const AnchorageCapacity q = anchorage_capacity(g, {16.7e3, 10.0e3, 41.0 * degree}, tan_delta, 20.0 * degree);
  CHECK(q.runout == Approx(c.runout + 2.0 * 10.0e3 * tan_delta));
  CHECK(q.total == Approx(q.runout / std::cos(20.0 * degree)));
}

TEST_CASE("an L-shaped leg adds friction on both faces under the at-rest lateral stress", "[anchorage]") {
  AnchorageGeometry g;  // L = 1, D = 0.5, B = 0.3, H = 0.3
  g.shape = AnchorageShape::l_shaped;
  const double phi = 41.0 * degree, tan_delta = std::tan(34.0 * degree), gamma = 16.7e3;
  const AnchorageCapacity c = anchorage_capacity(g, {gamma, 0.0, phi}, tan_delta, 0.0);
  const double k0 = 1.0 - std::sin(phi);                                       // 0.3439
  CHECK(c.legs == Approx(2.0 * k0 * gamma * (0.3 + 0.25) * 0.5 * tan_delta));  // 2.131 kN/m
  CHECK(c.total == Approx(c.runout + c.legs));
  // The capstan estimate multiplies the leg's tension by e^(tan δ·π/2) at the corner: 2.886×.
  CHECK(c.with_bend_gain == Approx(c.runout + std::exp(tan_delta * std::numbers::pi / 2.0) * c.legs));
  CHECK(std::exp(tan_delta * std::numbers::pi / 2.0) == Approx(2.886).epsilon(1e-3));
}

TEST_CASE("V-shaped legs: normal stress from σv and σh on the inclined faces", "[anchorage]") {
  AnchorageGeometry g;
  g.shape = AnchorageShape::v_shaped;
  const double phi = 41.0 * degree, tan_delta = std::tan(34.0 * degree), gamma = 16.7e3;
  const AnchorageCapacity c = anchorage_capacity(g, {gamma, 0.0, phi}, tan_delta, 0.0);
  const double leg = std::hypot(0.5, 0.15);
  const double theta = std::atan2(0.5, 0.15);  // the faces' inclination
  const double k0 = 1.0 - std::sin(phi);
  const double sigma_v = gamma * (0.3 + 0.25);
  const double sigma_n = sigma_v * std::cos(theta) * std::cos(theta) + k0 * sigma_v * std::sin(theta) * std::sin(theta);
  CHECK(c.legs == Approx(4.0 * leg * sigma_n * tan_delta));
  // The gain of a bend of θ at the trench lip, none at the apex (the sheet presses into
  // the backfill there).
  CHECK(c.with_bend_gain == Approx(c.runout + std::exp(tan_delta * theta) * c.legs));
  // Vertical faces (B → 0) carry the lateral stress only: twice an L's leg of the same depth.
  g.trench_width = 1e-9;
  AnchorageGeometry l = g;
  l.shape = AnchorageShape::l_shaped;
  CHECK(anchorage_capacity(g, {gamma, 0.0, phi}, tan_delta, 0.0).legs ==
        Approx(2.0 * anchorage_capacity(l, {gamma, 0.0, phi}, tan_delta, 0.0).legs));
}

TEST_CASE("the estimate restated with given K and friction reduces to the assumed one", "[anchorage]") {
  AnchorageGeometry g;  // L = 1, D = 0.5, B = 0.3, H = 0.3
  const SoilStresses soil{16.7e3, 2.0e3, 41.0 * degree};
  const double tan_delta = std::tan(34.0 * degree), k0 = 1.0 - std::sin(41.0 * degree);
  for (const AnchorageShape shape : {AnchorageShape::l_shaped, AnchorageShape::v_shaped}) {
    g.shape = shape;
    const double k = assumed_leg_pressure(g, soil);
    const AnchorageCapacity assumed = anchorage_capacity(g, soil, tan_delta, 0.1);
    const AnchorageCapacity restated = frictional_capacity(g, soil, tan_delta, {k, k}, 0.1);
    CHECK(restated.total == Approx(assumed.total));
    CHECK(restated.with_bend_gain == Approx(assumed.with_bend_gain));
  }
  g.shape = AnchorageShape::l_shaped;
  CHECK(assumed_leg_pressure(g, soil) == Approx(k0));
  CHECK(lip_bend_angle(g) == Approx(std::numbers::pi / 2.0));
  g.shape = AnchorageShape::v_shaped;
  const double theta = std::atan(2.0 * 0.5 / 0.3);
  CHECK(lip_bend_angle(g) == Approx(theta));
  CHECK(assumed_leg_pressure(g, soil) ==
        Approx(std::cos(theta) * std::cos(theta) + k0 * std::sin(theta) * std::sin(theta)));
  // Each V leg's K enters alone: the far leg without pressure halves the legs' term.
  const double k = assumed_leg_pressure(g, soil);
  CHECK(frictional_capacity(g, soil, tan_delta, {k, 0.0}, 0.0).legs ==
        Approx(0.5 * frictional_capacity(g, soil, tan_delta, {k, k}, 0.0).legs));
}
