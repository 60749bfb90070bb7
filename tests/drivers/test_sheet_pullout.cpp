// A sheet pulled out between two grain layers under a uniform overburden (issue D1,
// DESIGN §2.6), the shipped deck drivers/decks/sheet-pullout-check.toml: σv = 20 kPa
// by a servo wall, δ = 20°, the sheet through both end walls (L = 0.4 m), its head
// guided along the pull. Once the whole interface slides the pull tension is
// T = 2·σv·L·tan δ = 5.823 kN/m; the measured tension fluctuates about it (stick-slip of
// the grain layers), so the test compares its mean over head displacements 8–20 mm,
// where the contacts have reached their Coulomb limit (before, the tension overshoots:
// up to 17 % over 2–5 mm). One packing (seeds 1, 2) must be within D1's 5 % (measured
// 1.0048·T; 1.000–1.021 over ten packings, tests/validation/README.md, which holds the
// spread). The guided head carries none of
// the overburden: the floor bears σv (measured within 0.11 %; checked within 1 %). Of each mean, the grains'
// resistance (sheet.interface_resistance) is all but 0.4 %, the drag of the nodes'
// local damping (their inertia averages out), which can only resist the pull: checked
// ≥ 0 and < 2 %. The sheet's contacts carry Σ Fn = 1.006·2·σv·L (vertical
// equilibrium of a flat sheet: 2·σv·L; the waves of a sheet without bending stiffness
// tilt the normals) and 99 % of them slide: checked within 5 % and above 90 %.
// A physics run: the optimised build only (label "physics").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/timeseries_column.hpp"

using geospar::test::timeseries_column;

namespace {

// The arguments of one run of the shipped deck with the two layers' seeds given.
std::string pullout_run(const std::filesystem::path& h5, int seed_below, int seed_above) {
  return "run " + std::string(GEOSPAR_DECKS) + "/sheet-pullout-check.toml -o " + h5.string() +
         " --quiet --set 'sample[0].clusters.seed=" + std::to_string(seed_below) +
         "' --set 'sample[1].clusters.seed=" + std::to_string(seed_above) + "'";
}

// The sliding mean and peak of T/T_analytic over head displacements 8–20 mm of one run.
struct Sliding {
  double mean = 0.0, peak = 0.0, interface = 0.0;  // interface: the mean grains' resistance
  double normal = 0.0;                             // mean Σ Fn of the sheet's contacts over 2·σv·L
  double sliding = 0.0;                            // mean share of them at the Coulomb limit
};
Sliding slide(const std::filesystem::path& h5) {
  const std::vector<double> tension = timeseries_column(h5, "sheet.pull_tension");
  const std::vector<double> resistance = timeseries_column(h5, "sheet.interface_resistance");
  const std::vector<double> head_x = timeseries_column(h5, "sheet.head_x");
  const std::vector<double> sigma_v = timeseries_column(h5, "top.stress");
  const std::vector<double> floor = timeseries_column(h5, "floor.stress");
  const std::vector<double> normal = timeseries_column(h5, "sheet.interface_normal");
  const std::vector<double> sliding = timeseries_column(h5, "sheet.sliding_fraction");
  const double sigma = 20.0e3, length = 0.4, delta = 20.0 * std::numbers::pi / 180.0;
  const double analytic = 2.0 * sigma * length * std::tan(delta);
  double sum = 0.0, peak = 0.0, interface = 0.0, normal_sum = 0.0, sliding_sum = 0.0, sigma_sum = 0.0;
  double floor_sum = 0.0;
  int rows = 0;
  for (std::size_t k = 0; k < tension.size(); ++k) {
    const double u = -head_x[k];  // the head starts at x = 0 and moves to −x
    if (u < 8e-3 || u > 20e-3) continue;
    sum += tension[k];
    interface += resistance[k];
    normal_sum += normal[k];
    sliding_sum += sliding[k];
    peak = std::max(peak, tension[k]);
    sigma_sum += sigma_v[k];
    floor_sum += floor[k];
    ++rows;
    CHECK(std::abs(sigma_v[k] - sigma) < 0.05 * sigma);  // through the slips (measured: 4.6 % at most) ...
  }
  REQUIRE(-head_x.back() > 20e-3);                            // the run reached 20 mm
  CHECK(std::abs(sigma_sum / rows - sigma) < 0.005 * sigma);  // ... and the servo holds σv on average
  CHECK(std::abs(floor_sum / rows - sigma) < 0.01 * sigma);   // the floor bears it: the head does not
  return {sum / rows / analytic, peak / analytic, interface / rows / analytic,
          normal_sum / rows / (2.0 * sigma * length), sliding_sum / rows};
}

}  // namespace

TEST_CASE("a sheet pulled out under a uniform overburden slides at T = 2·σv·L·tan δ", "[sheets][pullout]") {
  const auto dir = geospar::test::fresh_dir("sheet-pullout");
  const std::filesystem::path h5 = dir / "packing.h5";
  const geospar::test::CommandResult result = geospar::test::run_geospar(pullout_run(h5, 1, 2));
  INFO(result.output);
  REQUIRE(result.status == 0);
  const Sliding s = slide(h5);
  std::printf(
      "seeds 1, 2: mean T / T_analytic = %.4f, peak %.4f, interface resistance %.4f, normal force / 2σvL %.4f, "
      "sliding %.3f\n",
      s.mean, s.peak, s.interface, s.normal, s.sliding);
  CHECK(std::abs(s.mean - 1.0) < 0.05);    // D1: T = 2·σv·L·tan δ within 5 %
  CHECK(s.peak < 1.15);                    // stick-slip peaks, not a second resistance
  CHECK(s.mean - s.interface >= 0.0);      // the nodes' damping resists the pull ...
  CHECK(s.mean - s.interface < 0.02);      // ... by a fraction of a per cent
  CHECK(std::abs(s.normal - 1.0) < 0.05);  // the overburden reaches the sheet: Σ Fn ≈ 2·σv·L (tilted normals add)
  CHECK(s.sliding > 0.9);                  // the whole interface slides
}
