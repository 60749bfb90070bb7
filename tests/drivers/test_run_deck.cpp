// `geospar run` as a user meets it: every kind of deck error prints file, line and
// key with what was expected, exits with status 2 and writes no output file; a good
// deck writes HDF5 + XDMF + CSV.
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"

namespace fs = std::filesystem;

namespace {

using Result = geospar::test::CommandResult;

Result run(const std::string& args, int ranks = 0) { return geospar::test::run_geospar(args, ranks); }

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The disc-deposition deck with one line replaced (or removed, when `replacement` is empty),
// written to a fresh folder; returns the deck path.
fs::path edited_deck(const std::string& name, const std::string& line, const std::string& replacement) {
  std::string deck = read_file(fs::path(GEOSPAR_DECKS) / "disc-deposition.toml");
  const auto at = deck.find(line);
  REQUIRE(at != std::string::npos);
  deck.replace(at, line.size(), replacement);
  const fs::path dir = fs::temp_directory_path() / ("geospar-test-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / (name + ".toml")) << deck;
  return dir / (name + ".toml");
}

int line_of(const fs::path& deck, const std::string& text) {
  std::ifstream in(deck);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(text) != std::string::npos) return n;
  return -1;
}

void check_rejected(const fs::path& deck, const std::string& expected) {
  const fs::path out = deck.parent_path() / "out.h5";
  const Result r = run("run " + deck.string() + " -o " + out.string() + " --quiet");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Catch::Matchers::Contains(expected));
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(deck.parent_path() / "out.xdmf"));
}

}  // namespace

TEST_CASE("an unknown key names file, line and key and suggests the right one", "[drivers]") {
  const fs::path deck = edited_deck("unknown", "series_every = 200", "series_evry = 200");
  check_rejected(deck, deck.string() + ":" + std::to_string(line_of(deck, "series_evry")) +
                           ": key 'run.series_evry': unknown key");
  check_rejected(deck, "did you mean 'series_every'?");
}

TEST_CASE("on two ranks a bad deck is reported once and both ranks exit with status 2", "[drivers]") {
  const fs::path deck = edited_deck("collective", "series_every = 200", "series_evry = 200");
  const Result r = run("run " + deck.string() + " -o " + (deck.parent_path() / "out.h5").string() + " --quiet", 2);
  INFO(r.output);
  CHECK(r.status == 2);
  std::size_t reports = 0;
  for (auto at = r.output.find("geospar: error:"); at != std::string::npos;
       at = r.output.find("geospar: error:", at + 1))
    ++reports;
  CHECK(reports == 1);
  CHECK_FALSE(fs::exists(deck.parent_path() / "out.h5"));
}

TEST_CASE("a value of the wrong type is refused", "[drivers]") {
  const fs::path deck = edited_deck("type", "skin = 0.0015", "skin = \"thin\"");
  check_rejected(deck,
                 deck.string() + ":" + std::to_string(line_of(deck, "skin =")) + ": key 'physics.skin': expected");
}

TEST_CASE("an out-of-range value is refused with its range", "[drivers]") {
  const fs::path deck = edited_deck("range", "friction_deg = 38.7", "friction_deg = 95.0");
  check_rejected(deck, deck.string() + ":" + std::to_string(line_of(deck, "friction_deg = 95")) +
                           ": key 'contacts[0].friction_deg': expected a number in [0, 90)");
}

TEST_CASE("a damping rate and a damping ratio for one pair are refused", "[drivers]") {
  const fs::path deck =
      edited_deck("damping", "damping_normal = 50.0    # γn, 1/s", "damping_normal = 50.0\ndamping_ratio_normal = 0.1");
  check_rejected(deck, deck.string() + ":" + std::to_string(line_of(deck, "damping_ratio_normal")) +
                           ": key 'contacts[0].damping_ratio_normal': give damping_normal (a rate) or "
                           "damping_ratio_normal, not both");
}

TEST_CASE("a missing required key is named", "[drivers]") {
  const fs::path deck = edited_deck("missing", "skin = 0.0015", "");
  check_rejected(deck, "key 'physics.skin': missing required key");
}

TEST_CASE("a time step above the critical estimate is refused with both numbers", "[drivers]") {
  const fs::path deck = edited_deck("dt", "safety = 0.3", "dt = 1.0e-3");
  const fs::path out = deck.parent_path() / "out.h5";
  const Result r = run("run " + deck.string() + " -o " + out.string() + " --quiet");
  INFO(r.output);
  CHECK(r.status == 2);
  const std::string expected = "run.dt = 0.001 s is above the critical time step estimate ";
  const auto at = r.output.find(expected);
  REQUIRE(at != std::string::npos);
  const double estimate = std::stod(r.output.substr(at + expected.size()));  // the second number
  CHECK(estimate > 0.0);
  CHECK(estimate < 1.0e-3);
  CHECK_FALSE(fs::exists(out));
}

// "-o NAME" without ".h5" gets ".h5" appended, and the CSV and XDMF are named after the whole
// name: "rate-0.25" must not become "rate-0.csv".
TEST_CASE("the disc-deposition deck writes HDF5, XDMF and CSV", "[drivers]") {
  const fs::path dir = fs::temp_directory_path() / "geospar-test-demo";
  fs::remove_all(dir);
  const fs::path out = dir / "demo-0.25.h5";
  const Result r = run("run " + (fs::path(GEOSPAR_DECKS) / "disc-deposition.toml").string() + " -o " +
                       (dir / "demo-0.25").string() + " --steps 400 --quiet --set run.snapshot_every=200");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Matchers::Contains("geospar run: steps=400"));
  REQUIRE(fs::exists(out));
  CHECK(fs::exists(dir / "demo-0.25.xdmf"));
  CHECK(fs::exists(dir / "demo-0.25.csv"));
  CHECK_FALSE(fs::exists(dir / "demo-0.csv"));
  const hid_t file = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  for (const char* path : {"/snapshots/discs/000000/position", "/snapshots/discs/000002/velocity",
                           "/timeseries/kinetic_energy", "/timeseries/floor.stress", "/deck/resolved"})
    CHECK(H5Lexists(file, path, H5P_DEFAULT) > 0);
  CHECK(H5Aexists(file, "git_sha") > 0);
  H5Fclose(file);
  const std::string xdmf = read_file(dir / "demo-0.25.xdmf");
  CHECK_THAT(xdmf, Catch::Matchers::Contains("demo-0.25.h5:/snapshots/discs/000002/position"));
}

TEST_CASE("a disc outrunning the skin stops the run on every rank, named by rank, step and gid", "[drivers]") {
  const fs::path dir = fs::temp_directory_path() / "geospar-test-local-error";
  fs::remove_all(dir);
  const Result r = run("run " + (fs::path(GEOSPAR_DECKS) / "disc-deposition.toml").string() + " -o " +
                           (dir / "out.h5").string() + " --quiet --set physics.skin=2e-6",
                       2);
  INFO(r.output);
  CHECK(r.status == 1);  // both ranks stopped (no abort), the output closed
  CHECK_THAT(r.output, Catch::Matchers::Contains("a disc moved more than the Verlet skin"));
  CHECK_THAT(r.output, Catch::Matchers::Contains("geospar: error: the run stopped at step"));
  const auto at = r.output.find("geospar: rank ");
  REQUIRE(at != std::string::npos);
  int rank = -1;
  long long step = -1;
  long long gid = -1;
  CHECK(std::sscanf(r.output.c_str() + at, "geospar: rank %d, step %lld, gid %lld:", &rank, &step, &gid) == 3);
  CHECK((rank == 0 || rank == 1));
  CHECK(step > 0);
  CHECK(gid > 0);
  // The output is readable, its last snapshot the state the run reached.
  const hid_t file = H5Fopen((dir / "out.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  CHECK(H5Lexists(file, "/snapshots/discs/000001", H5P_DEFAULT) > 0);
  H5Fclose(file);
}

// The shipped decks (drivers/decks): most are too long to run in CI; the test decks
// are each run by their own test.
TEST_CASE("every shipped deck passes --check, which writes nothing", "[drivers]") {
  const fs::path dir = fs::temp_directory_path() / "geospar-test-check";
  fs::remove_all(dir);
  int decks = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(GEOSPAR_DECKS)) {
    if (entry.path().extension() != ".toml") continue;
    ++decks;
    // The kind picks the driver; a calibration checks each of its biaxial tests.
    const Result r = run("run " + entry.path().string() + " -o " + (dir / "out").string() + " --check");
    INFO(entry.path().string() << "\n" << r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Matchers::Contains("geospar check: ") && Catch::Matchers::EndsWith(": ok\n"));
  }
  CHECK(decks >= 14);
  CHECK_FALSE(fs::exists(dir));  // no output file, no output folder
}

TEST_CASE("--check refuses a misspelt key as a run does, on two ranks too", "[drivers]") {
  const fs::path deck = edited_deck("check-typo", "series_every = 200", "series_evry = 200");
  for (const int ranks : {0, 2}) {
    const Result r = run("run " + deck.string() + " --check", ranks);
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Matchers::Contains("key 'run.series_evry': unknown key"));
    CHECK_THAT(r.output, !Catch::Matchers::Contains("geospar check: "));
  }
}

TEST_CASE("a deck of a sheet alone runs: the divergence check counts the sheet's nodes", "[run]") {
  // The catenary's sheet swings at about 0.1 m/s, far below the speed that crosses half
  // the skin in one step; with no body in the deck, a ceiling over the bodies alone would
  // be zero and stop the run at its first series row.
  const fs::path dir = fs::temp_directory_path() / "geospar-test-sheet-alone";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string deck = (fs::path(GEOSPAR_DECKS) / "catenary.toml").string();
  const Result r = run("run " + deck + " --steps 3000 -o " + (dir / "out.h5").string() + " --quiet");
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "out.h5"));
}
