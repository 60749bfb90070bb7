// The verbs of the domain decomposition over bodies (DESIGN §4, STYLE "Parallel"):
//   migrate      owned bodies whose centroid cell belongs to another rank move there,
//                with their discs and the histories of their contacts;
//   build_halo   every owned body in a cell 8-adjacent to another rank's cell is sent
//                there as a ghost; ghosts are appended after the owned entries,
//                grouped by source rank (ascending), in the sender's order;
//   update_halo  forward: the on_forward fields of every ghost from its owner.
// No reverse: a disc pair with an owned disc is computed on every rank holding it, so
// no force of a ghost goes back (the sheets' node sums go back in sheet_halo.hpp).
// Ownership rules:
//   who          owns / computes
//   body         the rank owning the decomposition cell of its centroid integrates it
//   disc pair    every rank holding an owned disc of the pair computes it (canonical
//                orientation, so both get the same bits); two ghosts never pair
//   wall pair    the rank owning the disc
// Cell side ≥ 2·(body reach) + skin (reach: farthest disc point from the centroid), and
// lists are rebuilt (with migrate + build_halo) before
// any disc moved half the skin, so every partner of an owned disc is owned or a ghost.
// Every payload travels by non-blocking point-to-point MPI: halos between neighbour
// ranks; migration after an all-to-all of byte counts, so a repartition may send a
// body to any rank.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "core/system/system_state.hpp"
#include "parallel/decomposition/cell_partition.hpp"

namespace geospar::parallel {

class HaloExchange {
 public:
  HaloExchange(MPI_Comm comm, const DecompositionGrid& grid, const CellPartition& partition);
  void set_partition(const CellPartition& partition);  // after a repartition

  // Local. Drops every body this rank does not own: the initial distribution, when
  // every rank built the same complete set of bodies from the deck.
  void keep_owned(core::SystemState& s);
  // Local. Appends to the owned bodies of `s` those bodies of `incoming` (the same set
  // on every rank, e.g. a new deposition layer) whose cell this rank owns. Ghosts
  // must have been dropped.
  void insert_owned(core::SystemState& s, core::SystemState& incoming);
  // Collective. Ghosts must have been dropped and contacts remembered.
  void migrate(core::SystemState& s);
  // Collective over neighbours. Owned bodies must be final (sorted) for this build.
  void build_halo(core::SystemState& s);
  // Forward in two halves so interior work overlaps the messages.
  void start_update(core::SystemState& s);
  void finish_update(core::SystemState& s);
  void update_halo(core::SystemState& s) {
    start_update(s);
    finish_update(s);
  }

  int owner_of(const core::Vec2& x) const { return partition_.owner(grid_.cell_of(x)); }
  const std::vector<int>& neighbours() const { return neighbours_; }
  std::size_t ghost_count(int source) const;  // ghosts received from `source` at the last build

 private:
  void exchange(std::vector<std::vector<char>>& send, std::vector<std::vector<char>>& receive, int tag);
  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
  DecompositionGrid grid_;
  CellPartition partition_;
  std::vector<int> neighbours_;                       // sorted ranks sharing a cell edge or corner
  std::vector<std::vector<std::int32_t>> send_list_;  // per neighbour: owned body indices sent as ghosts
  std::vector<std::size_t> recv_first_, recv_count_;  // per neighbour: range of its ghosts
  std::vector<std::vector<char>> send_buffers_, recv_buffers_;
  std::vector<MPI_Request> requests_;
};

}  // namespace geospar::parallel
