// Statics under gravity: a disc at rest on a wall carries Fn = m·g; a column of
// discs carries their summed weight at the bottom wall. The equilibrium measures
// agree: unbalanced-force ratio → 0 at rest, +∞ in free fall; coordination 2·7/8.
#include <catch2/catch.hpp>

#include <limits>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

core::Engine column(int discs) {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  const double r = 0.01;
  for (int i = 0; i < discs; ++i) test::add_disc(s, i + 1, Vec2(0.0, r + 2.0 * r * i), r * (1.0 - 0.02 * i), m.grain);
  test::add_line_wall(s, 100, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  s.params.gravity = Vec2(0.0, -9.81);
  s.params.skin = 0.2 * r;
  s.params.local_damping = 0.7;
  s.params.dt = 0.1 * std::sqrt(2000.0 * std::numbers::pi * r * r / law.kn);
  core::Engine e = core::serial_engine(std::move(s));
  for (int k = 0; k < 40000; ++k) e.step();
  return e;
}

double weight(const core::SystemState& s) {
  double w = 0.0;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) w += s.bodies.mass[k] * 9.81;
  return w;
}

}  // namespace

TEST_CASE("a disc at rest on a wall carries its weight", "[walls]") {
  core::Engine e = column(1);
  e.diagnostics();  // the engine sums the wall resultants when someone looks
  const core::SystemState& s = e.state();
  CHECK(s.walls[0].normal_stress() * s.walls[0].length == Approx(weight(s)).epsilon(1e-6));
  CHECK(s.walls[0].force.x() == Approx(0.0).margin(1e-9 * weight(s)));
}

TEST_CASE("a column of discs carries its summed weight at the bottom", "[walls]") {
  core::Engine e = column(8);
  const core::SystemState& s = e.state();
  const core::Diagnostics d = e.diagnostics();
  CHECK(d.disc_contacts == 7);
  CHECK(-s.walls[0].force.y() == Approx(weight(s)).epsilon(1e-6));
  CHECK(d.unbalanced_force < 1e-6);
  CHECK(d.coordination == Approx(2.0 * 7.0 / 8.0));
  CHECK(d.bonds_intact == 0);
  CHECK(d.bonds_broken == 0);
}

TEST_CASE("the unbalanced-force ratio of a free fall is infinite, of a half-supported pair is one half", "[walls]") {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  test::add_disc(s, 1, Vec2(0.0, 1.0), 0.01, m.grain);
  s.params.gravity = Vec2(0.0, -9.81);
  s.params.skin = 0.002;
  s.params.dt = 1e-5;
  const core::SystemParams params = s.params;
  core::Engine falling = core::serial_engine(std::move(s));
  CHECK(falling.diagnostics().unbalanced_force == std::numeric_limits<double>::infinity());
  // A second, identical disc resting on the wall at exactly its weight: the falling disc
  // has |F| = mg, the resting one 0, the one contact mg, so the ratio is (mg/2)/mg.
  core::SystemState t;
  test::add_materials(t, 2000.0, law, law);
  const double r = 0.01;
  const double mg = 2000.0 * std::numbers::pi * r * r * 9.81;
  test::add_disc(t, 1, Vec2(0.0, 1.0), r, m.grain);
  test::add_disc(t, 2, Vec2(0.0, r - mg / law.kn), r, m.grain);
  test::add_line_wall(t, 100, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  t.params = params;
  core::Engine pair = core::serial_engine(std::move(t));
  CHECK(pair.diagnostics().unbalanced_force == Approx(0.5).epsilon(1e-9));
}
