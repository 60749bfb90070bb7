// Cell → rank assignment: decomposition cells weighted by their load, partitioned
// over the ranks by METIS on rank 0 and broadcast, so a rank owns an arbitrary set of cells.
//
// Ownership rule:
//   | what                          | owner                                           |
//   |-------------------------------|-------------------------------------------------|
//   | decomposition cell c          | owner(c), the same on every rank                |
//   | entry (body, node) at point p | owner(grid.cell_of(p)): the cell of its centre  |
//   | point outside the grid        | the owner of the nearest border cell (clamped)  |
// Every rank owns at least one cell when cells ≥ ranks; with fewer cells than ranks,
// ranks cells..size-1 own none (see split_row_major).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

#include "parallel/decomposition/decomposition_grid.hpp"

namespace geospar::parallel {

// Load of every cell summed over the ranks of `comm`: each rank passes the cell of
// each of its owned entries, cell k of the result counts the entries of all ranks in
// cell k. Collective (one int64 MPI_Allreduce SUM); every rank gets the same vector.
// A cell outside [0, cells) on any rank makes every rank throw the same
// std::invalid_argument, after the reduction.
std::vector<std::int64_t> global_cell_loads(MPI_Comm comm, const DecompositionGrid& grid,
                                            std::span<const std::int32_t> local_cells);

// Fallback split, used by CellPartition::compute when there are fewer cells than
// parts (METIS k-way cannot partition nvtxs < nparts) or when METIS leaves a part
// without a cell (it does on graphs of a few cells per part): walks the cells in row-major
// order and cuts the sequence into `parts` consecutive runs of roughly equal summed
// weight (a cell goes to the part containing the midpoint of its weight interval),
// every run non-empty when cells ≥ parts; with cells < parts, cell i goes to part i
// and parts cells..parts-1 own nothing. All-zero weights count as one per cell.
// Requires weights ≥ 0 and parts ≥ 1. Deterministic.
std::vector<int> split_row_major(std::span<const std::int64_t> weights, int parts);

// max over parts of a part's load / the mean load (1 = perfect; 1 when all are 0).
double load_imbalance(std::span<const std::int64_t> part_loads);

class CellPartition {
 public:
  // Collective over `comm`. `loads` (one entry per cell, ≥ 0) must be the same on
  // every rank, e.g. from global_cell_loads; rank 0's copy is partitioned.
  // One rank: every cell is owned by rank 0, no METIS call. Otherwise rank 0
  // partitions the graph of cells (vertices = cells, edges between 8-neighbours,
  // vertex weight = 16·load + 1 so an empty cell still counts as 1/16 of an entry,
  // scaled down to fit METIS' 32-bit weights) into size(comm) parts with
  // METIS_PartGraphKway (fixed seed, contiguous parts, 3% weight imbalance
  // tolerance), or with split_row_major when cells < size(comm) or METIS left a
  // part empty; then broadcasts the
  // owner of every cell. Same input, same result on every rank and every call.
  // Throws std::invalid_argument (bad loads) or std::runtime_error naming the METIS
  // status on every rank alike.
  static CellPartition compute(MPI_Comm comm, const DecompositionGrid& grid, std::span<const std::int64_t> loads);

  // A partition from a known owner list (e.g. a restart): owners.size() == cells and
  // every owner in [0, parts), else std::invalid_argument.
  CellPartition(const DecompositionGrid& grid, std::vector<int> owners, int parts);

  int owner(int cell) const { return owners_[static_cast<std::size_t>(cell)]; }
  std::span<const int> owners() const { return owners_; }
  int parts() const { return parts_; }
  const DecompositionGrid& grid() const { return grid_; }

  // Ranks other than `rank` owning a cell 8-adjacent to a cell of `rank`, ascending.
  // Symmetric: q is in neighbour_ranks(r) iff r is in neighbour_ranks(q).
  std::vector<int> neighbour_ranks(int rank) const;

  // max over parts of the part's summed load / mean load over parts() parts
  // (1 = perfect); 1 when the total load is 0. loads.size() must equal cells.
  double imbalance(std::span<const std::int64_t> loads) const;

  // The load of every part summed over the ranks of `comm`: each rank passes the cell
  // of each of its owned entries, part r of the result counts the entries of all ranks
  // in cells owned by r. Collective (one int64 MPI_Allreduce SUM of parts() + 1 values,
  // however many cells), the same on every rank; a cell outside the grid on any rank
  // makes every rank throw the same std::invalid_argument, after the reduction.
  std::vector<std::int64_t> global_part_loads(MPI_Comm comm, std::span<const std::int32_t> local_cells) const;

 private:
  DecompositionGrid grid_;
  std::vector<int> owners_;                   // owner rank of every cell
  int parts_ = 1;                             // number of ranks partitioned over
  std::vector<std::vector<int>> neighbours_;  // neighbour_ranks of every part
};

}  // namespace geospar::parallel
