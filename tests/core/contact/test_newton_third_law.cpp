// Pair forces obey Newton's third law, and a body's force does not depend on the
// order in which bodies are stored (canonical summation by partner gid).
#include <algorithm>
#include <numeric>
#include <random>

#include <catch2/catch.hpp>

#include "core/integration/leapfrog.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

// A jammed random cluster with friction, rotation and damping, built in `order`.
core::Engine make_cluster(const std::vector<int>& order, bool with_wall, int steps) {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 4.0e5, 0.5, 20.0, 5.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec2> x(order.size());
  std::vector<Vec2> v(order.size());
  std::vector<double> w(order.size());
  std::vector<double> r(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    x[i] = Vec2(0.1 * u(rng), 0.1 * u(rng));
    v[i] = Vec2(u(rng) - 0.5, u(rng) - 0.5);
    w[i] = 10.0 * (u(rng) - 0.5);
    r[i] = 0.008 + 0.006 * u(rng);
  }
  for (const int i : order)
    test::add_disc(s, 100 + i, x[static_cast<std::size_t>(i)], r[static_cast<std::size_t>(i)], m.grain,
                   v[static_cast<std::size_t>(i)], w[static_cast<std::size_t>(i)]);
  if (with_wall) test::add_line_wall(s, 1, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  s.params.skin = 0.002;
  s.params.dt = 1e-6;
  s.params.local_damping = 0.3;
  core::Engine e = core::serial_engine(std::move(s));
  for (int k = 0; k < steps; ++k) e.step();
  return e;
}

}  // namespace

TEST_CASE("contact forces and torques sum to zero over all bodies", "[contact]") {
  std::vector<int> order(60);
  std::iota(order.begin(), order.end(), 0);
  core::Engine e = make_cluster(order, false, 0);  // prepare() evaluated the contacts, nothing moved
  REQUIRE(e.diagnostics().disc_contacts > 20);
  const core::SystemState& s = e.state();
  Vec2 total = Vec2::Zero();
  double moment = 0.0;  // about the origin: Σ (T_k + x_k × F_k)
  double scale = 0.0;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    Vec2 force;
    double torque;
    core::body_contact_resultant(s.bodies, s.discs, s.disc_rows(), s.wall_pairs(), s.sheet_pairs(), k, force, torque);
    total += force;
    moment += torque + core::cross(s.bodies.x[k], force);
    scale += force.norm();
  }
  REQUIRE(scale > 0.0);
  CHECK(total.norm() <= 1e-12 * scale);
  CHECK(std::abs(moment) <= 1e-12 * scale * 0.1);
}

TEST_CASE("body forces are bitwise unchanged when storage order is shuffled", "[contact]") {
  std::vector<int> order(60);
  std::iota(order.begin(), order.end(), 0);
  const core::Engine reference_run = make_cluster(order, true, 20);
  const core::SystemState& reference = reference_run.state();
  std::mt19937 rng(3);
  std::shuffle(order.begin(), order.end(), rng);
  const core::Engine shuffled_run = make_cluster(order, true, 20);
  const core::SystemState& shuffled = shuffled_run.state();
  for (std::size_t k = 0; k < reference.bodies.size(); ++k) {
    const std::size_t j = test::body_index(shuffled, reference.bodies.gid[k]);
    CHECK(shuffled.bodies.force[j] == reference.bodies.force[k]);
    CHECK(shuffled.bodies.torque[j] == reference.bodies.torque[k]);
    CHECK(shuffled.bodies.x[j] == reference.bodies.x[k]);
  }
}
