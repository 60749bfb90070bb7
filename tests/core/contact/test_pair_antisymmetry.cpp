// The disc-pair law is exactly antisymmetric (DESIGN §2.2): evaluated from either disc
// of a pair it gives the negated force, the swapped torques and the same history, bit
// for bit, over random geometries, velocities, stiffnesses, dashpots and bond states,
// sticking and sliding; and the scalar tangential spring turns with the contact.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "core/contact/bond_models.hpp"
#include "core/contact/pair_forces.hpp"

using namespace geospar::core;

namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST_CASE("a disc pair evaluated from either side gives opposite forces, bit for bit", "[contact]") {
  std::mt19937_64 random(2026);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> positive(0.1, 1.0);
  int touching = 0, sliding = 0, bonded = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    ContactParams p;
    p.kn = 1e6 * positive(random);
    p.ks = 0.5 * p.kn * positive(random);
    p.tan_friction = positive(random);
    p.gamma_n = 50.0 * positive(random);
    p.gamma_t = trial % 2 ? 10.0 * positive(random) : 0.0;
    p.damping_ratio_n = trial % 3 == 0 ? 0.3 * positive(random) : 0.0;
    if (trial % 4 == 0) {
      p.cohesion_n = 1e4 * positive(random);
      p.cohesion_s = 1e4 * positive(random);
      p.bond_holds = find_bond_model(trial % 8 == 0 ? "strength" : "mohr-coulomb");
    }
    const double ra = 0.01 * positive(random), rb = 0.01 * positive(random);
    const Vec2 xa(unit(random), unit(random));
    const Vec2 direction = Vec2(unit(random), unit(random)).normalized();
    const DiscKinematics a{xa, Vec2(unit(random), unit(random)), 10.0 * unit(random), ra};
    const DiscKinematics b{xa + (ra + rb) * (1.0 + 0.02 * unit(random)) * direction, Vec2(unit(random), unit(random)),
                           10.0 * unit(random), rb};
    const PairDashpots c = pair_dashpots(p, 0.1 * positive(random));
    ContactHistory from_a{50.0 * unit(random), trial % 4 == 0 ? BondState::intact : BondState::none};
    ContactHistory from_b = from_a;
    const double dt = 1e-5;
    const DiscPairContact ab = disc_pair_contact(p, c, dt, a, b, from_a);
    const DiscPairContact ba = disc_pair_contact(p, c, dt, b, a, from_b);
    INFO("trial " << trial);
    REQUIRE(ab.touching == ba.touching);
    // Exact equality (== does not tell +0 from −0: the zeros of pairs apart; touching pairs are compared by bits).
    REQUIRE(ba.force.x() == -ab.force.x());
    REQUIRE(ba.force.y() == -ab.force.y());
    REQUIRE(ba.torque_a == ab.torque_b);
    REQUIRE(ba.torque_b == ab.torque_a);
    if (ab.touching) REQUIRE((same_bits(ba.force.x(), -ab.force.x()) && same_bits(ba.force.y(), -ab.force.y())));
    REQUIRE(same_bits(from_b.shear, from_a.shear));
    REQUIRE(from_b.bond == from_a.bond);
    touching += ab.touching;
    bonded += from_a.bond == BondState::intact;
    const double fn = ab.force.dot((b.x - a.x).normalized());
    sliding += ab.touching && from_a.bond != BondState::intact && fn > 0.0 &&
               (ab.force - fn * (b.x - a.x).normalized()).norm() >= (1.0 - 1e-9) * p.tan_friction * fn;
  }
  // The cases the trials were meant to cover were met.
  CHECK(touching > 5000);
  CHECK(sliding > 500);
  CHECK(bonded > 500);
}

TEST_CASE("the scalar shear spring turns with the contact and loads along the tangent", "[contact]") {
  // Disc b sliding slowly past a fixed a: the stored shear force is −ks·(vt·dt) per step
  // along t = ẑ×n, whatever the direction of n.
  ContactParams p;
  p.kn = 1e6;
  p.ks = 4e5;
  p.tan_friction = 10.0;  // no slip
  for (const double angle : {0.0, 1.0, 2.5, -2.0}) {
    const Vec2 n(std::cos(angle), std::sin(angle));
    const Vec2 t(-n.y(), n.x());
    const DiscKinematics a{Vec2::Zero(), Vec2::Zero(), 0.0, 0.01};
    const DiscKinematics b{0.0199 * n, 0.01 * t, 0.0, 0.01};
    ContactHistory h;
    const double dt = 1e-4;
    const DiscPairContact c = disc_pair_contact(p, PairDashpots{}, dt, a, b, h);
    CHECK(h.shear == Approx(-p.ks * 0.01 * dt));
    CHECK(c.force.dot(t) == Approx(h.shear));
    CHECK(c.force.dot(n) == Approx(p.kn * 1e-4));
    // The shear force acts at the contact point: −arm·Ft about each centre.
    CHECK(c.torque_a == Approx(-(0.01 - 0.5e-4) * h.shear));
    CHECK(c.torque_b == Approx(c.torque_a));
  }
}
