// `geospar biaxial` as a user meets it, on the small CI sample
// (tests/drivers/decks/biaxial-small.toml: 300 sand clusters, σ3 = 50 kPa): the last
// line reports σ3, the peak deviator, its axial strain and the porosity; the peak
// matches the stored reference; the side walls hold σ3 within 1 %; the run on 2
// ranks is bitwise the run on 1 (geospar diff); and deck mistakes are refused.
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"

namespace fs = std::filesystem;

namespace {

const std::string deck = std::string(GEOSPAR_TEST_DECKS) + "/biaxial-small.toml";

// The last line of a command's output.
std::string last_line(const std::string& output) {
  const std::size_t end = output.find_last_not_of('\n');
  const std::size_t begin = output.rfind('\n', end);
  return output.substr(begin == std::string::npos ? 0 : begin + 1,
                       end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("geospar-test-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<double> column(const fs::path& h5, const std::string& name) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const hid_t set = H5Dopen2(file, ("/timeseries/" + name).c_str(), H5P_DEFAULT);
  REQUIRE(set >= 0);
  const hid_t space = H5Dget_space(set);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  REQUIRE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(file);
  return values;
}

}  // namespace

TEST_CASE("the small biaxial test reports its peak, as stored, the same on 1 and 2 ranks", "[biaxial]") {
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
  // Reference of this deck (measured when the test was written, 1 and 2 ranks alike):
  // peak q = 230.775 kPa at ε1 = 0.0282, porosity 0.1993 after consolidation. The
  // tolerance (2 %) allows another compiler or libm, not another physics.
  CHECK(m[1] == Approx(230.775).epsilon(0.02));
  CHECK(m[2] == Approx(0.0282).margin(0.005));
  CHECK(m[3] == Approx(0.1993).margin(0.005));

  // Shearing: the axial strain reaches the limit and the side walls hold σ3 within
  // 1 % at every time-series row (the servo's integral term follows the dilation).
  const std::vector<double> strain = column(dir / "r1.h5", "axial_strain");
  const std::vector<double> sigma3 = column(dir / "r1.h5", "sigma3");
  CHECK(strain.back() >= 0.1);
  for (std::size_t k = 1; k < sigma3.size(); ++k) {
    INFO("row " << k << ", axial strain " << strain[k]);
    CHECK(sigma3[k] == Approx(50.0e3).epsilon(0.01));
  }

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

TEST_CASE("calibrate fits the envelope through its biaxial peaks", "[biaxial][calibrate]") {
  const fs::path dir = fresh_dir("calibrate");
  const geospar::test::CommandResult r = geospar::test::run_geospar("calibrate " + std::string(GEOSPAR_TEST_DECKS) +
                                                                    "/calibrate-small.toml -o " + dir.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  double m[4] = {};
  int samples = 0;
  const std::string summary = last_line(r.output);
  INFO(summary);
  REQUIRE(std::sscanf(summary.c_str(), "c_kPa=%lf phi_deg=%lf c_stderr_kPa=%lf phi_stderr_deg=%lf samples=%d", &m[0],
                      &m[1], &m[2], &m[3], &samples) == 5);
  CHECK(samples == 2);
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
  CHECK(m[1] == Approx(phi * 180.0 / M_PI).epsilon(1e-3));
  CHECK(m[0] == Approx(a / std::cos(phi)).margin(0.01));
  CHECK(fs::exists(dir / "sigma3-25-seed-1.h5"));
  CHECK(fs::exists(dir / "sigma3-50-seed-1.h5"));
}
