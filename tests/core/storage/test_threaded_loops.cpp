// Every threaded loop (the list build's history index, pair search, history look-up,
// incidence fill and sort, and wall pairs; the storage permutation; contact forces of
// disc pairs and wall pairs; the body pass; ghost disc placement) gives the same bits,
// and the same lists in the same order, on a team of two OpenMP threads as serially:
// the threshold lowered to one item sends a small system of 150 two-disc clusters
// falling in a box through each loop's parallel branch.
#include <bit>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <catch2/catch.hpp>

#include "core/storage/threading.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

// The bits of every double of the state that a step writes, by gid.
using Bits = std::vector<std::uint64_t>;

void append(Bits& bits, double value) { bits.push_back(std::bit_cast<std::uint64_t>(value)); }
void append(Bits& bits, const Vec2& value) {
  append(bits, value.x());
  append(bits, value.y());
}

struct State {
  std::map<std::int64_t, Bits> bodies;  // x, θ, v, ω, force, torque
  std::map<std::int64_t, Bits> discs;   // x
  Bits walls;                           // force of each wall, in order
  std::vector<std::int64_t> pairs;      // the disc pairs' gids (a, b), in list order
  std::int64_t list_builds = 0;
  std::int64_t disc_contacts = 0;
  std::int64_t wall_contacts = 0;
};

// 150 clusters (discs of radii r and 0.9·r, tangent, r in 4–6 mm) thrown at random
// velocities in a closed box under gravity, with friction, viscous and local damping;
// `steps` steps with the given loop threshold.
State run(std::ptrdiff_t threshold, int steps) {
  const core::ScopedMinParallelItems scoped(threshold);
  core::SystemState s;
  const double kn = 1.0e6;
  const core::ContactParams law{kn, 0.5 * kn, 0.5, 50.0, 50.0};
  const test::Materials m = test::add_materials(s, 2650.0, law, law);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::int64_t gid = 1;
  for (int iy = 0; iy < 15; ++iy)
    for (int ix = 0; ix < 10; ++ix) {
      const double r = 0.005 * (1.0 + 0.2 * u(rng));
      const Vec2 c(0.0135 + 0.025 * ix, 0.007 + 0.013 * iy);
      const core::DiscSpec specs[2] = {{2 * gid, c - Vec2(0.9 * r, 0.0), r, m.grain},
                                       {2 * gid + 1, c + Vec2(r, 0.0), 0.9 * r, m.grain}};
      const std::int32_t k = core::add_body(s.bodies, s.discs, gid, specs, s.table);
      s.bodies.v[static_cast<std::size_t>(k)] = Vec2(0.5 * u(rng), 0.5 * u(rng));
      s.bodies.omega[static_cast<std::size_t>(k)] = 20.0 * u(rng);
      ++gid;
    }
  test::add_line_wall(s, 1000, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  test::add_line_wall(s, 1001, Vec2(0.0, 0.0), Vec2(1.0, 0.0), m.wall);
  test::add_line_wall(s, 1002, Vec2(0.252, 0.0), Vec2(-1.0, 0.0), m.wall);
  test::add_line_wall(s, 1003, Vec2(0.0, 0.2), Vec2(0.0, -1.0), m.wall);
  s.params.gravity = Vec2(0.0, -9.81);
  s.params.local_damping = 0.2;
  s.params.skin = 0.001;
  s.params.dt = 0.3 * std::sqrt(2650.0 * std::numbers::pi * 0.0036 * 0.0036 / kn);
  core::Engine engine = core::serial_engine(std::move(s));
  for (int k = 0; k < steps; ++k) engine.step();
  const core::Diagnostics d = engine.diagnostics();  // also sums the wall resultants
  const core::SystemState& now = engine.state();

  State state;
  for (std::size_t k = 0; k < now.bodies.size(); ++k) {
    Bits& b = state.bodies[now.bodies.gid[k]];
    append(b, now.bodies.x[k]);
    append(b, now.bodies.theta[k]);
    append(b, now.bodies.v[k]);
    append(b, now.bodies.omega[k]);
    append(b, now.bodies.force[k]);
    append(b, now.bodies.torque[k]);
  }
  for (std::size_t i = 0; i < now.discs.size(); ++i) append(state.discs[now.discs.gid[i]], now.discs.x[i]);
  for (const core::Wall& w : now.walls) append(state.walls, w.force);
  const core::DiscRows& rows = now.disc_rows();
  for (std::size_t d = 0; d < rows.discs(); ++d)
    for (auto e = static_cast<std::size_t>(rows.begin[d]); e < static_cast<std::size_t>(rows.begin[d + 1]); ++e) {
      state.pairs.push_back(now.discs.gid[d]);
      state.pairs.push_back(now.discs.gid[static_cast<std::size_t>(rows.partner[e])]);
    }
  state.list_builds = now.list_builds();
  state.disc_contacts = d.disc_contacts;
  state.wall_contacts = d.wall_contacts;
  return state;
}

}  // namespace

TEST_CASE("every threaded loop gives the serial bits on two threads", "[storage][openmp]") {
#ifndef _OPENMP
  WARN("built without OpenMP: there is no threaded branch to compare");
#else
  omp_set_num_threads(2);
  int team = 0;
#pragma omp parallel
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  REQUIRE(team == 2);

  CHECK(core::min_parallel_items() == core::default_min_parallel_items);
  const int steps = 3000;
  const State serial = run(std::numeric_limits<std::ptrdiff_t>::max(), steps);
  const State threaded = run(1, steps);
  CHECK(core::min_parallel_items() == core::default_min_parallel_items);  // restored

  // The run exercises what it should: contacts between grains and with the walls, and
  // Verlet-list rebuilds (body reordering) on the way.
  CHECK(serial.disc_contacts > 100);
  CHECK(serial.wall_contacts > 10);
  CHECK(serial.list_builds > 3);

  CHECK(threaded.list_builds == serial.list_builds);
  CHECK(threaded.disc_contacts == serial.disc_contacts);
  CHECK(threaded.wall_contacts == serial.wall_contacts);
  REQUIRE(threaded.bodies.size() == serial.bodies.size());
  REQUIRE(threaded.discs.size() == serial.discs.size());
  int differing = 0;
  for (const auto& [gid, bits] : serial.bodies)
    if (threaded.bodies.at(gid) != bits) ++differing;
  for (const auto& [gid, bits] : serial.discs)
    if (threaded.discs.at(gid) != bits) ++differing;
  CHECK(differing == 0);
  CHECK(threaded.walls == serial.walls);
  CHECK(threaded.pairs == serial.pairs);
#endif
}
