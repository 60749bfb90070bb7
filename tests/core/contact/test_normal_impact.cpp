// Two-disc normal impact against the spring–dashpot solution:
// m_eff·δ'' = −kn·δ − m_eff·γn·δ', contact time π/ω_d, restitution exp(−π ζ/√(1−ζ²));
// a pair given its damping ratio ζn restitutes the same at any disc size.
#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

struct Impact {
  double duration;
  double restitution;
};

Impact collide(double gamma_n, double damping_ratio = 0.0, double r = 0.01) {
  core::SystemState s;
  core::ContactParams law{1.0e5, 0.0, 0.0, gamma_n, 0.0};
  law.damping_ratio_n = damping_ratio;
  const auto m = test::add_materials(s, 1000.0, law, law);
  const double v0 = 0.1;
  test::add_disc(s, 1, Vec2(-r - 1e-4, 0.0), r, m.grain, Vec2(v0, 0.0));
  test::add_disc(s, 2, Vec2(r + 1e-4, 0.0), r, m.grain, Vec2(-v0, 0.0));
  s.params.gravity = Vec2::Zero();
  s.params.skin = 0.2 * r;
  const double mass = 1000.0 * std::numbers::pi * r * r;
  const double t_contact = std::numbers::pi * std::sqrt(0.5 * mass / law.kn);
  s.params.dt = t_contact / 2000.0;
  core::Engine e = core::serial_engine(std::move(s));
  double start = -1.0;
  double end = -1.0;
  for (int k = 0; k < 100000 && end < 0.0; ++k) {
    e.step();
    const bool touching = e.diagnostics().disc_contacts > 0;
    if (touching && start < 0.0) start = e.time();
    if (!touching && start >= 0.0) end = e.time();
  }
  REQUIRE(end > 0.0);
  const core::SystemState& st = e.state();
  const auto a = test::body_index(st, 1);
  const auto b = test::body_index(st, 2);
  const double v_after = st.bodies.v[b].x() - st.bodies.v[a].x();
  return {end - start, v_after / (2.0 * v0)};
}

}  // namespace

TEST_CASE("undamped normal impact lasts pi*sqrt(m_eff/kn) and restitutes fully", "[contact]") {
  const double r = 0.01;
  const double mass = 1000.0 * std::numbers::pi * r * r;
  const double expected = std::numbers::pi * std::sqrt(0.5 * mass / 1.0e5);
  const Impact impact = collide(0.0);
  CHECK(impact.duration == Approx(expected).epsilon(0.01));
  CHECK(impact.restitution == Approx(1.0).epsilon(1e-3));
}

TEST_CASE("viscous normal impact gives the spring-dashpot restitution", "[contact]") {
  const double r = 0.01;
  const double mass = 1000.0 * std::numbers::pi * r * r;
  const double omega0 = std::sqrt(1.0e5 / (0.5 * mass));
  const double gamma_n = 0.4 * omega0;  // ζ = 0.2
  const double zeta = gamma_n / (2.0 * omega0);
  const double expected_e = std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
  const double expected_t = std::numbers::pi / (omega0 * std::sqrt(1.0 - zeta * zeta));
  const Impact impact = collide(gamma_n);
  CHECK(impact.restitution == Approx(expected_e).epsilon(0.01));
  CHECK(impact.duration == Approx(expected_t).epsilon(0.01));
}

TEST_CASE("a damping ratio gives its restitution at any disc size", "[contact]") {
  const double zeta = 0.2;
  const double expected_e = std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
  for (const double r : {0.002, 0.01, 0.05}) {  // masses over 625×: a rate γn would give ζ over 25×
    INFO("radius " << r);
    const double mass = 1000.0 * std::numbers::pi * r * r;
    const double omega0 = std::sqrt(1.0e5 / (0.5 * mass));
    const Impact impact = collide(0.0, zeta, r);
    CHECK(impact.restitution == Approx(expected_e).epsilon(0.01));
    CHECK(impact.duration == Approx(std::numbers::pi / (omega0 * std::sqrt(1.0 - zeta * zeta))).epsilon(0.01));
  }
}
