// One owned disc's row of disc contacts evaluated and summed in the canonical order
// (pair_forces.hpp, RowKernel). The kernels give the same bits; each writes
// rows.force[i], rows.torque[i] and the row's histories and touching flags.
#pragma once

#include <cstddef>

#include "core/contact/contact_table.hpp"
#include "core/contact/pair_forces.hpp"
#include "core/grid/contact_pairs.hpp"

namespace geospar::core {

// One entry at a time (disc_pair_contact), any row.
void disc_row_scalar(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i);

// Eight (AVX-512) or four (AVX2) entries at a time; a row whose partners share one material
// (partner_material ≥ 0). Entries with an intact bond are evaluated one at a time in their
// lanes. Where the build does not target the instructions, the kernel is the scalar one.
void disc_row_avx512(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i);
void disc_row_avx2(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i);
bool avx512_rows_available();
bool avx2_rows_available();

// A vector kernel's block of lanes [0, n) (row entries e0 …): the lanes with an intact bond
// (bit l of `bonded`) evaluated by the scalar law into the lane arrays, then every lane's
// force and torque added to `force` and `torque` in row order (an entry apart adds +0).
struct RowBlock {
  std::size_t e0, n;
  unsigned bonded;
  double *fx, *fy, *t;  // n lanes each
};
// Inline: each vector kernel keeps its lanes and the running sum in registers.
inline void finish_row_block(const DiscStore& discs, const ContactParams& p, double dt, DiscRows& rows, std::size_t i,
                             const RowBlock& block, Vec2& force, double& torque) {
  if (block.bonded) {
    const DiscKinematics self{discs.x[i], discs.v[i], discs.omega[i], discs.radius[i]};
    for (std::size_t l = 0; l < block.n; ++l) {
      if (!(block.bonded >> l & 1u)) continue;
      const std::size_t e = block.e0 + l;
      const auto j = static_cast<std::size_t>(rows.partner[e]);
      const DiscPairContact c = disc_pair_contact(
          p, rows.dashpots[e], dt, {discs.x[j], discs.v[j], discs.omega[j], discs.radius[j]}, self, rows.history[e]);
      rows.touching[e] = c.touching;
      block.fx[l] = c.force.x();
      block.fy[l] = c.force.y();
      block.t[l] = c.torque_b;
    }
  }
  // Summed in locals: `force` and `torque` may alias the lane arrays for all the compiler
  // knows, and through memory each addition would wait on the last one's store.
  double fx = force.x(), fy = force.y(), t = torque;
  for (std::size_t l = 0; l < block.n; ++l) {
    fx += block.fx[l];
    fy += block.fy[l];
    t += block.t[l];
  }
  force = Vec2(fx, fy);
  torque = t;
}

}  // namespace geospar::core
