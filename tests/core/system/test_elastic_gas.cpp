// An undamped frictionless elastic gas between two walls conserves energy (kinetic
// + contact elastic) and the momentum along the free direction x.
#include <random>

#include <catch2/catch.hpp>

#include "core/diagnostics/exact_sum.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

TEST_CASE("an elastic gas conserves energy over 1e5 steps and free-direction momentum", "[system]") {
  core::SystemState s;
  const core::ContactParams law{1.0e4, 0.0, 0.0, 0.0, 0.0};
  const auto m = test::add_materials(s, 1000.0, law, law);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 0.01;
  int gid = 1;
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 10; ++ix)
      test::add_disc(s, gid++, Vec2(0.03 * ix, 0.015 + 0.03 * iy), r * (1.0 + 0.2 * u(rng)), m.grain,
                     Vec2(u(rng), u(rng)));
  test::add_line_wall(s, 1000, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  test::add_line_wall(s, 1001, Vec2(0.0, 0.3), Vec2(0.0, -1.0), m.wall);
  s.params.gravity = Vec2::Zero();
  s.params.skin = 0.3 * r;
  const double mass = 1000.0 * std::numbers::pi * (0.8 * r) * (0.8 * r);
  s.params.dt = 0.02 * std::sqrt(mass / law.kn);
  core::Engine e = core::serial_engine(std::move(s));
  const core::SystemState& st = e.state();
  auto momentum_x = [&] {
    core::ExactSum p;
    for (std::size_t k = 0; k < st.bodies.size(); ++k) p.add(st.bodies.mass[k] * st.bodies.v[k].x());
    return p.value();
  };
  auto energy = [&] {
    const auto d = e.diagnostics();
    return d.kinetic_energy + d.elastic_energy;
  };
  const double e0 = energy();
  const double p0 = momentum_x();
  double scale = 0.0;
  for (std::size_t k = 0; k < st.bodies.size(); ++k) scale += st.bodies.mass[k] * st.bodies.v[k].norm();
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    e.step();
    if (k % 1000 == 999) worst = std::max(worst, std::abs(energy() - e0) / e0);
  }
  REQUIRE(e.diagnostics().kinetic_energy > 0.5 * e0);  // the gas is still moving
  CHECK(st.list_builds() > 10);                        // particles really moved about
  CHECK(worst < 1e-3);
  CHECK(std::abs(momentum_x() - p0) <= 1e-12 * scale);
}
