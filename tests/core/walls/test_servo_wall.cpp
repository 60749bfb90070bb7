// A servo-controlled wall brings a packing to its target normal stress (within 1 %).
#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

TEST_CASE("a servo wall brings a packing to its target stress", "[walls]") {
  core::SystemState s;
  test::add_servo_box(s);
  core::Wall& top = s.walls.back();
  top.motion = core::WallMotion::servo;
  top.servo.target_stress = 50.0e3;
  top.servo.gain = 0.3;
  top.servo.max_speed = 0.5;
  core::Engine e = core::serial_engine(std::move(s));
  e.set_time_step(0.3 * e.critical_time_step());
  for (int k = 0; k < 30000; ++k) e.step();
  CHECK(e.diagnostics().wall_contacts > 10);
  CHECK(e.state().walls.back().normal_stress() == Approx(50.0e3).epsilon(0.01));
  // The packing carries the same stress to the bottom wall (no gravity).
  CHECK(e.state().walls.front().normal_stress() == Approx(50.0e3).epsilon(0.01));
}
