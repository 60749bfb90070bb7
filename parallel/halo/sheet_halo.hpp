// Ghost pieces of the geosynthetic sheets (DESIGN §4; the design card: "inclusion
// chains crossing boundaries are owned by a rank with ghost nodes"). The verbs:
//   assign_owners  once, at prepare(): chain c belongs to the rank owning the
//                  decomposition cell of its middle node (the same decision on every
//                  rank, fixed for the run); each rank drops the other chains' nodes;
//   build          at every list build: the owner sends each other rank a ghost piece,
//                  every element whose reach box (its bounding box grown by `margin`
//                  + h) meets a cell of that rank, with its two neighbours (the joint
//                  rule reads them), as GhostSheetNode records;
//   reverse        every step, after the contact forces: the exact contact sums of each
//                  ghost node (3 per node) go to the owner, which adds them to its own;
//   forward        after the owner advanced its nodes: x and v of each ghost node.
// Why it is enough: a disc–element pair is made at a list build, for an owned disc
// whose body centroid lies in a cell of its rank, only when the disc's centre is
// within r + h + skin of the element, so the centroid is within margin + h of it with
// margin = body reach + skin. The lists are rebuilt before a node moves half the skin.
// Sums are exact (ExactSum) and the forward copies bits: results do not depend on the
// number of ranks.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "core/diagnostics/exact_sum.hpp"
#include "core/sheets/sheet_store.hpp"
#include "parallel/decomposition/cell_partition.hpp"

namespace geospar::parallel {

class SheetHalo {
 public:
  explicit SheetHalo(MPI_Comm comm);

  // Local (every rank decides the same). `sheets` holds every chain whole.
  void assign_owners(core::SheetStore& sheets, const CellPartition& partition);
  // Collective. Replaces this rank's ghost pieces; `margin` = body reach + skin, m.
  void build(core::SheetStore& sheets, const CellPartition& partition, double margin);
  // Collective over the ranks sharing chains. node_sums: SystemState::sheet_node_sums().
  void reverse(std::vector<core::ExactSum>& node_sums);
  // Collective over the ranks sharing chains.
  void forward(core::SheetStore& sheets);

  int owner(std::size_t chain) const { return owner_[chain]; }
  std::size_t ghost_nodes() const;  // held at the last build

 private:
  // A peer rank and the nodes exchanged with it, local indices in wire order (the
  // owner's chain order, then gid order).
  struct Link {
    int rank = 0;
    std::vector<std::int32_t> nodes;
  };
  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
  std::vector<int> owner_;    // per chain
  std::vector<Link> owned_;   // owner side: to each rank, the owned nodes it holds as ghosts
  std::vector<Link> ghosts_;  // ghost side: from each owner, the ghost nodes
  // Per link, reused every step: node states (forward) and partial sums (reverse).
  std::vector<std::vector<double>> state_out_, state_in_;
  std::vector<std::vector<std::int64_t>> sums_out_, sums_in_;  // packed exact sums (ExactSum::pack)
  std::vector<std::size_t> sums_out_words_, state_out_words_;  // words to send of each out buffer
  std::vector<MPI_Request> requests_;
};

}  // namespace geospar::parallel
