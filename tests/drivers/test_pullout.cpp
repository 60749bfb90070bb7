// A coarse simple run-out pulled out (issue A1; tests/drivers/decks/pullout-runout-coarse.toml):
// 480 clusters of the paper's sand, H = 0.15 m of cover over L = 0.5 m, δ = 34°. Its
// anchoring capacity T_max against the frictional estimate T = 2·γ·H·L·tan δ
// (1.69 kN/m) within 15 %, its T_peak (the largest moving mean of T) no higher than T_max and in the output's
// attributes with what ended the pull; the soil's weight on the box and the sheet's clamp against
// γ·(box area) within 2.5 %, the floor alone
// carrying the grains' weight within 1 % (the head is guided, not clamped); the tension in the sheet never negative;
// the head force equal to the tension of the head's element once that element is out of the box (the head is driven at
// constant velocity, so it is in equilibrium with its element alone: no inertia term) within 2 % plus the head node's
// weight; the mechanisms at T_peak in the attributes, the run-out's two face resistances summing to T_peak within
// [0.85, 1.02]; and, on a coarse L with a soil state (decks/pullout-L-soil.toml), the bulk porosity of the foundation,
// the trench's backfill and the cover against the soil's and against the tests' own grid sampler. (A pull-out on two
// ranks is bitwise the one on one rank: test_pullout_ranks.cpp.) A physics run: the optimised build only (label
// "physics").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "core/bodies/polygon.hpp"
#include "tests/drivers/disc_snapshot.hpp"
#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/timeseries_column.hpp"

using geospar::test::timeseries_column;

namespace {

// Every snapshot's element tensions (snapshots 000000, 000001, … until one is missing).
std::vector<double> all_element_tensions(const std::filesystem::path& h5) {
  std::vector<double> all;
  for (int index = 0;; ++index) {
    char path[96];
    std::snprintf(path, sizeof path, "/snapshots/sheet_elements/%06d/tension", index);
    const std::vector<double> values = geospar::test::dataset_values(h5, path);
    if (values.empty()) break;
    all.insert(all.end(), values.begin(), values.end());
  }
  return all;
}

double field(const std::string& line, const std::string& key) {
  const std::size_t at = line.find(key + "=");
  REQUIRE(at != std::string::npos);
  return std::stod(line.substr(at + key.size() + 1));
}

}  // namespace

TEST_CASE("a simple run-out holds T = 2·γ·H·L·tan δ within 15 %", "[pullout]") {
  const auto dir = geospar::test::fresh_dir("pullout-runout");
  const auto h5 = dir / "runout.h5";
  const geospar::test::CommandResult run = geospar::test::run_geospar(
      "pullout " + std::string(GEOSPAR_TEST_DECKS) + "/pullout-runout-coarse.toml -o " + h5.string() + " --quiet");
  INFO(run.output);
  REQUIRE(run.status == 0);
  const std::string result = geospar::test::last_line(run.output);
  const double t_max = field(result, "T_max_kN_per_m"), analytic = field(result, "analytic_kN_per_m");
  // The soil weighs what its unit weight says: before the pull (row 0 and snapshot 0, the
  // same state, at equilibrium) the vertical reactions of the box (floor, frictionless
  // side walls) and of the clamp holding the sheet's head carry the soil and the sheet:
  // γ·(box length × (fill height − sheet thickness)) from the deck, γ = 16.7 kN/m³,
  // 0.6 m × (0.25 − 0.002) m, plus ρA·g·(sheet length), 0.5 kg/m² × 0.5 m. Tolerance
  // 2.5 %: the backfill is weighed from 2·t above the sheet (its clearance at generation)
  // though it settles onto it (−0.8 %), the two levelled surfaces are rough at the grain
  // scale (1 mm of height is 0.4 %), and the rest is the equilibrium's (unbalanced force
  // < 0.02). Measured when written: −1.4 % (−1.37 % and −1.36 % on the two trajectories of T_max's
  // comment below); with the porosity windows 5 % too large, +4.1 %.
  const double soil_weight = 16.7e3 * (0.1 + 0.5) * (0.1 + 0.15 - 0.002), sheet_weight = 0.5 * 9.81 * 0.5;
  const double held = -(timeseries_column(h5, "floor.fy").front() + timeseries_column(h5, "front.fy").front() +
                        timeseries_column(h5, "back.fy").front());
  const std::vector<double> reactions = geospar::test::dataset_values(h5, "/snapshots/sheet_nodes/000000/reaction");
  REQUIRE(!reactions.empty());
  double clamp = 0.0;  // Σ over the nodes of the vertical force that holds them (only the head is held)
  for (std::size_t k = 1; k < reactions.size(); k += 2) clamp += reactions[k];
  INFO("box " << held << " N/m + clamp " << clamp << " N/m against " << soil_weight << " + " << sheet_weight << " N/m");
  CHECK(timeseries_column(h5, "unbalanced_force").front() < 0.02);
  CHECK(held + clamp == Approx(soil_weight + sheet_weight).epsilon(0.025));
  // The head is guided (free across the pull), so it holds none of the overburden: the
  // floor carries the grains' weight Σ m·g (the driver's floor_share) within 1 %, and the
  // head's vertical reaction is the sheet's own weight at most.
  CHECK(std::abs(clamp) <= sheet_weight);
  const double floor_share = field(geospar::test::line_starting(run.output, "geospar pullout: steps="), "floor_share");
  CHECK(floor_share == Approx(1.0).margin(0.01));
  CHECK(analytic == Approx(2.0 * 16.7 * 0.15 * 0.5 * std::tan(34.0 * 3.14159265358979 / 180.0)).epsilon(1e-3));
  // T_max against the frictional estimate, which does not come from this code: the shipped
  // sand run-out gives 0.975 of it (tests/validation/README.md), and this coarse one's
  // T_max, the largest of a tension that fluctuates by about 10 % in stick-slip with 5–10
  // grains over the cover, 0.996 when it was written and 1.026, 1.011 on two trajectories
  // of today's code (ks changed in its last bits: 25000·(1 + k·4·10⁻¹²) kPa, k = 0, 1). So
  // within 15 %: five times the 3 % the trajectories spread over, and 1.5 × the stick-slip's
  // amplitude (a maximum can stand that far above the mean resistance, not farther).
  INFO("T_max / T_analytic = " << t_max / analytic);
  CHECK(std::abs(t_max / analytic - 1.0) < 0.15);
  // T_peak, the largest mean of T over 5 mm of head displacement, is a mean of rows no
  // higher than T_max; the output's attributes hold it (exact; the line's to 4 decimals
  // in kN/m) and what ended the pull, as the result line says.
  const double t_peak = field(result, "T_peak_kN_per_m");
  CHECK(t_peak > 0.0);
  CHECK(t_peak <= t_max);
  CHECK(std::stod(geospar::test::root_attribute(h5, "pullout.T_peak_N_per_m")) * 1e-3 == Approx(t_peak).margin(5e-5));
  CHECK(std::stod(geospar::test::root_attribute(h5, "pullout.T_max_N_per_m")) * 1e-3 == Approx(t_max).margin(5e-5));
  const std::string pull_end = geospar::test::root_attribute(h5, "pullout.pull_end");
  CHECK((pull_end == "peak" || pull_end == "cap"));
  CHECK_THAT(result, Catch::Matchers::Contains("pull_end=" + pull_end));

  // The mechanisms at T_peak (means over its window) are in the attributes, finite. On a
  // run-out the components are the two faces' resistances, the grains' force on the sheet
  // along it; T less them is the sheet nodes' inertia and local damping (α = 0.3 here,
  // in a stick-slip pull). Measured when written: (R_upper + R_lower) / T_peak = 0.928
  // (0.617 + 0.761 kN/m against 1.484), the same as the series' interface_resistance over
  // pull_tension on that window; the faces' normal forces 0.95 and 0.96 of γ·H·L. So
  // within [0.85, 1.02]: twice the measured shortfall below, the 2 % of a noisy mean above
  // (the grains cannot resist more than the head pulls). Resistances read along each element
  // instead of along the run-out (the normal forces on the waving sheet left out) gave 0.79.
  for (const char* name : {"upper_face_resistance_N_per_m", "lower_face_resistance_N_per_m", "face_estimate_N_per_m",
                           "upper_face_normal_N_per_m", "lower_face_normal_N_per_m", "lip_ratio", "lip_gain_estimate",
                           "near_leg_normal_N_per_m", "near_leg_K", "mobilised_friction", "front_wall_on_cover_N_per_m",
                           "components_sum_N_per_m", "components_sum_over_T_peak", "restated_N_per_m"}) {
    INFO(name);
    CHECK(std::isfinite(std::stod(geospar::test::root_attribute(h5, std::string("pullout.mechanisms.") + name))));
  }
  const double upper = std::stod(geospar::test::root_attribute(h5, "pullout.mechanisms.upper_face_resistance_N_per_m"));
  const double lower = std::stod(geospar::test::root_attribute(h5, "pullout.mechanisms.lower_face_resistance_N_per_m"));
  const double explained = (upper + lower) / (t_peak * 1e3);
  INFO("(R_upper + R_lower) / T_peak = " << explained);
  CHECK(upper > 0.0);
  CHECK(lower > 0.0);
  CHECK(explained >= 0.85);
  CHECK(explained <= 1.02);
  CHECK(std::stod(geospar::test::root_attribute(h5, "pullout.mechanisms.components_sum_over_T_peak")) ==
        Approx(explained).epsilon(1e-4));

  const std::vector<double> tensions = all_element_tensions(h5);
  REQUIRE(tensions.size() >= 4 * 25);  // start, the two profile displacements, end × 25 elements
  CHECK(*std::min_element(tensions.begin(), tensions.end()) >= 0.0);
  for (const double t : timeseries_column(h5, "sheet.max_tension")) CHECK(t >= 0.0);

  // Once the head's element is out of the box (head x < −l0) no grain touches it and the
  // driven head is held by that element alone: head force = its tension (its direction
  // is within a few degrees of the pull's) within 2 %, plus the head node's weight.
  const std::vector<double> head = timeseries_column(h5, "sheet.pull_tension");
  const std::vector<double> element = timeseries_column(h5, "sheet.head_element_tension");
  const std::vector<double> head_x = timeseries_column(h5, "sheet.head_x");
  REQUIRE(head.size() == element.size());
  const double element_length = 0.02, node_weight = 0.5 * element_length / 2.0 * 9.81;  // ρA · l0/2 · g, N/m
  int compared = 0;
  for (std::size_t k = 0; k < head.size(); ++k) {
    if (head_x[k] > -element_length - 1e-3) continue;
    CHECK(std::abs(head[k] - element[k]) <= 0.02 * element[k] + node_weight);
    ++compared;
  }
  CHECK(compared > 100);
}

TEST_CASE("a pull-out's deposits reach the soil's porosity, its trench dug in the foundation", "[pullout]") {
  // pullout-L-soil.toml (L = 0.5 m, then a trench D = 0.12 m, B = 0.2 m; s = 0.22 m), one
  // step after equilibrium. The foundation is deposited in the whole box and its trench
  // dug (a foundation deposited around the trench keeps a void under the trench's bottom,
  // which its backfill falls into when the formwork goes: tests/validation/README.md, "The
  // trench excavated"); then the trench is backfilled and levelled at s, and the cover
  // deposited over it, each a deposit of its own. Each deposit's preparation friction is
  // searched from 4.5° until its bulk porosity is the soil's 0.185 within ±0.0025, at most
  // three deposits (the nearest kept). Which deposit lands where is its trajectory's:
  // the trench's window holds about 20 large clusters, and its porosity jumps by up to
  // 0.04 between deposits (0.1747, 0.1987, 0.2157 at 4.5°, 9°, 6.4° on one trajectory).
  // Over three trajectories (today's code, and ks changed in its last bits: 25000·(1 +
  // k·4·10⁻¹²) kPa, k = 1, 2) the kept trench lay within 0.005, +0.006, −0.0103 of 0.185
  // (the driver warns beyond 0.005), the foundation within 0.005, +0.0035, +0.0001, and at
  // equilibrium (formwork out, sheet free) the foundation at +0.0072, the trench at −0.0116. So: the
  // foundation and the cover within ±0.0075 as prepared and ±0.015 at equilibrium (about
  // twice the worst seen), the trench within ±0.02 and ±0.025 (twice its worst, half its
  // jumps): a deposit that misses the soil's porosity by a whole jump still fails (the
  // shipped decks' trenches are checked in the validation record). The trench is dug
  // through the clusters: those across its faces keep their discs outside (`cut`).
  // The driver's measure is checked against the tests' own grid sampler on snapshot 0
  // (the state at equilibrium) in the windows the driver describes — one large-disc
  // diameter, 20 mm, inside the floor, the side walls, the trench's faces and the
  // backfill's bottom (two sheet thicknesses, 4 mm, off the foundation), and below the
  // lowest point of each deposit's surface (the least over columns 40 mm wide of the
  // highest point of its discs; the foundation's round its trench) — within 0.003.
  const auto dir = geospar::test::fresh_dir("pullout-soil");
  const auto h5 = dir / "soil.h5";
  const std::string out = geospar::test::run_geospar_ok(
      "pullout " + std::string(GEOSPAR_TEST_DECKS) + "/pullout-L-soil.toml --steps 1 -o " + h5.string(), 1);
  CHECK_THAT(out, Catch::Matchers::Contains("the soil at equilibrium, bulk porosity (the soil's 0.1850): foundation="));
  const double s = 0.22, L = 0.5, B = 0.2, D = 0.12, W = 0.78, margin = 0.02, clearance = 0.004;
  const geospar::test::Discs start = geospar::test::read_discs(h5, 0);
  const auto box = [](double x0, double x1, double y0, double y1) {
    return geospar::core::Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  };
  const auto reported = [&](const std::string& zone) {
    return std::stod(geospar::test::root_attribute(h5, "pullout.bulk_porosity." + zone));
  };
  // Each deposit's gids, from its report (" gids=<first>-<last>", last excluded).
  const auto gids = [&](const std::string& sample) {
    const std::string report = geospar::test::root_attribute(h5, "sample." + sample);
    const std::size_t at = report.find(" gids=");
    REQUIRE(at != std::string::npos);
    long long first = 0, last = 0;
    REQUIRE(std::sscanf(report.c_str() + at, " gids=%lld-%lld", &first, &last) == 2);
    return std::pair<std::int64_t, std::int64_t>(first, last);
  };
  const auto [trench_first, trench_last] = gids("trench_backfill");
  const auto [cover_first, cover_last] = gids("backfill");
  CHECK(gids("foundation").second == trench_first);
  CHECK(trench_last == cover_first);
  REQUIRE(trench_first < cover_first);
  // The lowest point of a deposit's surface: over columns 40 mm wide from x0, the least of
  // their highest disc points (a disc beyond the first or last column counts in it, as a
  // grain that found its way under the sheet's foot does); the foundation's skips the
  // columns over the trench.
  const auto lowest_surface = [&](std::int64_t gid_lo, std::int64_t gid_hi, double x0, double x1, bool skip_trench) {
    std::map<int, double> top;  // column → its highest disc point
    const int columns = static_cast<int>(std::ceil((x1 - x0) / 0.04 - 1e-9));
    for (const auto& [gid, x] : start.position) {
      if (gid < gid_lo || gid >= gid_hi) continue;
      const double y = x.y() + start.radius.at(gid);
      const int column = std::clamp(static_cast<int>(std::floor((x.x() - x0) / 0.04)), 0, columns - 1);
      top[column] = std::max(top.count(column) ? top[column] : y, y);
    }
    double lowest = 1.0;
    for (const auto& [column, y] : top) {
      const double c0 = x0 + 0.04 * column;
      if (!(skip_trench && c0 < L + B && c0 + 0.04 > L)) lowest = std::min(lowest, y);
    }
    return lowest;
  };
  const double foundation_top = lowest_surface(0, trench_first, 0.0, W, true);
  const double trench_top = lowest_surface(trench_first, trench_last, L + clearance, L + B - clearance, false);
  const double cover_top = lowest_surface(cover_first, cover_last, 0.0, W, false);
  CHECK(foundation_top < s + 0.005);
  CHECK(foundation_top > s - 0.02);
  CHECK(trench_top < s + 0.005);
  CHECK(cover_top < s + 0.15);
  const auto sampled = [&](const geospar::core::Polygon& window, double step = 4e-4) {
    return geospar::test::sampled_porosity(window, start, step);
  };
  // The foundation round its trench: the box without the trench, one margin in from both
  // (the driver's band round the trench's bottom corners is a quarter disc; here a square).
  const double f = foundation_top - margin, b = s - D - margin;
  const geospar::core::Polygon foundation{{{margin, margin},
                                           {W - margin, margin},
                                           {W - margin, f},
                                           {L + B + margin, f},
                                           {L + B + margin, b},
                                           {L - margin, b},
                                           {L - margin, f},
                                           {margin, f}}};
  CHECK(sampled(foundation) == Approx(reported("foundation")).margin(0.003));
  CHECK(
      sampled(box(L + clearance + margin, L + B - clearance - margin, s - D + clearance + margin, trench_top - margin),
              2e-4) == Approx(reported("trench_backfill")).margin(0.003));
  CHECK(sampled(box(margin, W - margin, s + clearance + margin, cover_top - margin)) ==
        Approx(reported("cover")).margin(0.003));
  const auto prepared = [&](const std::string& sample, const std::string& key) {  // "… key=<value> …" of its report
    const std::string report = geospar::test::root_attribute(h5, "sample." + sample);
    const std::size_t at = report.find(" " + key + "=");
    REQUIRE(at != std::string::npos);
    return std::stod(report.substr(at + key.size() + 2));
  };
  CHECK(prepared("foundation", "bulk_porosity") == Approx(0.185).margin(0.0075));
  CHECK(prepared("trench_backfill", "bulk_porosity") == Approx(0.185).margin(0.02));
  CHECK(prepared("backfill", "bulk_porosity") == Approx(0.185).margin(0.0075));
  CHECK(prepared("foundation", "excavated") > 0.0);  // the trench's clusters removed
  CHECK(prepared("foundation", "cut") > 0.0);        // and those across its faces cut
  CHECK(reported("foundation") == Approx(0.185).margin(0.015));
  CHECK(reported("trench_backfill") == Approx(0.185).margin(0.025));
  CHECK(reported("cover") == Approx(0.185).margin(0.015));
}
