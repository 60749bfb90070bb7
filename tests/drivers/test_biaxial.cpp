// `geospar biaxial` as a user meets it, on the small CI sample
// (tests/drivers/decks/biaxial-small.toml: 300 clusters with the paper's Table 2 sand
// contacts, σ3 = 50 kPa, frictionless walls, no gravity): the last line reports σ3, the
// peak deviator, its axial strain and the porosity. Checked against references that do
// not come from this code: σ1 = σ3 at the end of the isotropic consolidation and the
// side walls at σ3 while shearing (the servo's target); the porosity the grid measure of
// the consolidated sample gives; the peak's friction angle that of the paper's Table 1
// sand (φ = 41°, c = 0) within this 300-cluster sample's scatter between trajectories.
// Beside them one labelled regression value (the porosity the
// preparation reaches). The run on 2 ranks is bitwise the run on 1 (geospar diff); and
// deck mistakes are refused.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/bodies/polygon.hpp"
#include "tests/drivers/disc_snapshot.hpp"
#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/timeseries_column.hpp"

namespace fs = std::filesystem;
using geospar::test::fresh_dir;
using geospar::test::last_line;
using geospar::test::timeseries_column;

namespace {

const std::string deck = std::string(GEOSPAR_TEST_DECKS) + "/biaxial-small.toml";

}  // namespace

TEST_CASE(
    "the small biaxial test holds σ3, measures its porosity and peaks at the paper's φ, the same on 1 and 2 ranks",
    "[biaxial]") {
  const fs::path dir = fresh_dir("biaxial");
  const geospar::test::CommandResult one =
      geospar::test::run_geospar("biaxial " + deck + " -o " + (dir / "r1.h5").string() + " --quiet");
  INFO(one.output);
  REQUIRE(one.status == 0);
  // The last line, exactly as the issue states it.
  double m[4] = {};
  int chars = 0;
  const std::string line = last_line(one.output);
  INFO(line);
  REQUIRE(std::sscanf(line.c_str(), "sigma3_kPa=%lf peak_q_kPa=%lf peak_axial_strain=%lf porosity=%lf%n", &m[0], &m[1],
                      &m[2], &m[3], &chars) == 4);
  CHECK(static_cast<std::size_t>(chars) == line.size());
  CHECK(m[0] == 50.0);
  const double sigma3_target = 50.0e3;  // Pa
  const fs::path h5 = dir / "r1.h5";
  const std::vector<double> strain = timeseries_column(h5, "axial_strain");
  const std::vector<double> sigma1 = timeseries_column(h5, "sigma1");
  const std::vector<double> sigma3 = timeseries_column(h5, "sigma3");
  CHECK(strain.front() == 0.0);
  CHECK(strain.back() >= 0.1);

  // End of the isotropic consolidation (row 0, the state the shear starts from): every
  // wall at σ3, so σ1 = σ3, within the 1 % the servo is asked to hold.
  CHECK(sigma1.front() == Approx(sigma3_target).epsilon(0.01));
  CHECK(sigma3.front() == Approx(sigma3_target).epsilon(0.01));

  // Shearing: the side walls hold σ3 (the servo's integral term follows the dilation). Its
  // error is noise about the target: over 5 trajectories of this deck (ks changed in its
  // last bits, as below) the mean |σ3 − target| over the rows was 0.13–0.17 %, the worst
  // row 0.50–0.76 %, and 1.015 % at one row in a build without fused multiply-adds
  // (tests/validation/README.md): a bound of 1 % at every row is one trajectory's. So: the
  // mean within 0.5 % (3.5 × the measured), every row within 2 % (twice the worst seen; at
  // servo gain 0.5 instead of 1 the walls strayed 1.8 %, biaxial-small.toml).
  double sigma3_error = 0.0;
  for (std::size_t k = 1; k < sigma3.size(); ++k) {
    INFO("row " << k << ", axial strain " << strain[k]);
    CHECK(sigma3[k] == Approx(sigma3_target).epsilon(0.02));
    sigma3_error += std::abs(sigma3[k] / sigma3_target - 1.0);
  }
  sigma3_error /= static_cast<double>(sigma3.size() - 1);
  INFO("mean |σ3 − target| over the shear rows: " << 100.0 * sigma3_error << " %");
  CHECK(sigma3_error < 0.005);

  // Porosity after consolidation, measured independently of the code: the fraction of a
  // grid of points (spacing 1/20 of the small disc radius, 3 mm) of the box the walls form
  // at row 0 that no disc of snapshot 0 (that same state) covers; the grid's error is
  // ~10⁻³ (the compaction test of test_sample_preparation agrees within 0.01 at a finer
  // grid).
  const double left = timeseries_column(h5, "left.x").front(), right = timeseries_column(h5, "right.x").front();
  const double bottom = timeseries_column(h5, "bottom.y").front(), top = timeseries_column(h5, "top.y").front();
  const geospar::test::Polygon box{{geospar::test::Vec2(left, bottom), geospar::test::Vec2(right, bottom),
                                    geospar::test::Vec2(right, top), geospar::test::Vec2(left, top)}};
  const double sampled = geospar::test::sampled_porosity(box, geospar::test::read_discs(h5, 0), 0.05 * 0.003);
  INFO("porosity: reported " << m[3] << ", sampled " << sampled);
  CHECK(m[3] == Approx(sampled).margin(0.003));
  // Regression value, not a reference: the porosity this deck's preparation (compaction
  // at 50 kPa with 10° preparation friction, 300 clusters of seed 1) reached when it was
  // written (0.1989, and 0.1967 in the sanitizer build; 0.1973–0.1989 over the 5
  // trajectories of the peak's comment below, so ±0.005 is 3 × their spread from it: loose
  // enough for reordered arithmetic). It guards the state of the
  // sample, which sets the peak as much as the contacts do (DESIGN §2.7): a change of the
  // generation, the compaction servo or the settle criterion moves it by more than 0.005.
  CHECK(m[3] == Approx(0.1989).margin(0.005));

  // Peak strength against the paper's Table 1 sand (c = 0, φ = 41°, the target of these
  // Table 2 contacts): sin φ_peak = q / (q + 2·σ3), i.e. q = σ3·(Kp − 1) = 190.7 kPa at
  // σ3 = 50 kPa. The paper's samples had 4000 clusters at a porosity it does not give;
  // this one has 300, whose peak is its trajectory's: 5 runs of this deck whose ks
  // differed in its last bits (25000·(1 + k·4·10⁻¹²) kPa, k = 0…4: what a kernel's
  // reordered arithmetic does too) peaked at q = 177.5–268.6 kPa, φ = 39.8°–46.8° (mean
  // 42.4°, standard deviation 2.7°), at 1.40–5.00 % of axial strain. So φ within ±7° of
  // Table 1's (q in 128–290 kPa; the worst seen, 5.8° off, plus half a deviation): a
  // change of physics that moves this sample's peak farther (friction, rolling, damping,
  // servo) fails; Table 1 itself is checked on the calibrations' several samples
  // (test_soil_calibration.cpp).
  const double q = m[1] * 1e3;
  const double phi_peak_deg = std::asin(q / (q + 2.0 * sigma3_target)) * 180.0 / M_PI;
  INFO("peak q " << m[1] << " kPa: φ = " << phi_peak_deg << "°");
  CHECK(phi_peak_deg == Approx(41.0).margin(7.0));
  // Dense sand peaks at a few per cent of axial strain (1.40–5.00 % over the 5 runs
  // above): after 0.5 %, and before 7.5 %, well before the test's end at 10 %, so that the
  // peak is a peak and not the strain limit.
  CHECK(m[2] > 0.005);
  CHECK(m[2] < 0.075);
  // The peak is the largest mean of the deviator over 0.5 % of axial strain (every step);
  // the line before the last gives the largest single step's deviator. Independently:
  // no row (a step every 0.1 % of strain) lies above that maximum; the mean of the rows
  // over the same window peaks within 5 % of q (five or six rows sample the window's
  // steps, whose noise is ±10–15 %); and the raw maximum lies above q.
  double raw_kPa = 0.0, raw_strain = 0.0, above_percent = 0.0;
  const std::string peak_line =
      geospar::test::line_starting(one.output, "peak: moving mean over 0.5 % of axial strain");
  INFO(peak_line);
  REQUIRE(std::sscanf(peak_line.c_str(),
                      "peak: moving mean over 0.5 %% of axial strain; the largest single step's deviator, %lf kPa at "
                      "%lf, is %lf %% above it",
                      &raw_kPa, &raw_strain, &above_percent) == 3);
  const std::vector<double> deviator = timeseries_column(h5, "deviator");
  CHECK(*std::max_element(deviator.begin(), deviator.end()) <= raw_kPa * 1e3 * (1.0 + 1e-5));  // printed to 6 digits
  CHECK(raw_kPa > m[1]);
  CHECK(above_percent == Approx(100.0 * (raw_kPa / m[1] - 1.0)).margin(0.06));
  double row_mean_peak = 0.0;
  for (std::size_t k = 0; k < strain.size(); ++k) {
    double sum = 0.0;
    int rows = 0;
    for (std::size_t i = 0; i <= k; ++i)
      if (strain[i] >= strain[k] - 0.005) {
        sum += deviator[i];
        ++rows;
      }
    if (strain[k] >= 0.005) row_mean_peak = std::max(row_mean_peak, sum / rows);
  }
  INFO("moving mean of the rows: " << row_mean_peak / 1e3 << " kPa");
  CHECK(row_mean_peak == Approx(q).epsilon(0.05));

  const geospar::test::CommandResult two =
      geospar::test::run_geospar("biaxial " + deck + " -o " + (dir / "r2.h5").string() + " --quiet", 2);
  REQUIRE(two.status == 0);
  const geospar::test::CommandResult diff =
      geospar::test::run_geospar("diff " + (dir / "r1.h5").string() + " " + (dir / "r2.h5").string());
  INFO(diff.output);
  CHECK(diff.status == 0);
}

TEST_CASE("biaxial deck mistakes are refused with the key", "[biaxial][deck]") {
  const fs::path dir = fresh_dir("biaxial-errors");
  struct Case {
    std::string set;
    std::string message;
  };
  const Case cases[] = {
      {"'sample[0].region=[[0.0, 0.0], [0.6, 0.0], [0.3, 0.6]]'", "axis-aligned rectangle"},
      {"sample[0].preparation.method='\"deposition\"'", "\"compaction\" or \"radius-growth\""},
      {"biaxial.wall_material='\"sand\"'", "key 'biaxial.wall_material'"},
      {"biaxial.confining_stress_kPa=-5", "key 'biaxial.confining_stress_kPa'"},
  };
  for (const Case& c : cases) {
    const geospar::test::CommandResult r =
        geospar::test::run_geospar("biaxial " + deck + " -o " + (dir / "out.h5").string() + " --set " + c.set +
                                   " --set 'physics.gravity=[0.0, -9.81]'");
    INFO(c.set << "\n" << r.output);
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Matchers::Contains(c.message));
    CHECK_FALSE(fs::exists(dir / "out.h5"));
  }
}
