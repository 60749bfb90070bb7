// A trench dug in a packing and its faces walled (Engine::remove_bodies, Engine::place_walls;
// the pull-out's excavation, SampleSpec::excavation): the bodies with a disc overlapping
// the trench go, on whichever rank they are, and their number is the global one; the waiting
// walls appear on every rank, after the walls there were, and hold the face the packing
// leans on (gravity along the trench's width), which without them slides into the trench. Reference: the overlap test
// counted directly on the state before the excavation (summed over the ranks).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include <mpi.h>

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
