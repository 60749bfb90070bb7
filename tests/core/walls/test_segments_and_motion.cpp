// Finite segments carry what rests on them and nothing beyond their ends; a
// kinematic wall moves exactly at its prescribed velocity.
#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

core::Wall segment(std::int64_t gid, const Vec2& from, const Vec2& to, int material) {
  core::Wall w;
  w.gid = gid;
  w.name = "segment";
  w.shape = core::WallShape::segment;
  w.a = from;
  w.b = to;
  w.normal = Vec2(-(to - from).y(), (to - from).x()).normalized();
  w.length = (to - from).norm();
  w.material = material;
  return w;
}

core::Engine two_discs_over_a_segment() {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  const double r = 0.01;
  test::add_disc(s, 1, Vec2(0.0, r), r, m.grain);  // above the segment
  test::add_disc(s, 2, Vec2(0.2, r), r, m.grain);  // beyond its end: falls past
  s.walls.push_back(segment(10, Vec2(-0.1, 0.0), Vec2(0.1, 0.0), m.wall));
  s.params.gravity = Vec2(0.0, -9.81);
  s.params.skin = 0.2 * r;
  s.params.local_damping = 0.7;
  s.params.dt = 0.1 * std::sqrt(2000.0 * std::numbers::pi * r * r / law.kn);
  core::Engine e = core::serial_engine(std::move(s));
  for (int k = 0; k < 20000; ++k) e.step();
  return e;
}

}  // namespace

TEST_CASE("a segment carries the disc resting on it and not the one beyond its end", "[walls]") {
  core::Engine e = two_discs_over_a_segment();
  e.diagnostics();  // the engine sums the wall resultants when someone looks
  const core::SystemState& s = e.state();
  const auto on = test::body_index(s, 1);
  const auto off = test::body_index(s, 2);
  CHECK(-s.walls[0].force.y() == Approx(s.bodies.mass[on] * 9.81).epsilon(1e-6));
  CHECK(s.walls[0].contacts == 1);
  CHECK(s.bodies.x[off].y() < -0.1);  // it fell freely past the end
}

TEST_CASE("a kinematic wall moves at its prescribed velocity", "[walls]") {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  test::add_disc(s, 1, Vec2(0.0, 0.5), 0.01, m.grain);
  test::add_line_wall(s, 10, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  s.walls[0].motion = core::WallMotion::kinematic;
  s.walls[0].velocity = Vec2(0.0, 0.25);
  s.params.gravity = Vec2::Zero();
  s.params.skin = 0.002;
  s.params.dt = 1e-4;
  core::Engine e = core::serial_engine(std::move(s));
  for (int k = 0; k < 1000; ++k) e.step();
  CHECK(e.state().walls[0].a.y() == Approx(0.25 * 0.1).epsilon(1e-9));
}
