// `geospar diff` as a user meets it: two runs of the disc-deposition deck compare bitwise equal, on
// one rank and on two; a changed deck is a difference (status 1) or, with another snapshot
// count, a structural one (status 2, with the sentence).
#include <cstdio>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"

namespace fs = std::filesystem;

namespace {

using Result = geospar::test::CommandResult;

Result one_rank(const std::string& args) { return geospar::test::run_geospar(args); }
Result mpirun2(const std::string& args) { return geospar::test::run_geospar(args, 2); }

// `geospar run` of the disc-deposition deck for 50 steps into dir/name.h5; returns the path.
std::string run_deposition(const fs::path& dir, const std::string& name, const std::string& extra = "",
                           bool two_ranks = false) {
  const std::string out = (dir / (name + ".h5")).string();
  const std::string args = "run " + (fs::path(GEOSPAR_DECKS) / "disc-deposition.toml").string() + " -o " + out +
                           " --steps 50 --quiet " + extra;
  const Result r = two_ranks ? mpirun2(args) : one_rank(args);
  INFO(r.output);
  REQUIRE(r.status == 0);
  return out;
}

}  // namespace

TEST_CASE("two runs of the disc-deposition deck, on one rank and on two, are bitwise equal", "[drivers][diff]") {
  const fs::path dir = geospar::test::fresh_dir("diff");
  const std::string first = run_deposition(dir, "first");
  const std::string second = run_deposition(dir, "second");
  const std::string two_ranks = run_deposition(dir, "two_ranks", "", true);

  const Result same = one_rank("diff " + first + " " + second);
  INFO(same.output);
  CHECK(same.status == 0);
  CHECK_THAT(same.output,
             Catch::Matchers::Contains("/snapshots/discs/000001/position max_abs_diff=0 gid=- beyond_tol=0/"));
  CHECK_THAT(same.output, Catch::Matchers::Contains(" max_abs_diff=0 within_tol=yes"));

  const Result ranks = one_rank("diff " + first + " " + two_ranks);
  INFO(ranks.output);
  CHECK(ranks.status == 0);
  CHECK_THAT(ranks.output, Catch::Matchers::Contains("within_tol=yes"));

  const Result under_mpirun = mpirun2("diff " + two_ranks + " " + first + " --tol 0");
  INFO(under_mpirun.output);
  CHECK(under_mpirun.status == 0);
  CHECK_THAT(under_mpirun.output, Catch::Matchers::Contains("within_tol=yes"));
}

TEST_CASE("a changed deck is a difference, another snapshot count a structural one", "[drivers][diff]") {
  const fs::path dir = geospar::test::fresh_dir("diff");
  const std::string base = run_deposition(dir, "base");

  const std::string gravity = run_deposition(dir, "gravity", "--set 'physics.gravity=[0.0, -9.0]'");
  const Result changed = one_rank("diff " + base + " " + gravity);
  INFO(changed.output);
  CHECK(changed.status == 1);
  CHECK_THAT(changed.output, Catch::Matchers::Contains("within_tol=no"));
  CHECK(one_rank("diff " + base + " " + gravity + " --tol 1e3").status == 0);

  const std::string more = run_deposition(dir, "more_snapshots", "--set run.snapshot_every=25");
  const Result structural = mpirun2("diff " + base + " " + more);
  INFO(structural.output);
  CHECK(structural.status == 2);
  CHECK_THAT(structural.output, Catch::Matchers::Contains("/snapshots/discs holds 2 snapshots in " + base));

  const Result missing = one_rank("diff " + base + " " + (dir / "nothing.h5").string());
  CHECK(missing.status == 2);
  const Result negative = one_rank("diff " + base + " " + base + " --tol -1");
  CHECK(negative.status == 2);
}
