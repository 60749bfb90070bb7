// A sheet pulled out between two grain layers under a uniform overburden (issue D1,
// DESIGN §2.6), the shipped deck drivers/decks/sheet-pullout-check.toml: σv = 20 kPa
// by a servo wall, δ = 30°, the sheet through both end walls (L = 0.4 m). Once the
// interface slides the pull tension is T = 2·σv·L·tan δ = 9.238 kN/m; the measured
// tension fluctuates about it (stick-slip of the grain layers, standard deviation
// about 3 %), so the test compares its mean over head displacements 2–5 mm. That mean
// is one realisation of a chaotic packing: 1.019·T in the optimised build (-march=native),
// 1.076·T in the portable sanitizer build (other rounding, other trajectory). The
// tolerance, 10 %, covers that spread; D1's 5 % is met by the first only.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/timeseries_column.hpp"

using geospar::test::timeseries_column;

namespace {

// The sliding mean and peak of T/T_analytic over head displacements 2–5 mm of one run
// of the shipped deck with the two layers' seeds given.
struct Sliding {
  double mean = 0.0, peak = 0.0;
};
Sliding slide(const std::string& name, int seed_below, int seed_above) {
  const auto dir = geospar::test::fresh_dir("sheet-pullout-" + name);
  const auto h5 = dir / "pullout.h5";
  const geospar::test::CommandResult run = geospar::test::run_geospar(
      "run " + std::string(GEOSPAR_DECKS) + "/sheet-pullout-check.toml -o " + h5.string() +
      " --quiet --set 'sample[0].clusters.seed=" + std::to_string(seed_below) +
      "' --set 'sample[1].clusters.seed=" + std::to_string(seed_above) + "'");
  INFO(run.output);
  REQUIRE(run.status == 0);
  const std::vector<double> tension = timeseries_column(h5, "sheet.pull_tension");
  const std::vector<double> head_x = timeseries_column(h5, "sheet.head_x");
  const std::vector<double> sigma_v = timeseries_column(h5, "top.stress");
  const double sigma = 20.0e3, length = 0.4, delta = 30.0 * std::numbers::pi / 180.0;
  const double analytic = 2.0 * sigma * length * std::tan(delta);
  double sum = 0.0, peak = 0.0;
  int rows = 0;
  for (std::size_t k = 0; k < tension.size(); ++k) {
    const double u = -head_x[k];  // the head starts at x = 0 and moves to −x
    if (u < 2e-3 || u > 5e-3) continue;
    sum += tension[k];
    peak = std::max(peak, tension[k]);
    ++rows;
    CHECK(std::abs(sigma_v[k] - sigma) < 0.02 * sigma);  // the servo holds σv within 2 %
  }
  REQUIRE(rows > 100);  // the run reached 5 mm
  return {sum / rows / analytic, peak / analytic};
}

}  // namespace

TEST_CASE("a sheet pulled out under a uniform overburden slides at T = 2·σv·L·tan δ", "[sheets][pullout]") {
  double sum = 0.0;
  const int packings[3][2] = {{1, 2}, {3, 4}, {5, 6}};
  for (const auto& seeds : packings) {
    const Sliding s = slide("seed" + std::to_string(seeds[0]), seeds[0], seeds[1]);
    INFO("seeds " << seeds[0] << ", " << seeds[1] << ": mean T / T_analytic = " << s.mean << ", peak " << s.peak);
    CHECK(std::abs(s.mean - 1.0) < 0.10);  // one packing: stick-slip scatter
    CHECK(s.peak < 1.2);                   // fluctuations, not a second resistance
    sum += s.mean;
  }
  INFO("mean over the three packings: " << sum / 3.0);
  CHECK(std::abs(sum / 3.0 - 1.0) < 0.05);  // D1's 5 %
}
