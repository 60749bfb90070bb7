// The shipped soils (drivers/decks/soils/sand.toml and silt.toml) calibrated at a reduced
// size (tests/drivers/decks/calibrate-*-reduced.toml: three samples, σ3 = 25, 50 and
// 100 kPa, one seed; 1000 clusters of the sand sheared to 6 % of axial strain, 2000 of
// the silt to 10 %) against the paper's Table 1: the sand's peak envelope within 3° of
// φ = 41° and 5 kPa of c = 0, the silt's within 3° of φ = 34° and 5 kPa of c = 13 kPa
// (the shipped calibrations, 4000 clusters × 3 seeds, are in tests/validation/README.md,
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

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"

namespace fs = std::filesystem;

namespace {

struct Envelope {
  double c_kPa = 0.0, phi_deg = 0.0;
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
    ++rows;
  }
  CHECK(rows == 3);
  return e;
}

}  // namespace

TEST_CASE("the shipped sand calibrated small gives Table 1's sand", "[calibrate][soil]") {
  const Envelope e = calibrate("sand", 0.180);
  CHECK(e.phi_deg == Approx(41.0).margin(3.0));
  CHECK(e.c_kPa == Approx(0.0).margin(5.0));
}

TEST_CASE("the shipped silt calibrated small gives Table 1's sandy silt", "[calibrate][soil]") {
  const Envelope e = calibrate("silt", 0.180);
  CHECK(e.phi_deg == Approx(34.0).margin(3.0));
  CHECK(e.c_kPa == Approx(13.0).margin(5.0));
}
