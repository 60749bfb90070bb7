// A soil's state defined once (io/deck/soil_deck.hpp): its values in SI, the samples of its
// material taking their porosity, preparation friction and unit weight from it (the
// deposition's or the compaction's friction by their method), and a sample that gives one
// of them too refused with the place of both.
#include "io/deck/soil_deck.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "io/deck/system_deck.hpp"
#include "tests/io/deck/deck_error_message.hpp"

using geospar::io::Deck;
using geospar::test::message_of;

namespace {

const std::string soil = R"(
kind = "simulation"
[run]
steps = 1
[physics]
skin = 0.001
[[materials]]
name = "sand"
density = 2650.0
[[materials]]
name = "wall"
wall = true
[[contacts]]
pair = ["sand", "sand"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 38.7
[[contacts]]
pair = ["sand", "wall"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 0.0
[soils.sand]
porosity = 0.185
compaction_friction_deg = 10.0
deposition_friction_deg = 4.0
unit_weight_kN_m3 = 16.7
friction_angle_deg = 40.0
cohesion_kPa = -1.0
)";

std::string sample(const std::string& method, const std::string& extra = "") {
  return R"(
[[sample]]
material = "sand"
region = [[0.0, 0.0], [0.2, 0.0], [0.2, 0.2], [0.0, 0.2]]
wall_material = "wall"
[sample.clusters]
radius = 0.004
count = 50
[sample.preparation]
method = ")" +
         method + "\"\n" + extra;
}

double degrees(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

TEST_CASE("a soil's state is read in SI units, and is absent without its table", "[io][deck]") {
  Deck deck = Deck::from_string(soil, "soil.toml");
  const auto state = geospar::io::read_soil_state(deck.root(), "sand");
  REQUIRE(state);
  CHECK(state->porosity == 0.185);
  CHECK(*state->tan_compaction_friction == Approx(std::tan(degrees(10.0))));
  CHECK(*state->tan_deposition_friction == Approx(std::tan(degrees(4.0))));
  CHECK(*state->unit_weight == Approx(16.7e3));
  CHECK(*state->friction_angle == Approx(degrees(40.0)));
  CHECK(*state->cohesion == Approx(-1.0e3));
  CHECK_THAT(state->where, Catch::Matchers::Contains("soil.toml:") && Catch::Matchers::Contains("soils.sand"));
  CHECK_FALSE(geospar::io::read_soil_state(deck.root(), "silt"));
}

TEST_CASE("a sample of the soil's material takes its state", "[io][deck]") {
  for (const auto& [method, friction] : {std::pair{"deposition", 4.0}, std::pair{"compaction", 10.0}}) {
    INFO(method);
    Deck with_gravity =
        Deck::from_string(soil.substr(0, soil.find("[physics]")) + "[physics]\nskin = 0.001\ngravity = [0.0, -9.81]\n" +
                              soil.substr(soil.find("[[materials]]")) + sample(method),
                          "soil.toml");
    const geospar::io::RunSpec spec = geospar::io::read_run_spec(with_gravity.root(), "simulation");
    REQUIRE(spec.samples.size() == 1);
    const geospar::io::SampleSpec& s = spec.samples[0];
    CHECK(s.target_porosity == 0.185);
    CHECK(s.porosity == 0.185);
    CHECK(*s.tan_friction == Approx(std::tan(degrees(friction))));
    CHECK(*s.unit_weight == Approx(16.7e3));
    CHECK(s.friction_trials == 6);  // a deposit's and a servo compaction's friction are searched
  }
}

TEST_CASE("a soil's deposition and compaction trials are counts from 1 to 50", "[io][deck]") {
  for (const std::string key : {"deposition_trials", "compaction_trials"}) {
    INFO(key);
    const auto with = [](const std::string& line) {
      std::string text = soil;
      text.insert(text.find("deposition_friction_deg"), line + "\n");
      return Deck::from_string(text, "soil.toml");
    };
    Deck one = with(key + " = 1");
    const auto state = geospar::io::read_soil_state(one.root(), "sand");
    CHECK((key == "deposition_trials" ? state->deposition_trials : state->compaction_trials) == 1);
    CHECK((key == "deposition_trials" ? state->compaction_trials : state->deposition_trials) == 6);
    for (const std::string bad : {" = 0", " = 51", " = 2.5"}) {
      Deck deck = with(key + bad);
      const std::string message = message_of([&] { geospar::io::read_soil_state(deck.root(), "sand"); });
      INFO(message);
      CHECK_THAT(message, Catch::Matchers::Contains("soils.sand." + key));
    }
  }
}

TEST_CASE("a sample that gives a value of its soil's state is refused, naming both places", "[io][deck]") {
  for (const std::string key : {"porosity = 0.2", "friction_deg = 12.0", "unit_weight_kN_m3 = 17.0"}) {
    Deck deck = Deck::from_string(soil + sample("compaction", key + "\n"), "soil.toml");
    const std::string message = message_of([&] { geospar::io::read_run_spec(deck.root(), "simulation"); });
    INFO(message);
    CHECK_THAT(message, Catch::Matchers::Contains("sample[0].preparation." + key.substr(0, key.find(' '))));
    CHECK_THAT(message, Catch::Matchers::Contains("defined by the soil's state at soil.toml:"));
  }
}
