// A disc launched sliding (v0, ω = 0) on a frictional wall ends rolling at
// v = 2·v0/3 (I = m r²/2: friction impulse J gives v = v0 − J/m, ω·r = 2J/m).
#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

TEST_CASE("a sliding disc ends rolling at two thirds of its launch speed", "[walls]") {
  core::SystemState s;
  const double kn = 1.0e6;
  const core::ContactParams law{kn, 0.5 * kn, 0.4, 0.0, 0.0};
  // Critical viscous damping of the normal bounce and of the tangential spring, so the
  // disc stays in contact and the stick phase carries no elastic oscillation.
  const double r = 0.01;
  const double mass = 2000.0 * std::numbers::pi * r * r;
  const core::ContactParams wall_law{kn, 0.5 * kn, 0.4, 2.0 * std::sqrt(kn / mass), 2.0 * std::sqrt(kn / mass)};
  const auto m = test::add_materials(s, 2000.0, law, wall_law);
  const double g = 9.81;
  const double v0 = 1.0;
  const double rest = r - mass * g / kn;  // static overlap m·g/kn
  test::add_disc(s, 1, Vec2(0.0, rest), r, m.grain, Vec2(v0, 0.0), 0.0);
  test::add_line_wall(s, 10, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  s.params.gravity = Vec2(0.0, -g);
  s.params.skin = 0.2 * r;
  s.params.dt = 0.05 * std::sqrt(mass / kn);
  core::Engine e = core::serial_engine(std::move(s));
  const core::SystemState& st = e.state();
  // Sliding lasts v0/(3 μ g) ≈ 0.085 s; run well past it.
  const double t_slide = v0 / (3.0 * 0.4 * g);
  while (e.time() < 3.0 * t_slide) e.step();
  const auto k = test::body_index(st, 1);
  CHECK(st.bodies.v[k].x() == Approx(2.0 * v0 / 3.0).epsilon(0.01));
  // Rolling without slip: ω·r = −v.
  CHECK(-st.bodies.omega[k] * r == Approx(st.bodies.v[k].x()).epsilon(0.01));
}
