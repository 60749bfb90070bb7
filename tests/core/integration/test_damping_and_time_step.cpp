// Cundall local damping and the critical time-step estimate against hand values.
#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

TEST_CASE("local damping scales a free fall to g(1 - alpha)", "[integration]") {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  test::add_disc(s, 1, Vec2(0.0, 0.0), 0.01, m.grain, Vec2(0.0, -1e-3));
  s.params.gravity = Vec2(0.0, -10.0);
  s.params.local_damping = 0.3;
  s.params.skin = 0.002;
  s.params.dt = 1e-4;
  core::Engine e = core::serial_engine(std::move(s));
  for (int k = 0; k < 1000; ++k) e.step();
  // Force and velocity point the same way: F_d = m·g·(1 − α) throughout.
  CHECK(e.state().bodies.v[0].y() == Approx(-1e-3 - 10.0 * 0.7 * 0.1).epsilon(1e-12));
}

TEST_CASE("the critical time step is sqrt(m/K) of the stiffest contact", "[integration]") {
  core::SystemState s;
  const double kn = 1.0e6;
  const double ks = 0.8e6;  // rotation: sqrt(I/(ks r²)) = sqrt(m/(2 ks)) < sqrt(m/kn)
  const core::ContactParams law{kn, ks, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  const double r = 0.01;
  test::add_disc(s, 1, Vec2(0.0, 0.0), r, m.grain);
  s.params.skin = 0.002;
  const double mass = 2000.0 * std::numbers::pi * r * r;
  CHECK(core::serial_engine(s).critical_time_step() == Approx(std::sqrt(mass / (2.0 * ks))).epsilon(1e-12));
  // A disc between two others: K = 2 kn for translation, 2·ks·r² for rotation.
  test::add_disc(s, 2, Vec2(2.0 * r - 1e-4, 0.0), r, m.grain);
  test::add_disc(s, 3, Vec2(-2.0 * r + 1e-4, 0.0), r, m.grain);
  CHECK(core::serial_engine(std::move(s)).critical_time_step() ==
        Approx(std::sqrt(mass / (2.0 * 2.0 * ks))).epsilon(1e-9));
}
