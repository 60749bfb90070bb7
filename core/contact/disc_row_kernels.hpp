// One owned disc's row of disc contacts evaluated and summed in the canonical order
// (pair_forces.hpp, RowKernel). The two kernels give the same bits; each writes
// rows.force[i], rows.torque[i] and the row's histories and touching flags.
#pragma once

#include <cstddef>

#include "core/contact/contact_table.hpp"
#include "core/grid/contact_pairs.hpp"

namespace geospar::core {

// One entry at a time (disc_pair_contact), any row.
void disc_row_scalar(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i);

// Eight entries at a time; a row whose partners share one material (partner_material ≥ 0).
// Entries with an intact bond are evaluated one at a time in their lanes.
void disc_row_avx512(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i);
bool avx512_rows_available();  // false when the build does not target AVX-512 (the kernel is then the scalar one)

}  // namespace geospar::core
