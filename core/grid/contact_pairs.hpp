// Verlet lists of candidate contacts (pairs closer than the skin), with their history,
// in structure-of-arrays form.
//
// Disc contacts are a full list: one row per owned disc, its partners (owned or ghost
// discs) sorted by gid, each entry holding this side's copy of the contact's history.
// A contact between two owned discs is in both rows and evaluated from both sides; the
// law is exactly antisymmetric (pair_forces.hpp), so the two copies never disagree. Each
// disc sums its own row (DESIGN §4, determinism): no two threads write one entry, and a
// disc's force has the same bits on any rank and thread count. Wall pairs come grouped
// by disc, in wall-gid order.
//
// Histories travel with their disc: at a rebuild each owned disc's touching contacts are
// remembered as a block of records keyed by (its gid, partner gid; a wall as −1 − wall
// gid), the block migrates with the disc, and the new row is merged with its block (both
// in gid order).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/contact/contact_history.hpp"
#include "core/contact/linear_law.hpp"
#include "core/grid/cell_grid.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"
#include "core/storage/pair_key_index.hpp"
#include "core/walls/wall_store.hpp"

namespace geospar::core {

// A history with its key: the disc's gid and its partner's (a disc gid, or −1 − wall
// gid for a wall, so wall keys never meet disc keys).
struct KeyedHistory {
  std::int64_t first = 0;   // gid of the disc whose row holds the contact
  std::int64_t second = 0;  // partner
  ContactHistory history;
};

struct DiscRows {
  // Row of owned disc d: entries [begin[d], begin[d + 1]), partners in gid order.
  std::vector<std::int32_t> begin;
  std::vector<std::int32_t> partner;    // disc index, owned or ghost
  std::vector<ContactHistory> history;  // this side's copy: last step's in, this step's out
  std::vector<PairDashpots> dashpots;   // of the pair's masses (set_pair_dashpots)
  // Per owned disc: the material all its partners share, or −1 (set_pair_dashpots): a
  // row of one pair of materials reads its law's constants once.
  std::vector<std::int32_t> partner_material;
  // 1 when in contact (overlapping or bonded) this step. Right after a build, 1 also
  // marks an entry that carried a history over.
  std::vector<std::uint8_t> touching;
  // Owned discs whose row has no ghost partner (computed while the forward halo is in
  // flight), and the others; each ascending.
  std::vector<std::int32_t> interior_discs, boundary_discs;
  // Per owned disc, this step: Σ over its row (partner-gid order) of the forces on it, N/m,
  // and of their torques about its centre, N·m/m.
  std::vector<Vec2> force;
  std::vector<double> torque;

  std::size_t size() const { return partner.size(); }
  std::size_t discs() const { return begin.empty() ? 0 : begin.size() - 1; }
};

struct WallPairs {
  std::vector<std::int32_t> disc, wall;  // disc index, wall index; grouped by disc, walls in gid order
  std::vector<ContactHistory> history;
  std::vector<PairDashpots> dashpots;  // of the disc's body mass (set_pair_dashpots)
  std::vector<std::uint8_t> touching;
  std::vector<Vec2> force;          // on the disc, N/m
  std::vector<double> torque;       // on the disc about its centre, N·m/m
  std::vector<double> kn;           // normal stiffness when touching, else 0
  std::vector<std::int32_t> begin;  // CSR over discs into the arrays above

  std::size_t size() const { return disc.size(); }
};

// Rebuilds both lists from a binned grid (cell side ≥ 2·r_max + skin), carrying over
// each owned disc's remembered histories; new entries start from zero history. Discs of
// the same body never pair; ghost discs have no row; wall pairs are made for owned discs
// only. O(N).
class ContactPairBuilder {
 public:
  // Records the touching contacts of the current lists, a block per owned disc (its
  // disc partners in gid order, then its walls in gid order). Call before the storage is
  // reordered (entries hold indices).
  void remember_touching(const DiscStore& discs, const WallStore& walls, const DiscRows& rows,
                         const WallPairs& wall_pairs);
  // The remembered histories: migration moves a leaving disc's block with it (appended
  // on arrival; those of leaving discs may stay: they are never looked up here).
  std::vector<KeyedHistory>& remembered() { return old_; }

  // Builds new lists; discs [0, owned_discs) are owned, the rest ghosts. A disc's
  // histories come from the first remembered block of its gid.
  void build(const DiscStore& discs, std::size_t owned_discs, const WallStore& walls, const CellGrid& grid, double skin,
             DiscRows& rows, WallPairs& wall_pairs);

 private:
  std::vector<KeyedHistory> old_;         // previous touching contacts, in blocks by first
  std::vector<std::int32_t> old_blocks_;  // start of each block in old_, and old_.size()
  PairKeyIndex old_index_;                // disc gid → block
  std::vector<std::int32_t> block_of_;    // per owned disc: its block, or −1
  std::vector<std::int32_t> wall_order_;
  // Scratch: the rows found by one chunk of owned discs (chunks in disc order, one per thread).
  struct FoundRows {
    std::vector<std::int32_t> count;    // entries per disc of the chunk
    std::vector<std::int32_t> partner;  // the chunk's rows, concatenated
  };
  std::vector<FoundRows> found_;
};

}  // namespace geospar::core
