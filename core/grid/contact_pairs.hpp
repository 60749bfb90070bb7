// Verlet lists of candidate contacts (pairs closer than the skin), with their
// history keyed by gid pair and per-step results, in structure-of-arrays form.
//
// Disc pairs are a half list in canonical orientation: a is the disc with the lower
// gid, b the higher, so a pair's force is computed identically whatever the storage
// order. Each disc's incidences (CSR) are sorted by partner gid: a body sums its
// forces in that canonical order (DESIGN §4, determinism). Wall pairs come grouped
// by disc, in wall-gid order.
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

// A history with its key: the two disc gids (lower first), or for a wall contact the
// disc gid and −1 − wall gid, so wall keys never meet disc keys.
struct KeyedHistory {
  std::int64_t first = 0;
  std::int64_t second = 0;
  ContactHistory history;
};

struct DiscPairs {
  std::vector<std::int32_t> a, b;       // disc indices, gid(a) < gid(b); pairs of two owned discs first
  std::size_t interior = 0;             // pairs [0, interior) involve no ghost disc
  std::vector<ContactHistory> history;  // last step's history in, this step's out
  std::vector<PairDashpots> dashpots;   // of the pair's masses (set_pair_dashpots)
  // 1 when in contact (overlapping or bonded) this step. 0: force, torques and history
  // are zero. Right after a build, 1 also marks a pair that carried a history over.
  std::vector<std::uint8_t> touching;
  std::vector<Vec2> force;                 // on b this step (a receives −force), N/m
  std::vector<double> torque_a, torque_b;  // about each disc's centre, N·m/m

  // Incidence CSR: entries of disc d are incidence[begin[d] .. begin[d+1]),
  // each 2·pair + (1 if d is the pair's b), sorted by partner gid.
  std::vector<std::int32_t> begin;
  std::vector<std::int32_t> incidence;

  std::size_t size() const { return a.size(); }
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
// by gid pair the history of every contact that was touching; new pairs start from
// zero history. Discs of the same body never pair; two ghost discs never pair (no
// rank needs that force); wall pairs are made for owned discs only. O(N).
class ContactPairBuilder {
 public:
  // Records the touching contacts of the current lists by gid pair. Call before the
  // storage is reordered (pair entries hold indices).
  void remember_touching(const DiscStore& discs, const WallStore& walls, const DiscPairs& pairs,
                         const WallPairs& wall_pairs);
  // The remembered histories: migration adds those of arriving bodies (those of
  // leaving ones may stay: they are never looked up here).
  std::vector<KeyedHistory>& remembered() { return old_; }

  // Builds new lists; discs [0, owned_discs) are owned, the rest ghosts. Histories
  // come from the remembered list, indexed by key first; of a key seen twice (the same
  // contact seen by two ranks, with the same bits) the first is kept.
  void build(const DiscStore& discs, std::size_t owned_discs, const WallStore& walls, const CellGrid& grid, double skin,
             DiscPairs& pairs, WallPairs& wall_pairs);

 private:
  std::vector<KeyedHistory> old_;  // previous touching contacts, in no particular order
  PairKeyIndex old_index_;         // key → position in old_
  auto remembered_key() const {
    return [this](std::size_t k) { return std::pair{old_[k].first, old_[k].second}; };
  }
  std::vector<std::int32_t> count_;
  std::vector<std::int32_t> wall_order_;
  // Scratch: the pairs found from one chunk of discs (chunks in disc order, one per thread).
  struct FoundPairs {
    std::vector<std::int32_t> a, b;              // of two owned discs
    std::vector<std::int32_t> ghost_a, ghost_b;  // with a ghost
  };
  std::vector<FoundPairs> found_;
};

}  // namespace geospar::core
