// geospar bench as a user runs it: the disc bed of the LAMMPS peer, the shear of a
// biaxial deck and the pull of a pull-out deck, each small, on one rank and on two. Each
// prints its performance line with the state it was measured on, and the figures are
// consistent with what they count: particle-steps/s = discs · steps / wall_s (within
// the printing's four digits), the split of the rank time sums to 100 %, contacts per
// disc of a packed state lie in the range of a 2D packing (> 1, < 6), and the timed
// steps are the ones asked for.
#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/small_pullout.hpp"

namespace {

struct Line {
  double rate = 0.0, contacts = 0.0, kinetic = 0.0, bytes = 0.0, wall = 0.0;
  long long discs = 0, steps = 0;
  double split[5] = {};
};

// The two performance lines of `output` under `label`.
Line performance(const std::string& output, const std::string& label) {
  Line l;
  const std::string head = label + ": particle_steps_per_s=";
  const auto at = output.find(head);
  REQUIRE(at != std::string::npos);
  REQUIRE(std::sscanf(output.c_str() + at + head.size(),
                      "%lf contacts_per_disc=%lf kinetic_energy_per_disc=%lf bytes_per_disc=%lf discs=%lld "
                      "steps=%lld wall_s=%lf",
                      &l.rate, &l.contacts, &l.kinetic, &l.bytes, &l.discs, &l.steps, &l.wall) == 7);
  const std::string split = label + ": time split contacts=";
  const auto s = output.find(split);
  REQUIRE(s != std::string::npos);
  REQUIRE(std::sscanf(output.c_str() + s + split.size(), "%lf%% bodies=%lf%% messages=%lf%% rebuild=%lf%% output=%lf%%",
                      &l.split[0], &l.split[1], &l.split[2], &l.split[3], &l.split[4]) == 5);
  return l;
}

void check_consistent(const Line& l, long long steps) {
  CHECK(l.steps == steps);
  CHECK(l.discs > 100);
  CHECK(l.wall > 0.0);
  // Both printed to four digits.
  CHECK(l.rate == Approx(static_cast<double>(l.discs) * static_cast<double>(l.steps) / l.wall).epsilon(0.02));
  CHECK(l.contacts > 1.0);
  CHECK(l.contacts < 6.0);
  CHECK(l.kinetic >= 0.0);
  CHECK(l.bytes > 0.0);
  CHECK(l.split[0] + l.split[1] + l.split[2] + l.split[3] + l.split[4] == Approx(100.0).margin(0.3));
  CHECK(l.split[0] > 0.0);  // contacts are computed
}

std::string run(const std::string& args, int ranks) { return geospar::test::run_geospar_ok(args, ranks); }

}  // namespace

TEST_CASE("bench disc-bed prints its rate with the state it was measured on", "[bench]") {
  for (const int ranks : {1, 2}) {
    INFO(ranks << " rank(s)");
    const std::string out = run("bench disc-bed --nx 20 --ny 20 --settle 4000 --steps 500", ranks);
    const Line l = performance(out, "disc bed");
    check_consistent(l, 500);
    CHECK(l.discs == 19 * 20);
  }
}

TEST_CASE("bench biaxial and bench pullout time the shear and the pull of their decks", "[bench]") {
  const auto dir = geospar::test::fresh_dir("bench");
  const std::string biaxial = run("bench biaxial " + std::string(GEOSPAR_TEST_DECKS) +
                                      "/biaxial-small.toml --steps 300 -o " + (dir / "biaxial.h5").string(),
                                  2);
  check_consistent(performance(biaxial, "geospar biaxial shear"), 300);
  // The L-shaped one on 2 ranks: formwork, levelling, the sheet down the trench face and
  // its ghost nodes (under the sanitizers too, where test_pullout_ranks does not run).
  const std::string pull = run("bench pullout " + geospar::test::small_pullout_deck + geospar::test::small_l_shape +
                                   " --steps 300 -o " + (dir / "pull.h5").string(),
                               2);
  check_consistent(performance(pull, "geospar pullout pull"), 300);
}
