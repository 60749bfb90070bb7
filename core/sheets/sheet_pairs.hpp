// Verlet lists of disc–element candidate contacts (pairs closer than the skin) and
// their forces (DESIGN §2.6). Pairs are made for owned discs only, grouped by disc
// (CSR), each disc's elements in gid order. A pair keeps across steps and list
// rebuilds (by disc gid, element gid) its contact history and its side σ: the side
// of the element's line the disc is on, re-read from the geometry every step the
// pair does not touch or touches the node beyond an end, and frozen while it touches
// the element within its range (sheet_contact.hpp), so a disc meets a thin sheet from
// the side it came from.
//
// Force of a touching pair: the linear law (linear_law.hpp) of the pair's contact
// table row (sheet material, disc material), with n from the sheet to the disc,
// v_rel = velocity of the disc's contact point − ((1 − s)·v_q + s·v_{q+1}) and
// m_eff = m_body·m_sheet/(m_body + m_sheet), m_sheet = (1 − s)·m_q + s·m_{q+1}. f goes to
// the disc (with its torque about the disc's centre); −(1 − s)·f to node q and
// −s·f to node q + 1, summed exactly (order-independent) per node.
//
// Hand-over at a joint: when a disc's contact passes from one element to the next of
// the same chain (the joint rule hands it over), the new pair takes the old pair's
// shear history, so the tangential force is continuous across the node.
#pragma once

#include <cstdint>
#include <vector>

#include "core/contact/contact_history.hpp"
#include "core/contact/contact_table.hpp"
#include "core/diagnostics/exact_sum.hpp"
#include "core/grid/cell_grid.hpp"
#include "core/sheets/sheet_contact.hpp"
#include "core/sheets/sheet_store.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::core {

struct SheetPairs {
  std::vector<std::int32_t> disc, element;  // disc index, element index; grouped by disc, elements in gid order
  std::vector<ContactHistory> history;
  std::vector<std::int8_t> side;               // σ = ±1
  std::vector<std::uint8_t> touching;          // 1 when in contact this step
  std::vector<Vec2> force;                     // on the disc, N/m
  std::vector<double> torque;                  // on the disc about its centre, N·m/m
  std::vector<double> kn;                      // normal stiffness when touching, else 0
  std::vector<SheetContactGeometry> geometry;  // scratch of the step
  std::vector<std::int32_t> begin;             // CSR over discs into the arrays above

  std::size_t size() const { return disc.size(); }
};

// A disc–element pair's state with its key, as remembered across a rebuild (and
// carried by migration with its disc).
struct KeyedSheetHistory {
  std::int64_t disc_gid = 0, element_gid = 0;
  ContactHistory history;
  std::int8_t side = 0;
  std::uint8_t touching = 0;
  bool operator<(const KeyedSheetHistory& o) const {
    return disc_gid != o.disc_gid ? disc_gid < o.disc_gid : element_gid < o.element_gid;
  }
};

class SheetPairBuilder {
 public:
  // Records every listed pair's history, side and touching flag by (disc gid,
  // element gid). Call before the storage is reordered.
  void remember(const DiscStore& discs, const SheetStore& sheets, const SheetPairs& pairs);
  // The remembered pairs: migration adds those of arriving discs (those of leaving
  // ones may stay: they are never looked up here).
  std::vector<KeyedSheetHistory>& remembered() { return old_; }

  // New lists for discs [0, owned_discs) binned in `grid`: a pair for every disc
  // whose surface is within `skin` of an element's (r + h + skin from its segment).
  // Remembered pairs (sorted first, then looked up by binary search) keep their
  // history and side; new ones start untouched, on the side their disc is on now.
  void build(const DiscStore& discs, std::size_t owned_discs, const SheetStore& sheets, const CellGrid& grid,
             double skin, SheetPairs& pairs);

 private:
  std::vector<KeyedSheetHistory> old_;                        // sorted by key
  std::vector<std::pair<std::int32_t, std::int32_t>> found_;  // scratch: (disc, element)
};

// Evaluates every pair (joint rule, side, hand-over, linear law) and adds each
// touching pair's node shares into node_sums (3 per node: fx, fy, Σ ξ·kn), which the
// caller clears first and turns into SheetStore::contact_force (SystemState::set_sheet_sums).
void compute_sheet_pair_forces(const BodyStore& bodies, const DiscStore& discs, const SheetStore& sheets,
                               const ContactTable& table, double dt, SheetPairs& pairs,
                               std::vector<ExactSum>& node_sums);

}  // namespace geospar::core
