// Bodies cut (core::cut_bodies): a body that loses every disc goes, one that loses some
// is a body of what is left — here a two-disc cluster cut to one disc, whose mass, centroid
// and inertia are those of that disc alone (m = ρ·π·r², I = m·r²/2, centroid at its centre:
// closed forms, not the code's output), moving as that disc moved (v + ω × Δx); the order
// of the bodies and discs kept is kept, and each disc still points at its body.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "core/bodies/add_body.hpp"
#include "core/bodies/cut_bodies.hpp"
#include "core/storage/rigid_layout.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

constexpr double density = 2000.0;

core::SystemState three_clusters() {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  test::add_materials(s, density, law, law);
  // Bodies 10, 20, 30: two tangent discs each (radii 0.01 and 0.009), along x.
  for (int b = 0; b < 3; ++b) {
    const double x0 = 0.1 * (b + 1);
    const std::vector<core::DiscSpec> pair = {{100 + 2 * b, Vec2(x0, 0.2), 0.01, 0},
                                              {101 + 2 * b, Vec2(x0 + 0.019, 0.2), 0.009, 0}};
    core::add_body(s.bodies, s.discs, 10 * (b + 1), pair, s.table);
  }
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    s.bodies.v[k] = Vec2(0.5, -0.25);
    s.bodies.omega[k] = 2.0;
  }
  return s;
}

}  // namespace

TEST_CASE("a cut body keeps its gid and becomes what is left of it; a body cut whole goes", "[bodies]") {
  core::SystemState s = three_clusters();
  const Vec2 centroid_before = s.bodies.x[0];
  const Vec2 small_disc = s.discs.x[1];  // body 10's second disc, kept
  // Body 10 loses its large disc, body 20 both, body 30 none.
  const std::vector<char> drop = {1, 0, 1, 1, 0, 0};
  const core::CutCount count = core::cut_bodies(s.bodies, s.discs, drop, s.table);
  CHECK(count.removed == 1);
  CHECK(count.cut == 1);
  REQUIRE(s.bodies.size() == 2);
  REQUIRE(s.discs.size() == 3);
  CHECK(s.bodies.gid[0] == 10);
  CHECK(s.bodies.gid[1] == 30);
  // Body 10 is its small disc: centroid at its centre, m = ρπr², I = mr²/2.
  const double r = 0.009, m = density * std::numbers::pi * r * r;
  CHECK(s.bodies.disc_count[0] == 1);
  CHECK(s.discs.gid[0] == 101);
  CHECK(s.bodies.x[0].x() == Approx(small_disc.x()).epsilon(1e-14));
  CHECK(s.bodies.x[0].y() == Approx(small_disc.y()).epsilon(1e-14));
  CHECK(s.bodies.mass[0] == Approx(m).epsilon(1e-12));
  CHECK(s.bodies.inertia[0] == Approx(0.5 * m * r * r).epsilon(1e-12));
  CHECK(s.bodies.theta[0] == 0.0);
  CHECK(s.discs.offset[0].norm() < 1e-15);
  // It moves as its disc moved: v + ω × (its centre − the old centroid).
  const Vec2 arm = small_disc - centroid_before;
  CHECK(s.bodies.v[0].x() == Approx(0.5 - 2.0 * arm.y()).epsilon(1e-14));
  CHECK(s.bodies.v[0].y() == Approx(-0.25 + 2.0 * arm.x()).epsilon(1e-14));
  CHECK(s.bodies.omega[0] == 2.0);
  // Body 30 unchanged, its discs after body 10's, pointing at it.
  CHECK(s.bodies.disc_begin[1] == 1);
  CHECK(s.bodies.disc_count[1] == 2);
  CHECK(s.discs.gid[1] == 104);
  CHECK(s.discs.gid[2] == 105);
  for (std::size_t d = 0; d < s.discs.size(); ++d) CHECK(s.discs.body[d] == (d == 0 ? 0 : 1));
  // The discs sit where they were: placed from their bodies, the same world centres.
  core::DiscStore placed = s.discs;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) core::place_body_discs(s.bodies, placed, k);
  for (std::size_t d = 0; d < s.discs.size(); ++d) CHECK((placed.x[d] - s.discs.x[d]).norm() < 1e-15);
}

TEST_CASE("cutting nothing leaves the stores as they were; a drop list of the wrong size is refused", "[bodies]") {
  core::SystemState s = three_clusters();
  const core::SystemState before = s;
  const core::CutCount count = core::cut_bodies(s.bodies, s.discs, std::vector<char>(6, 0), s.table);
  CHECK(count.removed == 0);
  CHECK(count.cut == 0);
  CHECK(s.bodies.gid == before.bodies.gid);
  CHECK(s.bodies.x == before.bodies.x);
  CHECK(s.bodies.mass == before.bodies.mass);
  CHECK(s.discs.gid == before.discs.gid);
  CHECK(s.discs.offset == before.discs.offset);
  CHECK_THROWS_AS(core::cut_bodies(s.bodies, s.discs, std::vector<char>(5, 0), s.table), std::invalid_argument);
}
