// Spar elements on their own (DESIGN §2.6, eq. 1–3): tension only, T = J·ε exact at
// rest and in tension, zero in compression; a free chain keeps its momentum; a chain
// hanging between two fixed points settles to the catenary; a chain's own local damping
// replaces the run's; the interface resistance is the grains' pull on the nodes; a
// guided pull holds the head along the pull only.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/sheets/element_forces.hpp"

using namespace geospar;
using core::Vec2;

namespace {

core::SheetSpec spec(double J, double areal_mass, double element_length) {
  core::SheetSpec s;
  s.name = "sheet";
  s.stiffness = J;
  s.areal_mass = areal_mass;
  s.element_length = element_length;
  return s;
}

}  // namespace

TEST_CASE("a spar element carries J·ε in tension and nothing in compression", "[sheets]") {
  core::SheetStore s;
  const double J = 2.0e5, l0 = 0.1;
  core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(l0, 0.0)}, spec(J, 0.5, l0), 0, 0);
  REQUIRE(s.elements() == 1);
  CHECK(s.rest_length[0] == l0);
  CHECK(s.mass[0] == Approx(0.5 * 0.5 * l0));

  core::update_element_tensions(s);  // at rest length
  CHECK(s.strain[0] == 0.0);
  CHECK(s.tension[0] == 0.0);

  s.x[1] = Vec2(0.0, 1.02 * l0);  // stretched by 2 %, turned upright
  core::update_element_tensions(s);
  CHECK(s.strain[0] == Approx(0.02).epsilon(1e-12));
  CHECK(s.tension[0] == Approx(J * 0.02).epsilon(1e-12));
  core::sum_node_forces(s, Vec2::Zero());
  // The element pulls its nodes together along its axis.
  CHECK(s.force[0].y() == Approx(J * 0.02).epsilon(1e-12));
  CHECK(s.force[1].y() == Approx(-J * 0.02).epsilon(1e-12));
  CHECK(std::abs(s.force[0].x()) < 1e-12);

  s.x[1] = Vec2(0.97 * l0, 0.0);  // compressed by 3 %
  core::update_element_tensions(s);
  CHECK(s.strain[0] == Approx(-0.03).epsilon(1e-12));
  CHECK(s.tension[0] == 0.0);
  core::sum_node_forces(s, Vec2::Zero());
  CHECK(s.force[0] == Vec2::Zero());
  CHECK(s.force[1] == Vec2::Zero());
}

TEST_CASE("a mass scale adds inertia, not weight", "[sheets]") {
  core::SheetStore s;
  core::SheetSpec scaled = spec(2.0e5, 0.5, 0.1);
  scaled.mass_scale = 10.0;
  core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.1, 0.0)}, scaled, 0, 0);
  CHECK(s.mass[0] == Approx(10.0 * 0.5 * 0.5 * 0.1));  // ten times the lumped mass
  core::update_element_tensions(s);
  core::sum_node_forces(s, Vec2(0.0, -9.81));
  CHECK(s.force[0].y() == Approx(-0.5 * 0.5 * 0.1 * 9.81).epsilon(1e-12));  // the true weight
}

TEST_CASE("a chain's own local damping replaces the run's", "[sheets]") {
  // One leap-frog step of a free node under a constant force f from rest: v = dt·(1 − α)·f/m
  // (Cundall, F − α·|F|·sign(v)).
  for (const double own : {0.0, 0.5}) {
    core::SheetStore s;
    core::SheetSpec damped = spec(2.0e5, 0.5, 0.1);
    damped.local_damping = own;
    core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.1, 0.0)}, damped, 0, 0);
    core::update_element_tensions(s);
    core::sum_node_forces(s, Vec2(0.0, -9.81));
    const double dt = 1e-4, run_alpha = 0.7;
    core::integrate_nodes(s, run_alpha, dt, 0.0);
    CHECK(s.v[0].y() == Approx(-dt * (1.0 - own) * 9.81).epsilon(1e-12));
  }
  core::SheetStore s;
  core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.1, 0.0)}, spec(2.0e5, 0.5, 0.1), 0, 0);
  core::update_element_tensions(s);
  core::sum_node_forces(s, Vec2(0.0, -9.81));
  core::integrate_nodes(s, 0.7, 1e-4, 0.0);
  CHECK(s.v[0].y() == Approx(-1e-4 * 0.3 * 9.81).epsilon(1e-12));  // none of its own: the run's
  core::SheetSpec bad = spec(2.0e5, 0.5, 0.1);
  bad.local_damping = 1.0;
  CHECK_THROWS_WITH(core::add_sheet(s, {Vec2(0.0, 1.0), Vec2(0.1, 1.0)}, bad, 1, 2),
                    Catch::Matchers::Contains("local damping must be in [0, 1)"));
}

TEST_CASE("the interface resistance is the grains' pull on the nodes along the pull", "[sheets]") {
  core::SheetStore s;
  core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.3, 0.0)}, spec(2.0e5, 0.5, 0.1), 0, 0);
  REQUIRE(s.nodes() == 4);
  CHECK(core::read_sheet(s, 0).interface_resistance == 0.0);  // no pull
  s.motion[0] = core::NodeMotion::driven;
  s.drive_velocity[0] = Vec2(-0.003, -0.004);  // û = (−0.6, −0.8)
  s.contact_force = {Vec2(1.0, 0.0), Vec2(2.0, 5.0), Vec2(0.0, -1.0), Vec2(4.0, 2.0)};
  // −Σ f·û = 0.6·Σfx + 0.8·Σfy = 0.6·7 + 0.8·6
  CHECK(core::read_sheet(s, 0).interface_resistance == Approx(0.6 * 7.0 + 0.8 * 6.0).epsilon(1e-14));
}

TEST_CASE("a guided pull prescribes the head's motion along the pull, not across it", "[sheets]") {
  // Two free-falling nodes 0.1 m apart along x (gravity across the pull, no damping),
  // the head (node 0) pulled at v along −x: the element stretches and pulls the other
  // node along x only, so with a guided head both fall alike, exactly as leap-frog
  // integrates a constant force: y_n = −g·dt²·n(n+1)/2. Held across, the head stays at
  // y = 0 and carries its weight (within the tilted element's share, 5e-4 of it). Either
  // way x = −v·t and the pull tension is J·ε (a soft J: the other node barely moves).
  const double J = 20.0, v = 0.01, g = 9.81, dt = 1e-4;
  const int n = 50;
  for (const bool free_across : {false, true}) {
    core::SheetStore s;
    core::SheetSpec undamped = spec(J, 0.5, 0.1);
    undamped.local_damping = 0.0;
    core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.1, 0.0)}, undamped, 0, 0);
    s.chains[0].pull_free_across = free_across;
    s.motion[0] = core::NodeMotion::driven;
    s.drive_velocity[0] = Vec2(-v, 0.0);
    for (int k = 0; k < n; ++k) {
      core::update_element_tensions(s);
      core::sum_node_forces(s, Vec2(0.0, -g));
      core::integrate_nodes(s, 0.0, dt, k * dt);
    }
    INFO("free across: " << free_across);
    const double fallen = -g * dt * dt * n * (n + 1) / 2.0;
    CHECK(s.x[0].x() == Approx(-v * n * dt).epsilon(1e-12));
    REQUIRE(s.tension[0] > 0.0);
    // Held, the element tilts by θ ≈ 1e-3: T·cos θ along the pull.
    CHECK(core::pull_tension(s, 0) == Approx(s.tension[0]).epsilon(free_across ? 1e-12 : 1e-5));
    if (free_across) {
      CHECK(s.x[0].y() == Approx(fallen).epsilon(1e-12));
      CHECK(s.x[1].y() == Approx(fallen).epsilon(1e-12));
      CHECK(s.reaction[0].y() == 0.0);
    } else {
      CHECK(s.x[0].y() == 0.0);
      CHECK(s.reaction[0].y() == Approx(s.mass[0] * g).epsilon(1e-3));
    }
  }
}

TEST_CASE("released before its pull, a free-across head is guided; a clamped one stays fixed", "[sheets]") {
  // The head (node 0) fixed during the preparation, its pull armed later: released, a
  // pull_free_across head falls with the free node (both under gravity only, no
  // element tension: y = −g·dt²·n(n+1)/2) but keeps its x; a clamped head stays put.
  // start_pulls then arms either.
  const double g = 9.81, dt = 1e-4;
  const int n = 20;
  for (const bool free_across : {false, true}) {
    core::SheetStore s;
    core::SheetSpec undamped = spec(20.0, 0.5, 0.1);
    undamped.local_damping = 0.0;
    core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.1, 0.0)}, undamped, 0, 0);
    s.chains[0].pull_free_across = free_across;
    s.motion[0] = core::NodeMotion::fixed;
    s.drive_velocity[0] = Vec2(-0.01, 0.0);
    s.drive_start[0] = 0.5;  // the delay after the preparation
    core::release_held_nodes(s);
    INFO("free across: " << free_across);
    CHECK(s.motion[0] == (free_across ? core::NodeMotion::guided : core::NodeMotion::fixed));
    for (int k = 0; k < n; ++k) {
      core::update_element_tensions(s);
      core::sum_node_forces(s, Vec2(0.0, -g));
      core::integrate_nodes(s, 0.0, dt, 10.0 + k * dt);  // long past the delay: not pulling yet
    }
    CHECK(s.x[0].x() == 0.0);
    CHECK(s.x[0].y() == (free_across ? Approx(-g * dt * dt * n * (n + 1) / 2.0).epsilon(1e-12) : Approx(0.0)));
    CHECK(core::start_pulls(s, 1.0) == 1);
    CHECK(s.motion[0] == core::NodeMotion::driven);
    CHECK(s.drive_start[0] == 1.5);
  }
}

TEST_CASE("a sheet laid on a levelled deposit rests on it; its part down a trench face and at its lip stays held",
          "[sheets]") {
  // An L laid at y = 0: 0.2 m along the surface, then 0.1 m down a face, in elements of
  // 0.05 m. The deposit it was laid on ends 0.01 m before the corner (the trench is dug
  // there). Held while the samples are prepared; release_laid_nodes_over(deposit, 0)
  // frees the 4 nodes at or above the level over the deposit (x = 0 … 0.15), not the
  // corner node over the trench, nor those below the level (the face), nor any of a
  // chain not yet laid.
  const core::Polygon deposit{{Vec2(-1.0, -1.0), Vec2(0.19, -1.0), Vec2(0.19, 1.0), Vec2(-1.0, 1.0)}};
  for (const bool laid : {true, false}) {
    core::SheetStore s;
    core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.2, 0.0), Vec2(0.2, -0.1)}, spec(1e5, 1.0, 0.05), 0, 0);
    REQUIRE(s.nodes() == 7);
    s.chains[0].laid = laid;
    for (std::size_t q = 0; q < s.nodes(); ++q) s.motion[q] = core::NodeMotion::held;
    INFO("laid: " << laid);
    CHECK(core::release_laid_nodes_over(s, deposit, 0.0) == (laid ? 4 : 0));
    for (std::size_t q = 0; q < s.nodes(); ++q)
      CHECK(s.motion[q] ==
            (laid && s.x[q].y() >= 0.0 && s.x[q].x() < 0.19 ? core::NodeMotion::free : core::NodeMotion::held));
  }
}

TEST_CASE("a polyline is split into equal elements no longer than asked", "[sheets]") {
  core::SheetStore s;
  core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(1.0, -0.25)}, spec(1e5, 1.0, 0.3), 7, 100);
  // ⌈1/0.3⌉ = 4 elements of 0.25, then ⌈0.25/0.3⌉ = 1 of 0.25.
  REQUIRE(s.elements() == 5);
  REQUIRE(s.nodes() == 6);
  for (std::size_t e = 0; e < 5; ++e) CHECK(s.rest_length[e] == Approx(0.25));
  CHECK(s.x[4] == Vec2(1.0, 0.0));
  CHECK(s.node_gid.front() == 100);
  CHECK(s.element_gid.back() == 104);
  double mass = 0.0;
  for (const double m : s.mass) mass += m;
  CHECK(mass == Approx(1.25));  // ρ_A × length
  CHECK_THROWS_WITH(core::add_sheet(s, {Vec2(0, 0), Vec2(0, 0)}, spec(1e5, 1.0, 0.3), 8, 200),
                    Catch::Matchers::Contains("coincide"));
  CHECK_THROWS_WITH(core::add_sheet(s, {Vec2(0, 0), Vec2(1, 0)}, spec(0.0, 1.0, 0.3), 8, 200),
                    Catch::Matchers::Contains("tensile stiffness J"));
}

TEST_CASE("a free stretched chain keeps its momentum", "[sheets]") {
  core::SheetStore s;
  core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(1.0, 0.0)}, spec(1e4, 0.8, 0.1), 0, 0);
  // Stretch it unevenly and throw it.
  for (std::size_t q = 0; q < s.nodes(); ++q) {
    s.x[q] *= 1.0 + 0.05 * std::sin(3.0 * static_cast<double>(q));
    s.v[q] = Vec2(0.3, -0.1 + 0.02 * static_cast<double>(q));
  }
  auto momentum = [&] {
    Vec2 p = Vec2::Zero();
    for (std::size_t q = 0; q < s.nodes(); ++q) p += s.mass[q] * s.v[q];
    return p;
  };
  const Vec2 p0 = momentum();
  const double dt = 0.2 * core::node_critical_time_step(s, 0, 0.0);
  for (int step = 0; step < 20000; ++step) {
    core::update_element_tensions(s);
    core::sum_node_forces(s, Vec2::Zero());
    core::integrate_nodes(s, 0.0, dt, 0.0);
  }
  CHECK((momentum() - p0).norm() < 1e-12 * p0.norm() + 1e-14);
  double largest = 0.0;
  for (const double t : s.tension) largest = std::max(largest, t);
  CHECK(largest > 0.0);  // it did carry tension while flying
}

TEST_CASE("a chain hanging between two fixed points settles to the catenary", "[sheets]") {
  // Supports at x = ±a, chain length L: the inextensible catenary y = c·cosh(x/c)
  // with L = 2c·sinh(a/c) has sag c·(cosh(a/c) − 1). A stiff J (strain ~1e-5) and
  // 40 elements make the discrete chain's sag match within 1 %.
  const double a = 0.5, L = 1.2, rho_A = 0.5, g = 9.81;
  double c = 0.5;  // Newton on f(c) = 2c·sinh(a/c) − L
  for (int k = 0; k < 100; ++k) {
    const double f = 2.0 * c * std::sinh(a / c) - L;
    const double df = 2.0 * std::sinh(a / c) - 2.0 * a / c * std::cosh(a / c);
    c -= f / df;
  }
  REQUIRE(2.0 * c * std::sinh(a / c) == Approx(L).epsilon(1e-12));
  const double sag = c * (std::cosh(a / c) - 1.0);

  core::SheetStore s;
  const double leg = 0.5 * L, depth = std::sqrt(leg * leg - a * a);  // start as a V of the right length
  core::add_sheet(s, {Vec2(-a, 0.0), Vec2(0.0, -depth), Vec2(a, 0.0)}, spec(1e6, rho_A, L / 40.0), 0, 0);
  s.motion.front() = core::NodeMotion::fixed;
  s.motion.back() = core::NodeMotion::fixed;
  const double dt = 0.5 * core::node_critical_time_step(s, 0, 0.0);
  double lowest = 0.0;
  for (int step = 0; step < 400000; ++step) {
    core::update_element_tensions(s);
    core::sum_node_forces(s, Vec2(0.0, -g));
    core::integrate_nodes(s, 0.3, dt, 0.0);
  }
  double speed = 0.0;
  for (std::size_t q = 0; q < s.nodes(); ++q) {
    lowest = std::min(lowest, s.x[q].y());
    speed = std::max(speed, s.v[q].norm());
  }
  INFO("analytic sag " << sag << " m, chain sag " << -lowest << " m");
  CHECK(speed < 1e-6);
  CHECK(-lowest == Approx(sag).epsilon(0.01));
  // The supports carry the chain's weight.
  const double weight = rho_A * L * g;
  CHECK(s.reaction.front().y() + s.reaction.back().y() == Approx(weight).epsilon(1e-6));
  // Horizontal tension at the lowest point: H = ρ_A·g·c.
  double tension_min = 1e300;
  for (const double t : s.tension) tension_min = std::min(tension_min, t);
  CHECK(tension_min == Approx(rho_A * g * c).epsilon(0.02));
}
