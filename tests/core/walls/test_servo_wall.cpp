// A servo-controlled wall brings a packing to its target normal stress (within 1 %).
#include <random>

#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

TEST_CASE("a servo wall brings a packing to its target stress", "[walls]") {
  core::DemSystem s;
  const double kn = 1.0e7;
  const core::ContactParams law{kn, 0.5 * kn, 0.3, 0.0, 0.0};
  const auto m = test::add_materials(s, 2650.0, law, law);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double width = 0.2;
  int gid = 1;
  for (int iy = 0; iy < 12; ++iy)
    for (int ix = 0; ix < 10; ++ix)
      test::add_disc(s, gid++, Vec2(0.01 + 0.02 * ix, 0.01 + 0.021 * iy), 0.008 + 0.0015 * u(rng), m.grain);
  test::add_line_wall(s, 1000, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  test::add_line_wall(s, 1001, Vec2(0.0, 0.0), Vec2(1.0, 0.0), m.wall);
  test::add_line_wall(s, 1002, Vec2(width, 0.0), Vec2(-1.0, 0.0), m.wall);
  test::add_line_wall(s, 1003, Vec2(0.0, 0.26), Vec2(0.0, -1.0), m.wall);
  s.walls.front().length = width;  // stress on the bottom wall over the box width
  core::Wall& top = s.walls.back();
  top.length = width;
  top.motion = core::WallMotion::servo;
  top.servo.target_stress = 50.0e3;
  top.servo.gain = 0.3;
  top.servo.max_speed = 0.5;
  s.params.gravity = Vec2::Zero();
  s.params.local_damping = 0.5;
  s.params.skin = 0.002;
  s.prepare();
  s.params.dt = 0.3 * s.critical_time_step();
  for (int k = 0; k < 30000; ++k) s.step();
  CHECK(s.diagnostics().wall_contacts > 10);
  CHECK(s.walls.back().normal_stress() == Approx(50.0e3).epsilon(0.01));
  // The packing carries the same stress to the bottom wall (no gravity).
  CHECK(s.walls.front().normal_stress() == Approx(50.0e3).epsilon(0.01));
}
