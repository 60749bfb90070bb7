// The search of a deposit's preparation friction (drivers/preparation_friction.hpp) on
// porosity curves given here: a linear n(φ) is solved by the secant in one proposal,
// one-sided trials halve or double the friction up to the cap or extrapolate the
// secant within those steps, and the search ends when the cap is reached without a
// bracket.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "drivers/preparation_friction.hpp"

using geospar::drivers::best_trial;
using geospar::drivers::FrictionTrial;
using geospar::drivers::next_friction;

namespace {
constexpr double degree = std::numbers::pi / 180.0;
const double cap = 38.7 * degree;
}  // namespace

TEST_CASE("trials on both sides of the target: the secant", "[preparation]") {
  // n = 0.15 + 0.01·φ/° (n = 0.185 at 3.5°), trials at 2° and 10°.
  const auto n = [](double phi) { return 0.15 + 0.01 * phi / degree; };
  const std::vector<FrictionTrial> trials = {{10.0 * degree, n(10.0 * degree)}, {2.0 * degree, n(2.0 * degree)}};
  const auto next = next_friction(trials, 0.185, cap);
  REQUIRE(next);
  CHECK(*next / degree == Approx(3.5).epsilon(1e-12));
}

TEST_CASE("the secant is kept a tenth of the bracket inside it", "[preparation]") {
  // The target almost at the dense trial: the proposal stays 10 % of the span above it.
  const std::vector<FrictionTrial> trials = {{2.0 * degree, 0.1849}, {4.0 * degree, 0.2000}};
  const auto next = next_friction(trials, 0.185, cap);
  REQUIRE(next);
  CHECK(*next / degree == Approx(2.2).epsilon(1e-12));
}

TEST_CASE("noise that inverts the bracket: its midpoint", "[preparation]") {
  const std::vector<FrictionTrial> trials = {{3.0 * degree, 0.1900}, {3.4 * degree, 0.1800}};
  const auto next = next_friction(trials, 0.185, cap);
  REQUIRE(next);
  CHECK(*next / degree == Approx(3.2).epsilon(1e-12));
}

TEST_CASE("one-sided trials halve or double the friction, up to the cap", "[preparation]") {
  CHECK(*next_friction({{10.0 * degree, 0.21}}, 0.185, cap) / degree == Approx(5.0).epsilon(1e-12));
  CHECK(*next_friction({{10.0 * degree, 0.21}, {5.0 * degree, 0.20}}, 0.185, cap) / degree ==
        Approx(2.5).epsilon(1e-12));
  CHECK(*next_friction({{10.0 * degree, 0.17}}, 0.185, cap) / degree == Approx(20.0).epsilon(1e-12));
  CHECK(*next_friction({{30.0 * degree, 0.17}}, 0.185, cap) == cap);
  CHECK_FALSE(next_friction({{30.0 * degree, 0.17}, {cap, 0.18}}, 0.185, cap));  // too dense at the cap
}

TEST_CASE("two trials on one side: the secant extrapolated, within a halving or doubling", "[preparation]") {
  // Both too dense: n rises by 0.0093 over 4°, 0.0026 short at 8° → 8 + 0.0026/0.0093·4 °.
  const auto up = next_friction({{4.0 * degree, 0.1731}, {8.0 * degree, 0.1824}}, 0.185, cap);
  REQUIRE(up);
  CHECK(*up / degree == Approx(8.0 + 0.0026 / 0.0093 * 4.0).epsilon(1e-9));
  // Both too loose, far off: no further than half the nearest's friction.
  const auto down = next_friction({{10.0 * degree, 0.25}, {8.0 * degree, 0.24}}, 0.185, cap);
  REQUIRE(down);
  CHECK(*down / degree == Approx(4.0).epsilon(1e-12));
  // Noise that makes n fall with φ: the extreme trial doubled, as with one trial.
  const auto noisy = next_friction({{4.0 * degree, 0.1800}, {8.0 * degree, 0.1790}}, 0.185, cap);
  REQUIRE(noisy);
  CHECK(*noisy / degree == Approx(16.0).epsilon(1e-12));
}

TEST_CASE("the best trial is the nearest to the target", "[preparation]") {
  const std::vector<FrictionTrial> trials = {{10.0 * degree, 0.21}, {5.0 * degree, 0.176}, {7.0 * degree, 0.192}};
  CHECK(best_trial(trials, 0.185).friction == 7.0 * degree);
}
