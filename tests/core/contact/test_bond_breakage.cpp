// Local cohesion (DESIGN §2.3, paper eq. 4): a bonded pair pulled apart breaks when
// its tension reaches Rn = Cn·min(di, dj), sheared apart when its shear force reaches
// Rs = Cs·min(di, dj) (or Rs + Fn·tan μ for "mohr-coulomb"), each within one step's
// force increment; after breaking the pair carries no tension.
#include <catch2/catch.hpp>

#include <algorithm>

#include "core/contact/bond_models.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

constexpr double r = 0.01;      // both discs, m: min(di, dj) = 2r
constexpr double cn = 192.0e3;  // the paper's sandy silt, Pa
constexpr double cs = 96.0e3;
constexpr double tan_friction = 0.64;  // tan 32.6°

// A system of the sandy silt's contact law with the bond model `model`, no gravity,
// and two touching discs (overlap `overlap`, along x).
core::SystemState silt_pair(double overlap, const char* model) {
  core::SystemState s;
  core::ContactParams law{1.5e7, 0.75e7, tan_friction, 0.0, 0.0};
  law.cohesion_n = cn;
  law.cohesion_s = cs;
  law.bond_holds = core::find_bond_model(model);
  REQUIRE(law.bond_holds != nullptr);
  const auto m = test::add_materials(s, 2700.0, law, law);
  test::add_disc(s, 1, Vec2(0.0, 0.0), r, m.grain);
  test::add_disc(s, 2, Vec2(2.0 * r - overlap, 0.0), r, m.grain);
  s.params.gravity = Vec2::Zero();
  s.params.skin = 0.2 * r;
  s.params.dt = 1.0e-5;
  return s;
}

// The pair of silt_pair with its bond made at activation, disc 1 held still and disc 2
// driven at `velocity`: both made so heavy that the contact force does not change their
// motion. The engine has no verb that sets bodies' motion between steps, so the drive is
// part of the set-up (the initial evaluation of prepare() already sees it).
core::Engine bonded_pair(double overlap, const char* model, const Vec2& velocity) {
  core::SystemState s = silt_pair(overlap, model);
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    s.bodies.mass[k] = 1.0e12;
    s.bodies.inertia[k] = 1.0e12;
  }
  s.bodies.v[test::body_index(s, 2)] = velocity;
  core::Engine e = core::serial_engine(std::move(s));
  e.activate_cohesion();
  REQUIRE(e.state().bonds_created == 1);
  REQUIRE(e.state().disc_rows().history[0].bond == core::BondState::intact);
  REQUIRE(e.state().disc_rows().history[1].bond == core::BondState::intact);
  return e;
}

struct PairRecord {
  std::vector<double> normal;   // Fn on b (compression positive), N/m
  std::vector<double> tangent;  // |Ft|, N/m
  std::vector<int> intact;      // 1 while the bond is intact after the step's evaluation
};

// Runs the driven pair of bonded_pair; records the pair after each step.
PairRecord drive(core::Engine& e, int steps) {
  const core::SystemState& s = e.state();
  PairRecord rec;
  for (int k = 0; k < steps; ++k) {
    // The step evaluates the contact at the positions it starts from.
    const Vec2 n = (s.discs.x[1] - s.discs.x[0]).normalized() * (s.discs.gid[1] > s.discs.gid[0] ? 1.0 : -1.0);
    e.step();
    // The row of the higher-gid disc: the force on it is the force on b.
    const auto& rows = s.disc_rows();
    const std::size_t b = s.discs.gid[1] > s.discs.gid[0] ? 1 : 0;
    double fn = 0.0;
    double ft = 0.0;
    int intact = 0;
    if (rows.size() > 0) {
      fn = rows.force[b].dot(n);
      ft = (rows.force[b] - fn * n).norm();
      intact = rows.history[static_cast<std::size_t>(rows.begin[b])].bond == core::BondState::intact;
    }
    rec.normal.push_back(fn);
    rec.tangent.push_back(ft);
    rec.intact.push_back(intact);
  }
  return rec;
}

// Index of the first step whose evaluation found the bond broken.
std::size_t break_step(const PairRecord& rec) {
  const auto it = std::find(rec.intact.begin(), rec.intact.end(), 0);
  REQUIRE(it != rec.intact.end());
  return static_cast<std::size_t>(it - rec.intact.begin());
}

double largest_increment(const std::vector<double>& f, std::size_t last) {
  double inc = 0.0;
  for (std::size_t k = 1; k < last; ++k) inc = std::max(inc, std::abs(f[k] - f[k - 1]));
  return inc;
}

}  // namespace

TEST_CASE("a bonded pair pulled apart breaks at Rn and then carries no tension", "[contact][bond]") {
  core::Engine e = bonded_pair(1.0e-7, "strength", Vec2(0.01, 0.0));
  const double rn = cn * 2.0 * r;
  const PairRecord rec = drive(e, 4000);
  const std::size_t broke = break_step(rec);
  REQUIRE(broke > 10);
  const double tension = -*std::min_element(rec.normal.begin(), rec.normal.begin() + static_cast<long>(broke));
  const double increment = largest_increment(rec.normal, broke);
  CHECK(increment < 1.0e-3 * rn);
  CHECK(tension <= rn);
  CHECK(tension >= rn - increment);
  // After the break: no force at all while apart, and the broken bond is counted.
  for (std::size_t k = broke; k < rec.normal.size(); ++k) REQUIRE(rec.normal[k] == 0.0);
  const core::Diagnostics d = e.diagnostics();
  CHECK(d.bonds_intact == 0);
  CHECK(d.bonds_broken == 1);
}

TEST_CASE("a bonded pair sheared apart breaks at Rs and then slides under Coulomb friction", "[contact][bond]") {
  const double overlap = 2.0e-5;
  core::Engine e = bonded_pair(overlap, "strength", Vec2(0.0, 0.01));
  const double rs = cs * 2.0 * r;
  const PairRecord rec = drive(e, 3000);
  const std::size_t broke = break_step(rec);
  const double peak = *std::max_element(rec.tangent.begin(), rec.tangent.begin() + static_cast<long>(broke));
  const double increment = largest_increment(rec.tangent, broke);
  CHECK(peak <= rs);
  CHECK(peak >= rs - increment);
  // Unbonded now: the shear force is held to the Coulomb limit of the compressive normal force.
  for (std::size_t k = broke; k < rec.normal.size(); ++k) {
    REQUIRE(rec.normal[k] >= 0.0);
    REQUIRE(rec.tangent[k] <= tan_friction * rec.normal[k] * (1.0 + 1e-9));
  }
  // Before breaking, the strength model allows shear far above the friction limit.
  CHECK(peak > 10.0 * tan_friction * rec.normal[broke - 1]);
}

TEST_CASE("the mohr-coulomb bond model adds the friction of the normal force to Rs", "[contact][bond]") {
  const double overlap = 2.0e-4;  // kn·δ = 3000 N/m of compression
  core::Engine e = bonded_pair(overlap, "mohr-coulomb", Vec2(0.0, 0.01));
  const double rs = cs * 2.0 * r;
  const PairRecord rec = drive(e, 6000);
  const std::size_t broke = break_step(rec);
  const double limit = rs + tan_friction * rec.normal[broke - 1];
  const double peak = rec.tangent[broke - 1];
  const double increment = largest_increment(rec.tangent, broke) + tan_friction * largest_increment(rec.normal, broke);
  CHECK(peak <= limit);
  CHECK(peak >= limit - increment);
  CHECK(peak > rs * 1.5);  // the friction part is a real share of the strength here
}

TEST_CASE("contacts made after the activation are purely frictional", "[contact][bond]") {
  core::SystemState s = silt_pair(1.0e-7, "strength");
  test::add_disc(s, 3, Vec2(0.0, 2.0 * r + 1.0e-4), r, s.discs.material[0], Vec2(0.0, -0.05));  // arrives later
  core::Engine e = core::serial_engine(std::move(s));
  e.activate_cohesion();
  REQUIRE(e.state().bonds_created == 1);
  core::Diagnostics d = e.diagnostics();
  for (int k = 0; k < 1000 && d.disc_contacts < 2; ++k) {
    e.step();
    d = e.diagnostics();
  }
  REQUIRE(d.disc_contacts == 2);  // disc 3 has arrived on disc 1
  CHECK(d.bonds_intact == 1);
  CHECK(core::bond_model_name(core::find_bond_model("mohr-coulomb")) == "mohr-coulomb");
  CHECK(core::find_bond_model("glue") == nullptr);
}
