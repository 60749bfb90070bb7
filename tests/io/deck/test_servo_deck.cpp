// The servo keys (io/deck/servo_deck.hpp), read alike by [walls.servo], a pull-out's
// [surcharge] and (with the prefix "servo_") the biaxial test's [biaxial]: the target
// stress in Pa or kPa, the gains and the speed cap with the defaults of each kind of
// wall, and a clear error for a missing or out-of-range key.
#include <vector>

#include <catch2/catch.hpp>

#include "io/deck/servo_deck.hpp"
#include "io/deck/system_deck.hpp"

using namespace geospar;
using Catch::Matchers::Contains;

TEST_CASE("a servo table gives the stress in kPa and the gains, with each wall's defaults", "[deck]") {
  io::Deck deck = io::Deck::from_string(R"(
[full]
target_stress_kPa = 20.0
gain = 0.8
integral_gain = 0.01
max_speed = 0.2
[plate]
stress = 5000.0
)",
                                        "servo.toml");
  const core::ServoParams full =
      io::read_servo(deck.root().table("full", ""), "target_stress", io::ServoDefaults{}, "the wall");
  CHECK(full.target_stress == 20.0e3);
  CHECK(full.gain == 0.8);
  CHECK(full.integral_gain == 0.01);
  CHECK(full.max_speed == 0.2);
  const core::ServoParams plate =
      io::read_servo(deck.root().table("plate", ""), "stress", io::ServoDefaults{0.3, 0.0, 0.1}, "the plate");
  CHECK(plate.target_stress == 5000.0);
  CHECK(plate.gain == 0.3);
  CHECK(plate.integral_gain == 0.0);
  CHECK(plate.max_speed == 0.1);
}

TEST_CASE("a servo table without a required key or with a gain out of range is refused", "[deck]") {
  io::Deck deck = io::Deck::from_string(R"(
[no_speed]
target_stress_kPa = 20.0
[wild]
target_stress_kPa = 20.0
integral_gain = 0.5
max_speed = 0.2
)",
                                        "servo.toml");
  CHECK_THROWS_WITH(io::read_servo(deck.root().table("no_speed", ""), "target_stress", {}, "the wall"),
                    Contains("max_speed") && Contains("missing"));
  CHECK_THROWS_WITH(io::read_servo(deck.root().table("wild", ""), "target_stress", {}, "the wall"),
                    Contains("integral_gain") && Contains("[0, 0.1]") && Contains("got 0.5"));
}

TEST_CASE("a table whose servo keys carry a prefix gives the same gains", "[deck]") {
  io::Deck deck = io::Deck::from_string(R"(
[biaxial]
servo_gain = 0.9
servo_max_speed = 0.3
[wild]
servo_gain = 1.5
)",
                                        "servo.toml");
  const core::ServoParams walls = io::read_servo_control(deck.root().table("biaxial", ""), "servo_",
                                                         io::ServoDefaults{0.5, 0.02, 0.5}, "the walls");
  CHECK(walls.target_stress == 0.0);
  CHECK(walls.gain == 0.9);
  CHECK(walls.integral_gain == 0.02);  // the default
  CHECK(walls.max_speed == 0.3);
  CHECK_THROWS_WITH(io::read_servo_control(deck.root().table("wild", ""), "servo_", {}, "the walls"),
                    Contains("servo_gain") && Contains("(0, 1]") && Contains("got 1.5"));
}

TEST_CASE("a [[walls]] servo takes the integral gain io/deck/README.md documents", "[deck]") {
  io::Deck deck = io::Deck::from_string(R"(
kind = "simulation"
[run]
steps = 10
[physics]
gravity = [0.0, 0.0]
skin = 0.001
[[materials]]
name = "grain"
density = 2650.0
[[materials]]
name = "steel"
wall = true
[[contacts]]
pair = ["grain", "grain"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 30.0
[[contacts]]
pair = ["grain", "steel"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 0.0
[[walls]]
name = "top"
point = [0.0, 0.1]
normal = [0.0, -1.0]
material = "steel"
motion = "servo"
[walls.servo]
target_stress_kPa = 20.0
integral_gain = 0.01
max_speed = 0.5
[[lattice]]
material = "grain"
lower = [0.01, 0.01]
upper = [0.05, 0.05]
spacing = 0.01
radius_min = 0.004
radius_max = 0.004
)",
                                        "walls.toml");
  const io::RunSpec spec = io::read_run_spec(deck.root(), "simulation");
  io::check_run_spec(deck.root(), spec);
  const core::SystemState system = io::build_setup(spec).state;
  REQUIRE(system.walls.size() == 1);
  CHECK(system.walls[0].servo.target_stress == 20.0e3);
  CHECK(system.walls[0].servo.gain == 0.5);
  CHECK(system.walls[0].servo.integral_gain == 0.01);
  CHECK(system.walls[0].servo.max_speed == 0.5);
}
