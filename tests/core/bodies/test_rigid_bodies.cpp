// Rigid bodies of several discs: mass, centroid and inertia by the parallel-axis
// theorem (overlap areas counted whole, as add_body documents), and a free spinning
// body that keeps its momentum and angular momentum with its discs following rigidly.
#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

constexpr double density = 2000.0;

core::DemSystem system_with_grain() {
  core::DemSystem s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  test::add_materials(s, density, law, law);
  return s;
}

// Two discs (radii r and 0.9 r) whose centres are `distance` apart along x.
std::array<core::DiscSpec, 2> pair_of_discs(double r, double distance) {
  return {core::DiscSpec{1, Vec2(0.3, 0.2), r, 0}, core::DiscSpec{2, Vec2(0.3 + distance, 0.2), 0.9 * r, 0}};
}

}  // namespace

TEST_CASE("a two-disc body has the parallel-axis mass properties", "[bodies]") {
  const core::DemSystem s = system_with_grain();
  const double r = 0.01;
  for (const double distance : {1.9 * r, 1.5 * r}) {  // tangent, then overlapping
    const auto discs = pair_of_discs(r, distance);
    const auto p = core::mass_properties(discs, s.table);
    const double m1 = density * std::numbers::pi * r * r;
    const double m2 = density * std::numbers::pi * 0.81 * r * r;
    const double x1 = 0.3;
    const double x2 = 0.3 + distance;
    const double xc = (m1 * x1 + m2 * x2) / (m1 + m2);
    const double inertia = 0.5 * m1 * r * r + 0.5 * m2 * 0.81 * r * r + m1 * (x1 - xc) * (x1 - xc) +
                           m2 * (x2 - xc) * (x2 - xc);
    CHECK(p.mass == Approx(m1 + m2).epsilon(1e-14));
    CHECK(p.centroid.x() == Approx(xc).epsilon(1e-14));
    CHECK(p.centroid.y() == Approx(0.2).epsilon(1e-14));
    CHECK(p.inertia == Approx(inertia).epsilon(1e-12));
  }
}

TEST_CASE("a free spinning two-disc body keeps its momenta and its shape", "[bodies]") {
  core::DemSystem s = system_with_grain();
  const double r = 0.01;
  const auto discs = pair_of_discs(r, 1.9 * r);
  core::add_body(s.bodies, s.discs, 1, discs, s.table);
  s.bodies.v[0] = Vec2(0.05, -0.02);
  s.bodies.omega[0] = 12.0;
  s.params.gravity = Vec2::Zero();
  s.params.skin = 0.002;
  s.params.dt = 1e-5;
  s.prepare();
  const Vec2 x0 = s.bodies.x[0];
  for (int k = 0; k < 20000; ++k) s.step();
  CHECK(s.bodies.v[0] == Vec2(0.05, -0.02));
  CHECK(s.bodies.omega[0] == 12.0);
  CHECK((s.bodies.x[0] - (x0 + 0.2 * Vec2(0.05, -0.02))).norm() < 1e-12);
  CHECK((s.discs.x[1] - s.discs.x[0]).norm() == Approx(1.9 * r).epsilon(1e-12));
  CHECK(s.bodies.theta[0] == Approx(12.0 * 0.2).epsilon(1e-12));
  CHECK(s.diagnostics().disc_contacts == 0);  // discs of one body never touch each other
}
