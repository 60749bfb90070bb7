// `geospar calibrate` on the small CI sample (tests/drivers/decks/calibrate-small.toml:
// biaxial-small.toml at σ3 = 25 and 50 kPa, one seed): the fit goes exactly through
// two states; the tests run side by side on 2 ranks give the same states as one after
// the other on 1; and the inverse mode (calibrate-inverse-small.toml) steps its
// parameters by the documented rule, stops at the first pass within its tolerance
// (status 0, "target reached", that pass the result), ends with status 1 and "target NOT
// reached" when no pass meets the deck's, and refuses a contact index the biaxial deck
// does not have. Which pass of a search lands where is its trajectory's (one 300-cluster
// sample per σ3 fits c with a standard deviation of 10 kPa between trajectories): the
// tests check the rule and the stop against the passes the search printed, not a pass's
// value.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"

namespace fs = std::filesystem;
using geospar::test::fresh_dir;
using geospar::test::last_line;

namespace {

const std::string small = std::string(GEOSPAR_TEST_DECKS) + "/calibrate-small.toml";
const std::string inverse = std::string(GEOSPAR_TEST_DECKS) + "/calibrate-inverse-small.toml";

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Summary {
  double c = 0.0, phi = 0.0, c_stderr = 0.0, phi_stderr = 0.0;
  int samples = 0;
};

// The last `c_kPa=…` line (under mpirun, a failing status appends mpirun's own lines).
Summary parse_summary(const std::string& output) {
  Summary s;
  const std::size_t at = output.rfind("\nc_kPa=");
  REQUIRE(at != std::string::npos);
  const std::string line = output.substr(at + 1, output.find('\n', at + 1) - at - 1);
  INFO(line);
  REQUIRE(std::sscanf(line.c_str(), "c_kPa=%lf phi_deg=%lf c_stderr_kPa=%lf phi_stderr_deg=%lf samples=%d", &s.c,
                      &s.phi, &s.c_stderr, &s.phi_stderr, &s.samples) == 5);
  return s;
}

// One `iteration k: …` line of the inverse mode.
struct Iteration {
  double friction_deg = 0.0, cohesion_normal_kPa = 0.0, cohesion_shear_kPa = 0.0;
  double c = 0.0, phi = 0.0;
};

std::vector<Iteration> parse_iterations(const std::string& output) {
  std::vector<Iteration> out;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    Iteration it;
    int k = 0;
    double c_err = 0.0, phi_err = 0.0;
    if (std::sscanf(line.c_str(),
                    "iteration %d: friction_deg=%lf cohesion_normal_kPa=%lf cohesion_shear_kPa=%lf → c = %lf ± %lf "
                    "kPa, φ = %lf ± %lf",
                    &k, &it.friction_deg, &it.cohesion_normal_kPa, &it.cohesion_shear_kPa, &it.c, &c_err, &it.phi,
                    &phi_err) == 8)
      out.push_back(it);
  }
  return out;
}

}  // namespace

TEST_CASE("calibrate fits the envelope through its biaxial peaks", "[calibrate]") {
  const fs::path dir = fresh_dir("calibrate");
  const geospar::test::CommandResult r = geospar::test::run_geospar("calibrate " + small + " -o " + dir.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  const Summary m = parse_summary(r.output);
  CHECK(m.samples == 2);
  // Two states define the line exactly: t = a + b·s through (s1, t1) and (s2, t2).
  std::ifstream csv(dir / "states.csv");
  std::string header, line;
  std::getline(csv, header);
  std::vector<std::pair<double, double>> st;  // (s, t) in kPa
  while (std::getline(csv, line)) {
    double sigma3 = 0.0, seed = 0.0, sigma1 = 0.0;
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf", &sigma3, &seed, &sigma1) == 3);
    st.emplace_back(0.5 * (sigma1 + sigma3), 0.5 * (sigma1 - sigma3));
  }
  REQUIRE(st.size() == 2);
  const double b = (st[1].second - st[0].second) / (st[1].first - st[0].first);
  const double a = st[0].second - b * st[0].first;
  const double phi = std::asin(b);
  CHECK(m.phi == Approx(phi * 180.0 / M_PI).epsilon(1e-3));
  CHECK(m.c == Approx(a / std::cos(phi)).margin(0.01));
  CHECK(fs::exists(dir / "sigma3-25-seed-1.h5"));
  CHECK(fs::exists(dir / "sigma3-50-seed-1.h5"));

  {  // On 2 ranks each test runs on one rank, side by side, with the same states.
    const fs::path two = fresh_dir("calibrate-2");
    const geospar::test::CommandResult r2 = geospar::test::run_geospar("calibrate " + small + " -o " + two.string(), 2);
    INFO(r2.output);
    REQUIRE(r2.status == 0);
    CHECK_THAT(r2.output, Catch::Matchers::Contains("test 1/2 (σ3 = 25 kPa, seed 1) on 1 rank(s)"));
    CHECK_THAT(r2.output, Catch::Matchers::Contains("test 2/2 (σ3 = 50 kPa, seed 1) on 1 rank(s)"));
    CHECK(read_text(two / "states.csv") == read_text(dir / "states.csv"));
    CHECK(last_line(r2.output) == last_line(r.output));
  }
}

TEST_CASE("inverse calibration stops at the first pass within its tolerance and says so", "[calibrate][inverse]") {
  // Whether a search on this sample reaches a target is its trajectory's, not the search's:
  // one 300-cluster sample per σ3 fits c with a scatter far beyond a useful tolerance. Pass
  // 0 (the deck's grains, μ = 38.7°, no cohesion) gave c from −22.2 to +21.2 kPa (standard
  // deviation 10 kPa) and φ from 31.5° to 53.4° over 20 runs of the same deck whose ks
  // differed in its last bits (25000·(1 + k·4·10⁻¹²) kPa, k = 0…19: what a kernel's
  // reordered arithmetic does too), and the search for c = 20 ± 4 kPa, which this test
  // asked, missed it in 3 passes in 7 of those 20 (one of them within it at pass 0). So the
  // stop is tested on the search's own passes: without a tolerance (0.001 kPa) the search
  // for c = 20 kPa runs its two passes and ends "NOT reached" (status 1); the same search
  // with the tolerance midway between the two passes' errors, which runs the same passes
  // bitwise (the same binary and deck), must stop at the closer one: after 2 passes when
  // the step brought c nearer the target (14 of the 20), else after 1 (with the tolerance
  // just above pass 0's error), with status 0, "target reached" and that pass as the
  // summary. φ is left free (39 ± 90°: μ never moves).
  const double target_c = 20.0, target_phi = 39.0, phi_tolerance = 90.0;
  const auto search = [&](const std::string& name, double c_tolerance) {
    char sets[320];
    std::snprintf(sets, sizeof sets,
                  " --set calibration.inverse.target_c_kPa=%g --set calibration.inverse.target_phi_deg=%g --set "
                  "calibration.inverse.c_tolerance_kPa=%.17g --set calibration.inverse.phi_tolerance_deg=%g --set "
                  "calibration.inverse.max_iterations=2",
                  target_c, target_phi, c_tolerance, phi_tolerance);
    return geospar::test::run_geospar("calibrate " + inverse + " -o " + fresh_dir(name).string() + sets, 2);
  };
  const auto iteration_lines = [](const std::string& output) {
    std::vector<std::string> lines;
    std::istringstream in(output);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("iteration ", 0) == 0) lines.push_back(line);
    return lines;
  };

  const geospar::test::CommandResult free = search("calibrate-inverse-free", 0.001);
  INFO(free.output);
  const std::vector<Iteration> it = parse_iterations(free.output);
  REQUIRE(it.size() == 2);
  CHECK(free.status == 1);
  CHECK_THAT(free.output, Catch::Matchers::Contains("target NOT reached after 2 iteration(s)"));
  CHECK(it[0].friction_deg == Approx(38.7));
  CHECK(it[0].cohesion_normal_kPa == 0.0);
  // The first step by the documented rule: μ stays (φ within its tolerance), Cn by the c
  // error over dc/dCn = 0.07, at least 0 (printed values rounded to 0.01).
  CHECK(it[1].friction_deg == Approx(38.7).margin(0.01));
  CHECK(it[1].cohesion_normal_kPa == Approx(std::max((target_c - it[0].c) / 0.07, 0.0)).margin(0.2));
  CHECK(it[1].cohesion_shear_kPa == Approx(0.5 * it[1].cohesion_normal_kPa).epsilon(1e-5));
  // Pass 0 above the target (1 of the 20): the step is clamped at Cn = 0, and pass 1 runs
  // pass 0's parameters again, to its result.
  if (it[1].cohesion_normal_kPa == 0.0) {
    CHECK(it[1].c == it[0].c);
    CHECK(it[1].phi == it[0].phi);
  }

  // The errors are known to the printed 0.01: a tolerance between them stays 0.01 clear.
  const double e0 = std::abs(it[0].c - target_c), e1 = std::abs(it[1].c - target_c);
  INFO("pass errors |c − c*|: " << e0 << ", " << e1 << " kPa");
  const std::size_t passes = e1 < e0 - 0.02 ? 2 : 1;
  const double tolerance = passes == 2 ? 0.5 * (e0 + e1) : e0 + 0.01;
  const geospar::test::CommandResult reach = search("calibrate-inverse-reach", tolerance);
  INFO(reach.output);
  CHECK(reach.status == 0);
  CHECK_THAT(reach.output,
             Catch::Matchers::Contains("target reached after " + std::to_string(passes) + " iteration(s)"));
  const std::vector<std::string> free_lines = iteration_lines(free.output), reach_lines = iteration_lines(reach.output);
  REQUIRE(reach_lines.size() == passes);
  for (std::size_t k = 0; k < passes; ++k) CHECK(reach_lines[k] == free_lines[k]);
  const Summary m = parse_summary(reach.output);
  CHECK(m.c == Approx(it[passes - 1].c).margin(0.01));
  CHECK(m.phi == Approx(it[passes - 1].phi).margin(0.01));
  CHECK(std::abs(m.c - target_c) <= tolerance);
}

TEST_CASE("inverse calibration steps μ and Cn by the secant rule and fails when it cannot meet the target",
          "[calibrate][inverse]") {
  // The deck's target (c = 10 ± 0.1 kPa, φ = 45 ± 0.1°) lies within this sample's range,
  // but its tolerances are far below the scatter of one pass's fit (c: standard deviation
  // 10 kPa, φ: 6°, over 20 trajectories of this deck; see the test above), so no pass lands
  // within both but by a chance of ~10⁻⁴ per pass: the search must end at max_iterations
  // = 3 with the documented failure, status 1, "target NOT reached". (With the tolerances
  // it had, ±1 kPa and ±0.5°, 3 of 20 trajectories came within one of them in a pass.)
  const fs::path dir = fresh_dir("calibrate-inverse");
  const geospar::test::CommandResult r = geospar::test::run_geospar("calibrate " + inverse + " -o " + dir.string(), 2);
  INFO(r.output);
  const std::vector<Iteration> it = parse_iterations(r.output);
  REQUIRE(it.size() == 3);
  const double target_c = 10.0, target_phi = 45.0, c_tolerance = 0.1, phi_tolerance = 0.1;
  // The deck's grain contacts: μ = 38.7°, no cohesion.
  CHECK(it[0].friction_deg == Approx(38.7));
  CHECK(it[0].cohesion_normal_kPa == 0.0);
  // First step: slopes dφ/dμ = 1, dc/dCn = 0.07, the μ step within ±10°, Cn ≥ 0, each only
  // while its measure is out of tolerance (printed values are rounded to 0.01).
  if (std::abs(it[0].phi - target_phi) > phi_tolerance)
    CHECK(it[1].friction_deg == Approx(38.7 + std::clamp(target_phi - it[0].phi, -10.0, 10.0)).margin(0.01));
  if (std::abs(it[0].c - target_c) > c_tolerance)
    CHECK(it[1].cohesion_normal_kPa == Approx(std::max((target_c - it[0].c) / 0.07, 0.0)).margin(0.2));
  CHECK(it[1].cohesion_shear_kPa == Approx(0.5 * it[1].cohesion_normal_kPa).epsilon(1e-5));
  // Second step: each pair's secant when positive, else the previous slope. The printed
  // φ and c (to 0.01) carry a rounding of 0.01 into each difference, which a small secant
  // magnifies: the margins add that share of the step.
  const double d_phi = it[1].phi - it[0].phi, d_c = it[1].c - it[0].c;
  const double s_phi = d_phi / (it[1].friction_deg - it[0].friction_deg);
  const double s_c = d_c / (it[1].cohesion_normal_kPa - it[0].cohesion_normal_kPa);
  const double phi_step = std::clamp((target_phi - it[1].phi) / (s_phi > 0.0 ? s_phi : 1.0), -10.0, 10.0);
  const double c_step = (target_c - it[1].c) / (s_c > 0.0 ? s_c : 0.07);
  const double phi_rounding = s_phi > 0.0 ? std::abs(phi_step) * 0.01 / std::abs(d_phi) : 0.0;
  const double c_rounding = s_c > 0.0 ? std::abs(c_step) * 0.01 / std::abs(d_c) : 0.0;
  if (std::abs(it[1].phi - target_phi) > phi_tolerance)
    CHECK(it[2].friction_deg == Approx(it[1].friction_deg + phi_step).margin(0.1 + phi_rounding));
  if (std::abs(it[1].c - target_c) > c_tolerance)
    CHECK(it[2].cohesion_normal_kPa ==
          Approx(std::max(it[1].cohesion_normal_kPa + c_step, 0.0)).margin(2.0 + c_rounding));
  // The outcome: the documented failure, with the last pass as the summary.
  const Summary m = parse_summary(r.output);
  CHECK(m.c == Approx(it.back().c).margin(0.01));
  CHECK(m.phi == Approx(it.back().phi).margin(0.01));
  for (const Iteration& pass : it)
    CHECK_FALSE((std::abs(pass.phi - target_phi) <= phi_tolerance && std::abs(pass.c - target_c) <= c_tolerance));
  CHECK(r.status == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("target NOT reached after 3 iteration(s)"));
}

TEST_CASE("inverse calibration refuses a contact the biaxial deck does not have", "[calibrate][inverse]") {
  const fs::path dir = fresh_dir("calibrate-inverse-error");
  const geospar::test::CommandResult r = geospar::test::run_geospar("calibrate " + inverse + " -o " + dir.string() +
                                                                    " --set calibration.inverse.contact=7");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Matchers::Contains("calibration.inverse.contact"));
  CHECK_THAT(r.output, Catch::Matchers::Contains("has 2 [[contacts]] entries"));
}
