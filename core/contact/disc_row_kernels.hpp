// One owned disc's row of disc contacts evaluated and summed in the canonical order
// (pair_forces.hpp, RowKernel). The kernels give the same bits; each writes
// rows.force[i], rows.torque[i] and the row's histories and touching flags.
#pragma once

#include <cstddef>

#include "core/contact/contact_table.hpp"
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
void finish_row_block(const DiscStore& discs, const ContactParams& p, double dt, DiscRows& rows, std::size_t i,
                      const RowBlock& block, Vec2& force, double& torque);

}  // namespace geospar::core
