// The AVX-512 and AVX2 row kernels give the scalar kernel's bits (pair_forces.hpp,
// RowKernel): rows of 1 to 20 random partners (apart, touching, sliding, bonded and
// broken), each evaluated by every kernel from the same state, compared by the bits of the disc's
// force and torque and of every entry's history and touching flag.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "core/contact/bond_models.hpp"
#include "core/contact/disc_row_kernels.hpp"
#include "core/contact/pair_forces.hpp"

using namespace geospar::core;

namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST_CASE("the vectorised row kernels give the scalar kernel's bits", "[contact]") {
  if (!avx512_rows_available()) WARN("this build does not target AVX-512: that kernel is the scalar one");
  if (!avx2_rows_available()) WARN("this build does not target AVX2: that kernel is the scalar one");
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> positive(0.1, 1.0);
  ContactTable table;
  const int grain = table.add_material("grain", 2000.0);
  ContactParams law;
  law.kn = 1e6;
  law.ks = 4e5;
  law.tan_friction = 0.5;
  law.cohesion_n = 2e4;
  law.cohesion_s = 1e4;
  law.bond_holds = find_bond_model("strength");
  table.set_pair(grain, grain, law);
  int sliding_rows = 0, bonded_rows = 0;
  const double dt = 1e-4;
  for (int trial = 0; trial < 3000; ++trial) {
    const int partners = 1 + trial % 20;
    DiscStore discs;
    discs.resize(static_cast<std::size_t>(partners) + 1);
    for (std::size_t d = 0; d < discs.size(); ++d) {
      discs.gid[d] = static_cast<std::int64_t>(d);
      discs.radius[d] = 0.01 * positive(random);
      discs.v[d] = Vec2(unit(random), unit(random));
      discs.omega[d] = 20.0 * unit(random);
      discs.material[d] = grain;
    }
    DiscRows rows;
    rows.begin = {0, partners};
    for (int k = 0; k < partners; ++k) {
      const std::size_t j = static_cast<std::size_t>(k) + 1;
      const double angle = 6.283185307179586 * positive(random);
      const double gap = (discs.radius[0] + discs.radius[j]) * (1.0 + 0.03 * unit(random));
      discs.x[j] = discs.x[0] + gap * Vec2(std::cos(angle), std::sin(angle));
      rows.partner.push_back(static_cast<std::int32_t>(j));
      const int kind = static_cast<int>(random() % 4);
      const BondState bond = kind == 0 ? BondState::intact : kind == 1 ? BondState::broken : BondState::none;
      rows.history.push_back({2.0 * unit(random), bond});
      rows.dashpots.push_back({0.5 * positive(random), trial % 2 ? 0.1 * positive(random) : 0.0});
      rows.touching.push_back(static_cast<std::uint8_t>(random() % 2));
    }
    rows.partner_material = {grain};
    rows.force.assign(1, Vec2::Zero());
    rows.torque.assign(1, 0.0);
    DiscRows wide_rows = rows;
    DiscRows avx2_rows = rows;
    disc_row_scalar(discs, table, dt, rows, 0);
    disc_row_avx512(discs, table, dt, wide_rows, 0);
    disc_row_avx2(discs, table, dt, avx2_rows, 0);
    INFO("trial " << trial << ", " << partners << " partners");
    for (const DiscRows* vector_rows : {&wide_rows, &avx2_rows}) {
      INFO((vector_rows == &wide_rows ? "AVX-512" : "AVX2"));
      REQUIRE(same_bits(rows.force[0].x(), vector_rows->force[0].x()));
      REQUIRE(same_bits(rows.force[0].y(), vector_rows->force[0].y()));
      REQUIRE(same_bits(rows.torque[0], vector_rows->torque[0]));
      for (std::size_t e = 0; e < rows.size(); ++e) {
        INFO("entry " << e);
        REQUIRE(same_bits(rows.history[e].shear, vector_rows->history[e].shear));
        REQUIRE(rows.history[e].bond == vector_rows->history[e].bond);
        REQUIRE(rows.touching[e] == vector_rows->touching[e]);
      }
    }
    bool slid = false, bonded = false;
    for (std::size_t e = 0; e < rows.size(); ++e) {
      bonded = bonded || rows.history[e].bond == BondState::intact;
      // A contact loaded to half its spring's Coulomb limit (tan μ·kn·δ) or more: the slip
      // branch is taken in many of them.
      const std::size_t j = static_cast<std::size_t>(rows.partner[e]);
      const double overlap = discs.radius[0] + discs.radius[j] - (discs.x[j] - discs.x[0]).norm();
      slid = slid ||
             (rows.touching[e] && rows.history[e].bond != BondState::intact && rows.dashpots[e].tangential == 0.0 &&
              std::abs(rows.history[e].shear) >= (1.0 - 1e-9) * law.tan_friction * law.kn * overlap * 0.5);
    }
    sliding_rows += slid;
    bonded_rows += bonded;
  }
  CHECK(sliding_rows > 300);  // the cases meant were met
  CHECK(bonded_rows > 500);
}
