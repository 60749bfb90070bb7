// Changes of state between steps used by sample preparation: radius growth scales a
// body exactly like a body built at the larger size (mass × f², inertia × f⁴, discs
// follow), and its surface motion counts for the list rebuild; a density change
// scales mass and inertia only.
#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

// Two overlapping discs (radii r and 0.9 r, centres 1.5 r apart) around `centre`.
std::array<core::DiscSpec, 2> cluster(const Vec2& centre, double r, std::int64_t gid) {
  return {core::DiscSpec{gid, centre - Vec2(0.75 * r, 0.0), r, 0},
          core::DiscSpec{gid + 1, centre + Vec2(0.75 * r, 0.0), 0.9 * r, 0}};
}

}  // namespace

TEST_CASE("radius growth scales a body like one built at the larger size", "[system]") {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  const test::Materials m = test::add_materials(s, 2000.0, law, law);
  const double r = 0.01;
  const Vec2 centre(0.2, 0.3);
  const auto specs = cluster(centre, r, 10);
  core::add_body(s.bodies, s.discs, 10, specs, s.table);
  test::add_disc(s, 20, Vec2(1.0, 1.0), r, 0);  // outside the gid range: untouched
  s.params.gravity = Vec2::Zero();
  s.params.skin = 0.5 * r;
  s.params.dt = 1e-5;
  core::Engine e = core::serial_engine(std::move(s));
  const core::SystemState& st = e.state();
  const core::BodyMassProperties before = core::mass_properties(specs, st.table);
  const double f = 1.25;
  e.scale_bodies(f, 10, 12);
  auto grown_specs = specs;  // about the fixed centroid, every length × f
  for (core::DiscSpec& d : grown_specs) {
    d.centre = before.centroid + f * (d.centre - before.centroid);
    d.radius *= f;
  }
  const core::BodyMassProperties grown = core::mass_properties(grown_specs, st.table);
  const std::size_t k = test::body_index(st, 10);
  CHECK(st.bodies.mass[k] == Approx(grown.mass).epsilon(1e-12));
  CHECK(st.bodies.inertia[k] == Approx(grown.inertia).epsilon(1e-12));
  CHECK(st.bodies.mass[k] == Approx(f * f * before.mass).epsilon(1e-14));
  // The farthest surface point of a grown disc moved by (f − 1)·(old reach) =
  // (f − 1)/f·(|offset| + radius) now: the rebuild check counts it as motion.
  double surface_move = 0.0;
  for (std::size_t d = 0; d < st.discs.size(); ++d) {
    if (st.discs.body[d] != static_cast<std::int32_t>(k)) continue;
    const core::DiscSpec& spec = grown_specs[static_cast<std::size_t>(st.discs.gid[d] - 10)];
    CHECK(st.discs.radius[d] == Approx(spec.radius).epsilon(1e-14));
    CHECK((st.discs.x[d] - spec.centre).norm() < 1e-15);
    surface_move = std::max(surface_move, (f - 1.0) / f * (st.discs.offset[d].norm() + st.discs.radius[d]));
  }
  CHECK(st.bodies.mass[test::body_index(st, 20)] == Approx(2000.0 * std::numbers::pi * r * r).epsilon(1e-14));
  CHECK(st.max_disc_move() == Approx(surface_move).epsilon(1e-12));

  e.set_density(m.grain, 1.5 * 2000.0, 10, 12);  // a new solid density: mass and inertia × 1.5
  CHECK(st.bodies.mass[k] == Approx(1.5 * grown.mass).epsilon(1e-12));
  CHECK(st.bodies.inertia[k] == Approx(1.5 * grown.inertia).epsilon(1e-12));
}
