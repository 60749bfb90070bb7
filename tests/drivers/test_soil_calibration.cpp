// The shipped soils (drivers/decks/soils/sand.toml and silt.toml) calibrated at a reduced
// size (tests/drivers/decks/calibrate-*-reduced.toml: three samples, σ3 = 25, 50 and
// 100 kPa, one seed; 1000 clusters of the sand sheared to 6 % of axial strain, 2000 of
// the silt to 10 %) against the paper's Table 1 (sand c = 0, φ = 41°; sandy silt c =
// 13 kPa, φ = 34°): the samples' peaks against Table 1's envelope at their σ3, on average
// and each, and the fitted envelope within the scatter of three samples' fits between
// packings (the bounds and the measured scatter they come from: over the tests below;
// the shipped calibrations, 4000 clusters × 3 seeds, are in tests/validation/README.md,
// "Calibration"). Each sample is compacted again at the friction the search proposes
// until its bulk porosity is the soil's (0.180 for both) within ±0.0025, at most 6
// times: states.csv reports it, and it is checked within the soil's tolerance ±0.005
// (the nearest compaction is kept when none lies within the search's band). The porosity
// of the box the walls closed to is also reported, looser by the bands along the walls:
// within 0.17–0.21. A physics run: the optimised build only (label "physics").
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"

namespace fs = std::filesystem;

namespace {

struct Envelope {
  double c_kPa = 0.0, phi_deg = 0.0;
  std::vector<std::pair<double, double>> peaks;  // (σ3, peak σ1) of each sample, kPa
};

Envelope calibrate(const std::string& soil, double soil_porosity) {
  const fs::path dir = geospar::test::fresh_dir("soil-calibration-" + soil);
  const std::string deck = std::string(GEOSPAR_TEST_DECKS) + "/calibrate-" + soil + "-reduced.toml";
  // Three ranks for the three tests: all side by side, none left to run alone at the end
  // (a calibration's results do not depend on its rank count).
  const std::string out = geospar::test::run_geospar_ok("calibrate " + deck + " -o " + (dir / "cal").string(), 3);
  const std::string last = geospar::test::last_line(out);
  INFO(last);
  Envelope e;
  REQUIRE(std::sscanf(last.c_str(), "c_kPa=%lf phi_deg=%lf", &e.c_kPa, &e.phi_deg) == 2);
  std::ifstream states(dir / "cal" / "states.csv");
  std::string line;
  std::getline(states, line);  // header: sigma3_kPa,seed,peak_sigma1_kPa,peak_axial_strain,end_sigma1_kPa,porosity,
                               // inertial_number,raw_peak_sigma1_kPa,bulk_porosity
  int rows = 0;
  while (std::getline(states, line)) {
    double sigma3 = 0.0, seed = 0.0, peak = 0.0, strain = 0.0, end = 0.0, porosity = 0.0, inertial = 0.0, raw = 0.0,
           bulk = 0.0;
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &sigma3, &seed, &peak, &strain, &end,
                        &porosity, &inertial, &raw, &bulk) == 9);
    INFO("σ3 = " << sigma3 << " kPa: porosity " << porosity << ", bulk " << bulk);
    CHECK(bulk == Approx(soil_porosity).margin(0.005));
    CHECK(porosity > 0.17);
    CHECK(porosity < 0.21);
    e.peaks.emplace_back(sigma3, peak);
    ++rows;
  }
  CHECK(rows == 3);
  return e;
}

// The peaks against Table 1's envelope σ1 = σ3·Kp + 2·c·√Kp, Kp = (1 + sin φ)/(1 − sin φ), at
// each sample's σ3, and the fit against Table 1's c and φ. Why these bounds: a fit through
// three samples of one seed is its packings' (its c is the intercept of a line
// extrapolated from s ≥ 70 kPa to 0). The sand's on seeds 1, 2, 3 gave c = 0.41, −14.5,
// −1.61 kPa and φ = 41.82°, 47.46°, 41.15° (seed 2's sample at σ3 = 100 kPa peaked 23 %
// above Table 1, its sample at 50 kPa 12 % below), the silt's c = 9.75, 12.18, 10.65 kPa
// and φ = 35.26°, 33.13°, 34.13°, so c ± 5 kPa and φ ± 3° (this test's bounds until then)
// held on seed 1 by luck for the sand. Three seeds of each soil would take 10 min instead
// of 3, so one seed stays, and: the mean over the three samples of σ1/σ1(Table 1) − 1
// within ±12 % (measured −4.8 % to +5.3 % over those six calibrations, a standard
// deviation of ~4 % for a mean of three; 12 % is what about 2.5° of φ does to Kp, so
// a change of physics of that size fails); each sample within ±35 % (the worst seen
// +23.4 %, one sample's standard deviation 8 %); and the fit within ±8° and ±20 kPa (the
// worst seen 6.5° and 14.5 kPa off, both sand seed 2), against gross errors of the fit.
void check_against_table1(const Envelope& e, double c_kPa, double phi_deg) {
  const double sin_phi = std::sin(phi_deg * M_PI / 180.0), kp = (1.0 + sin_phi) / (1.0 - sin_phi);
  double mean = 0.0;
  for (const auto& [sigma3, peak] : e.peaks) {
    const double table = sigma3 * kp + 2.0 * c_kPa * std::sqrt(kp);
    INFO("σ3 = " << sigma3 << " kPa: peak σ1 " << peak << " kPa, Table 1's " << table << " kPa");
    CHECK(std::abs(peak / table - 1.0) < 0.35);
    mean += (peak / table - 1.0) / static_cast<double>(e.peaks.size());
  }
  INFO("fit: c = " << e.c_kPa << " kPa, φ = " << e.phi_deg << "°; peaks against Table 1's: " << 100.0 * mean
                   << " % on average");
  CHECK(std::abs(mean) < 0.12);
  CHECK(e.phi_deg == Approx(phi_deg).margin(8.0));
  CHECK(e.c_kPa == Approx(c_kPa).margin(20.0));
}

}  // namespace

TEST_CASE("the shipped sand calibrated small gives Table 1's sand", "[calibrate][soil]") {
  check_against_table1(calibrate("sand", 0.180), 0.0, 41.0);
}

TEST_CASE("the shipped silt calibrated small gives Table 1's sandy silt", "[calibrate][soil]") {
  check_against_table1(calibrate("silt", 0.180), 13.0, 34.0);
}
