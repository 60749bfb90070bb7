// A trench dug in a packing and its faces walled (Engine::remove_bodies, Engine::place_walls;
// the pull-out's excavation, SampleSpec::excavation): the bodies with a disc overlapping
// the trench go, on whichever rank they are, and their number is the global one; the waiting
// walls appear on every rank, after the walls there were, and hold the face the packing
// leans on (gravity along the trench's width), which without them slides into the trench.
// Cut through (Engine::cut_bodies), a packing of two-disc clusters loses the discs in the
// trench: the clusters wholly in it go, those across its faces keep their disc outside,
// and the mass left is the mass before less ρ·π·r² of each disc taken. Reference: the
// overlap test counted directly on the state before the excavation (summed over the ranks).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <mpi.h>

#include "core/bodies/add_body.hpp"
#include "core/bodies/polygon.hpp"
#include "tests/parallel/domain/servo_box_engine.hpp"

using namespace geospar;

namespace {

const core::Polygon trench{{{0.06, 0.12}, {0.14, 0.12}, {0.14, 0.3}, {0.06, 0.3}}};
// Its part above its bottom corners, round which the grains below them may roll in.
const core::Polygon walled_part{{{0.06, 0.14}, {0.14, 0.14}, {0.14, 0.3}, {0.06, 0.3}}};

bool overlaps_trench(const core::Vec2& c, double r) {
  return core::polygon_contains(trench, c) || core::distance_to_boundary(trench, c) < r;
}

// The owned bodies with a disc overlapping the trench (`centres`: with a disc centre in
// its walled part), summed over the ranks.
std::int64_t bodies_in_trench(const core::SystemState& s, bool centres = false) {
  std::int64_t local = 0;
  for (std::size_t k = 0; k < s.owned_bodies; ++k) {
    const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    bool in = false;
    for (std::size_t d = first; d < first + static_cast<std::size_t>(s.bodies.disc_count[k]); ++d)
      in = in || (centres ? core::polygon_contains(walled_part, s.discs.x[d])
                          : overlaps_trench(s.discs.x[d], s.discs.radius[d]));
    local += in ? 1 : 0;
  }
  std::int64_t global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return global;
}

}  // namespace

TEST_CASE("a trench dug in a packing loses its bodies on every rank, and its faces are walled", "[parallel][engine]") {
  // Gravity along +x, the lid fixed: the column left of the trench leans on the near face
  // once the trench is dug; without the face it slides into the trench.
  const auto dug = [](bool walled) {
    core::Engine engine = test::servo_box_engine([](core::SystemState& s) {
      s.params.gravity = core::Vec2(9.81, 0.0);
      const int material = s.walls.front().material;
      for (const double x : {0.06, 0.14}) {
        core::Wall face = core::segment_wall(x < 0.1 ? 2001 : 2002, "face", {x, 0.12}, {x, 0.26}, material);
        face.placed_after = "dig";
        s.waiting_walls.push_back(face);
      }
    });
    engine.edit_walls([](core::WallStore& walls) {  // the lid stays where it is: the packing leans on the faces
      walls[3].motion = core::WallMotion::fixed;
      walls[3].velocity = core::Vec2::Zero();
    });
    for (int k = 0; k < 1000; ++k) engine.step();  // the packing settles along +x
    const std::int64_t total = engine.total_bodies();
    const std::int64_t in_trench = bodies_in_trench(engine.state());
    REQUIRE(in_trench > 10);
    REQUIRE(in_trench < total / 2);
    const std::int64_t removed =
        engine.remove_bodies(1, 1000, [](const core::Vec2& c, double r) { return overlaps_trench(c, r); });
    CHECK(removed == in_trench);
    CHECK(engine.total_bodies() == total - in_trench);
    CHECK(bodies_in_trench(engine.state()) == 0);
    if (walled) {
      CHECK(engine.place_walls("none") == 0);
      const std::size_t walls = engine.state().walls.size();
      CHECK(engine.place_walls("dig") == 2);
      REQUIRE(engine.state().walls.size() == walls + 2);
      CHECK(engine.state().waiting_walls.empty());
      CHECK(engine.state().walls[walls].gid == 2001);
      CHECK(engine.state().walls[walls + 1].gid == 2002);
      CHECK(engine.place_walls("dig") == 0);
    }
    for (int k = 0; k < 3000; ++k) engine.step();
    engine.diagnostics();  // the walls' resultants, global
    return engine;
  };
  const core::Engine walled = dug(true);
  const core::Wall& near = walled.state().walls[walled.state().walls.size() - 2];
  CHECK(near.contacts > 0);     // the left column leans on the near face
  CHECK(near.force.x() > 0.0);  // pushing it along +x
  CHECK(bodies_in_trench(walled.state(), true) ==
        0);  // held out of it (touching: overlapping by the contact's overlap)
  const core::Engine open = dug(false);
  CHECK(bodies_in_trench(open.state(), true) > 0);  // without the face, the column slides in
}

TEST_CASE("a trench cut through a packing of clusters keeps the discs outside it, on every rank",
          "[parallel][engine]") {
  // Rows of horizontal two-disc clusters (radii 8 and 7.2 mm, tangent) across the box;
  // the trench's faces x = 0.06 and 0.14 m cross some of them.
  const auto clusters = [] {
    return test::servo_box_engine([](core::SystemState& s) {
      const int grain = s.discs.material.front();
      s.bodies.resize(0);
      s.discs.resize(0);
      std::int64_t gid = 1;
      for (int iy = 0; iy < 12; ++iy)
        for (int ix = 0; ix < 5; ++ix) {
          const double x0 = 0.01 + 0.038 * ix + (iy % 2 == 0 ? 0.0 : 0.008), y = 0.01 + 0.0205 * iy;
          const std::vector<core::DiscSpec> pair = {{10000 + 2 * gid, {x0, y}, 0.008, grain},
                                                    {10001 + 2 * gid, {x0 + 0.0152, y}, 0.0072, grain}};
          core::add_body(s.bodies, s.discs, gid++, pair, s.table);
        }
    });
  };
  // The fastest body after 500 steps (the lid's servo closing on the packing), global.
  const auto fastest_after_steps = [](core::Engine& e) {
    for (int k = 0; k < 500; ++k) e.step();
    double fastest = 0.0, global_fastest = 0.0;
    for (std::size_t k = 0; k < e.state().owned_bodies; ++k) fastest = std::max(fastest, e.state().bodies.v[k].norm());
    MPI_Allreduce(&fastest, &global_fastest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return global_fastest;
  };
  core::Engine whole = clusters();
  const double uncut_fastest = fastest_after_steps(whole);
  core::Engine engine = clusters();
  const core::SystemState& s = engine.state();
  const double density = s.table.density(s.discs.material.front());
  std::int64_t local[3] = {0, 0, 0};  // bodies wholly in the trench, bodies across a face, discs in it
  double taken = 0.0, mass = 0.0;     // kg/m: of the discs in the trench, of every body
  for (std::size_t k = 0; k < s.owned_bodies; ++k) {
    const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    const auto count = static_cast<std::size_t>(s.bodies.disc_count[k]);
    std::size_t in = 0;
    for (std::size_t d = first; d < first + count; ++d)
      if (overlaps_trench(s.discs.x[d], s.discs.radius[d])) {
        ++in;
        taken += density * std::numbers::pi * s.discs.radius[d] * s.discs.radius[d];
      }
    local[0] += in == count ? 1 : 0;
    local[1] += in > 0 && in < count ? 1 : 0;
    local[2] += static_cast<std::int64_t>(in);
    mass += s.bodies.mass[k];
  }
  std::int64_t expected[3] = {0, 0, 0};
  MPI_Allreduce(local, expected, 3, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  double sums[2] = {taken, mass}, global[2] = {0.0, 0.0};
  MPI_Allreduce(sums, global, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  REQUIRE(expected[0] > 3);
  REQUIRE(expected[1] > 3);
  const std::int64_t total = engine.total_bodies();
  const core::CutCount cut =
      engine.cut_bodies(1, 1000, [](const core::Vec2& c, double r) { return overlaps_trench(c, r); });
  CHECK(cut.removed == expected[0]);
  CHECK(cut.cut == expected[1]);
  CHECK(engine.total_bodies() == total - expected[0]);
  CHECK(bodies_in_trench(engine.state()) == 0);
  double left = 0.0, all = 0.0;
  std::int64_t singles = 0, all_singles = 0;
  for (std::size_t k = 0; k < engine.state().owned_bodies; ++k) {
    left += engine.state().bodies.mass[k];
    singles += engine.state().bodies.disc_count[k] == 1 ? 1 : 0;
  }
  MPI_Allreduce(&left, &all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(&singles, &all_singles, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  CHECK(all == Approx(global[1] - global[0]).epsilon(1e-12));
  CHECK(all_singles == expected[1]);
  // The packing goes on: the cut clusters are bodies like the others, and nothing is
  // thrown (a body given a wrong centroid or inertia would spin off at many m/s).
  const double cut_fastest = fastest_after_steps(engine);
  CHECK(engine.total_bodies() == total - expected[0]);
  CHECK(cut_fastest < 2.0 * uncut_fastest);
}
