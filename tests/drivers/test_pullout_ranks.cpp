// Pull-out runs on one rank and on two are bitwise identical (issue A1): the small
// L-shaped pull-out of small_pullout.hpp (the full run-out's 1 vs 2 ranks comparison is in
// test_pullout.cpp; the sanitizer pass runs the L-shaped pull-out in test_bench). It pulls with its own Cundall α
// (pull.local_damping), which the run must use from the pull on and record beside the preparation's, under a surcharge
// of 5 kPa that the plate holds through the pull. Also: `geospar run` runs a pull-out deck, and a pull-out deck with
// its own walls is refused.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/small_pullout.hpp"
#include "tests/drivers/timeseries_column.hpp"

namespace fs = std::filesystem;

namespace {

const std::string& deck = geospar::test::small_pullout_deck;
const std::string small = geospar::test::small_pullout + " --quiet";

std::string run(const std::string& args, int ranks) { return geospar::test::run_geospar_ok(args, ranks); }

}  // namespace

TEST_CASE("an L-shaped pull-out is bitwise the same on one rank and on two", "[pullout][ranks]") {
  const fs::path dir = geospar::test::fresh_dir("pullout-ranks-L");
  const std::string l_shape =
      geospar::test::small_l_shape + " --quiet --set pull.local_damping=0.05 --set surcharge.stress_kPa=5";
  const std::string one = (dir / "one.h5").string(), two = (dir / "two.h5").string();
  const std::string out1 = run("run " + deck + " -o " + one + l_shape, 0);  // `run` picks the pull-out driver
  CHECK_THAT(geospar::test::last_line(out1), Catch::Matchers::StartsWith("T_peak_kN_per_m="));
  const std::string out2 = run("pullout " + deck + " -o " + two + l_shape, 2);
  CHECK(geospar::test::last_line(out1) == geospar::test::last_line(out2));
  CHECK_THAT(out1, Catch::Matchers::Contains("analytic_legs_kN_per_m=0.") ||
                       Catch::Matchers::Contains("analytic_legs_kN_per_m=1."));
  const geospar::test::CommandResult diff = geospar::test::run_geospar("diff " + one + " " + two);
  INFO(diff.output);
  CHECK(diff.status == 0);
  // The deck deposits at [physics] local_damping = 0.3 and pulls at 0.05.
  CHECK(std::stod(geospar::test::root_attribute(one, "local_damping")) == 0.05);
  CHECK(std::stod(geospar::test::root_attribute(one, "pullout.preparation_local_damping")) == 0.3);
  // The plate bears on a few coarse grains here: its stress scatters by 2 % (within 1 %
  // on the 0.5 m run-out, tests/validation/README.md), its mean stays on q. As the pull
  // starts, the guided head rises by half a millimetre and lifts this 6 cm cover: the
  // plate's servo lags and its stress dips by 11 % for a few thousand steps.
  const std::vector<double> q = geospar::test::timeseries_column(one, "surcharge.stress");
  double sum = 0.0;
  for (const double row : q) {
    CHECK(row == Approx(5.0e3).epsilon(0.15));
    sum += row;
  }
  CHECK(sum / static_cast<double>(q.size()) == Approx(5.0e3).epsilon(0.02));
}

TEST_CASE("a pull-out deck makes its own walls and refuses the deck's", "[pullout]") {
  const fs::path dir = geospar::test::fresh_dir("pullout-walls");
  std::ifstream in(deck);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text += "\n[[walls]]\nname = \"extra\"\nmaterial = \"steel\"\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";
  const fs::path edited = dir / "walls.toml";
  std::ofstream(edited) << text;
  const geospar::test::CommandResult r = geospar::test::run_geospar("pullout " + edited.string() + small);
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Matchers::Contains("no [[walls]]"));
  // A key the geometry sets itself is refused where the user wrote it.
  const geospar::test::CommandResult layers =
      geospar::test::run_geospar("pullout " + deck + small + " --set soil.preparation.layers=3");
  CHECK(layers.status == 2);
  CHECK_THAT(layers.output, Catch::Matchers::Contains("soil.preparation.layers"));
}
