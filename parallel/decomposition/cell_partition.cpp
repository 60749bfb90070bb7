// Cell → rank assignment: METIS k-way partition of the 8-neighbour cell graph on
// rank 0, broadcast to every rank; global per-cell loads by one integer all-reduce.
#include "parallel/decomposition/cell_partition.hpp"

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "parallel/mpi/mpi_check.hpp"

namespace geospar::parallel {
namespace {

constexpr idx_t metis_seed = 1;      // METIS_OPTION_SEED: fixed, so the partition is reproducible
constexpr idx_t metis_ufactor = 30;  // METIS_OPTION_UFACTOR: allowed weight imbalance, per mille
// Vertex weight = load_weight·load + cell_weight. With load + 1 instead, the empty cells'
// weight skews the real load: the 40×40 trench test measures 1.078 on 4 ranks, 1.022 with 16.
constexpr std::int64_t load_weight = 16;  // vertex weight per unit of load (one entry)
constexpr std::int64_t cell_weight = 1;   // vertex weight of the cell itself, what an empty cell costs
// METIS sums vertex weights and stores 8 edges per vertex in idx_t: keep both well inside its range.
constexpr std::int64_t max_total_weight = std::numeric_limits<idx_t>::max() / 4;
constexpr std::int64_t max_metis_cells = std::numeric_limits<idx_t>::max() / 16;

void check_loads(const DecompositionGrid& grid, std::span<const std::int64_t> loads, const char* who) {
  if (loads.size() != static_cast<std::size_t>(grid.cells()))
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(loads.size()) + " loads for " +
                                std::to_string(grid.cells()) + " cells");
  for (std::size_t c = 0; c < loads.size(); ++c)
    if (loads[c] < 0)
      throw std::invalid_argument(std::string(who) + ": load " + std::to_string(loads[c]) + " of cell " +
                                  std::to_string(c) + " is negative");
}

const char* metis_status_name(int status) {
  switch (status) {
    case METIS_OK:
      return "METIS_OK";
    case METIS_ERROR_INPUT:
      return "METIS_ERROR_INPUT";
    case METIS_ERROR_MEMORY:
      return "METIS_ERROR_MEMORY";
    case METIS_ERROR:
      return "METIS_ERROR";
    default:
      return "an unknown METIS status";
  }
}

// load_weight·load + cell_weight per cell; the load term is scaled down (floored) when
// the total would exceed max_total_weight. Requires cells·cell_weight < max_total_weight.
std::vector<std::int64_t> vertex_weights(std::span<const std::int64_t> loads) {
  long double total = 0.0L;
  for (const auto load : loads) total += static_cast<long double>(load);
  const auto budget =
      static_cast<long double>(max_total_weight - static_cast<std::int64_t>(loads.size()) * cell_weight);
  std::vector<std::int64_t> weights(loads.size());
  if (total * load_weight <= budget) {
    for (std::size_t c = 0; c < loads.size(); ++c) weights[c] = load_weight * loads[c] + cell_weight;
  } else {
    const long double scale = budget / total;
    for (std::size_t c = 0; c < loads.size(); ++c)
      weights[c] = static_cast<std::int64_t>(std::floor(static_cast<long double>(loads[c]) * scale)) + cell_weight;
  }
  return weights;
}

// METIS_PartGraphKway of the cell graph into `parts` ≥ 2 parts (cells ≥ parts);
// writes the part of every cell to owners and returns the METIS status.
int partition_with_metis(const DecompositionGrid& grid, std::span<const std::int64_t> weights, int parts,
                         std::span<int> owners) {
  const int cells = grid.cells();
  std::vector<idx_t> xadj(static_cast<std::size_t>(cells) + 1, 0);
  std::vector<idx_t> adjncy;
  adjncy.reserve(static_cast<std::size_t>(cells) * 8);
  for (int c = 0; c < cells; ++c) {
    grid.for_each_neighbour(c, [&adjncy](int n) { adjncy.push_back(static_cast<idx_t>(n)); });
    xadj[static_cast<std::size_t>(c) + 1] = static_cast<idx_t>(adjncy.size());
  }
  std::vector<idx_t> vwgt(weights.begin(), weights.end());
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = metis_seed;
  options[METIS_OPTION_CONTIG] = 1;  // the full grid graph is connected, so METIS can honour this
  options[METIS_OPTION_UFACTOR] = metis_ufactor;
  options[METIS_OPTION_NUMBERING] = 0;
  idx_t nvtxs = cells;
  idx_t ncon = 1;
  idx_t nparts = parts;
  idx_t edgecut = 0;
  std::vector<idx_t> part(static_cast<std::size_t>(cells), 0);
  const int status = METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, nullptr,
                                         &nparts, nullptr, nullptr, options, &edgecut, part.data());
  std::copy(part.begin(), part.end(), owners.begin());
  return status;
}

// True when every part in [0, parts) owns at least one cell (METIS may leave parts
// empty on graphs of a few cells per part); owners outside the range count as none.
bool every_part_used(std::span<const int> owners, int parts) {
  std::vector<char> used(static_cast<std::size_t>(parts), 0);
  for (const int p : owners)
    if (p >= 0 && p < parts) used[static_cast<std::size_t>(p)] = 1;
  return std::all_of(used.begin(), used.end(), [](char u) { return u != 0; });
}

}  // namespace

std::vector<std::int64_t> global_cell_loads(MPI_Comm comm, const DecompositionGrid& grid,
                                            std::span<const std::int32_t> local_cells) {
  const auto cells = static_cast<std::size_t>(grid.cells());
  // One extra slot counts the indices outside the grid, so the check costs no extra message.
  std::vector<std::int64_t> buffer(cells + 1, 0);
  for (const auto c : local_cells) {
    if (c < 0 || static_cast<std::size_t>(c) >= cells)
      ++buffer[cells];
    else
      ++buffer[static_cast<std::size_t>(c)];
  }
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, buffer.data(), static_cast<int>(buffer.size()), MPI_INT64_T, MPI_SUM, comm));
  if (buffer[cells] != 0)
    throw std::invalid_argument("global_cell_loads: " + std::to_string(buffer[cells]) + " cell indices outside [0, " +
                                std::to_string(cells) + ") over all ranks");
  buffer.pop_back();
  return buffer;
}

std::vector<int> split_row_major(std::span<const std::int64_t> weights, int parts) {
  if (parts < 1) throw std::invalid_argument("split_row_major: " + std::to_string(parts) + " parts");
  const std::size_t n = weights.size();
  std::vector<int> owners(n, 0);
  if (n < static_cast<std::size_t>(parts)) {
    for (std::size_t i = 0; i < n; ++i) owners[i] = static_cast<int>(i);
    return owners;
  }
  long double total = 0.0L;
  for (const auto w : weights) {
    if (w < 0) throw std::invalid_argument("split_row_major: negative weight " + std::to_string(w));
    total += static_cast<long double>(w);
  }
  const bool unit = total == 0.0L;
  if (unit) total = static_cast<long double>(n);
  long double before = 0.0L;  // summed weight of the cells before cell i
  int previous = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const long double w = unit ? 1.0L : static_cast<long double>(weights[i]);
    const long double mid = before + w / 2;
    const auto desired = static_cast<int>(std::min<long double>(parts - 1, std::floor(mid * parts / total)));
    // Parts are consecutive runs: no part skipped, and enough cells left for every later part.
    const int lowest = std::max(previous, parts - static_cast<int>(n - i));
    const int highest = i == 0 ? 0 : previous + 1;
    owners[i] = std::clamp(desired, lowest, highest);
    previous = owners[i];
    before += w;
  }
  return owners;
}

CellPartition CellPartition::compute(MPI_Comm comm, const DecompositionGrid& grid,
                                     std::span<const std::int64_t> loads) {
  int size = 1;
  int rank = 0;
  GEOSPAR_MPI(MPI_Comm_size(comm, &size));
  GEOSPAR_MPI(MPI_Comm_rank(comm, &rank));
  check_loads(grid, loads, "CellPartition::compute");
  const int cells = grid.cells();
  if (size == 1) return CellPartition(grid, std::vector<int>(static_cast<std::size_t>(cells), 0), 1);
  const bool use_metis = cells >= size;
  if (use_metis && cells > max_metis_cells)
    throw std::invalid_argument("CellPartition::compute: " + std::to_string(cells) + " cells exceed the " +
                                std::to_string(max_metis_cells) + " METIS can take; use larger cells");

  // message[0]: METIS status; message[1 + c]: owner of cell c. Broadcast whole, so a
  // METIS failure is raised on every rank alike.
  std::vector<int> message(static_cast<std::size_t>(cells) + 1, METIS_OK);
  if (rank == 0) {
    const auto weights = vertex_weights(loads);
    const std::span<int> owners(message.data() + 1, static_cast<std::size_t>(cells));
    if (use_metis) message[0] = partition_with_metis(grid, weights, size, owners);
    if (!use_metis || (message[0] == METIS_OK && !every_part_used(owners, size))) {
      const auto split = split_row_major(weights, size);
      std::copy(split.begin(), split.end(), owners.begin());
    }
  }
  GEOSPAR_MPI(MPI_Bcast(message.data(), static_cast<int>(message.size()), MPI_INT, 0, comm));
  if (message[0] != METIS_OK)
    throw std::runtime_error(std::string("CellPartition::compute: METIS_PartGraphKway failed with ") +
                             metis_status_name(message[0]) + " (" + std::to_string(cells) + " cells, " +
                             std::to_string(size) + " parts)");
  return CellPartition(grid, std::vector<int>(message.begin() + 1, message.end()), size);
}

CellPartition::CellPartition(const DecompositionGrid& grid, std::vector<int> owners, int parts)
    : grid_(grid), owners_(std::move(owners)), parts_(parts) {
  if (parts_ < 1) throw std::invalid_argument("CellPartition: " + std::to_string(parts_) + " parts");
  if (owners_.size() != static_cast<std::size_t>(grid_.cells()))
    throw std::invalid_argument("CellPartition: " + std::to_string(owners_.size()) + " owners for " +
                                std::to_string(grid_.cells()) + " cells");
  for (std::size_t c = 0; c < owners_.size(); ++c)
    if (owners_[c] < 0 || owners_[c] >= parts_)
      throw std::invalid_argument("CellPartition: owner " + std::to_string(owners_[c]) + " of cell " +
                                  std::to_string(c) + " is outside [0, " + std::to_string(parts_) + ")");
  // Adjacent pairs of parts, from every pair of 8-adjacent cells with different owners.
  std::vector<std::pair<int, int>> pairs;
  for (int c = 0; c < grid_.cells(); ++c) {
    const int mine = owner(c);
    grid_.for_each_neighbour(c, [&](int n) {
      if (owner(n) != mine) pairs.emplace_back(mine, owner(n));
    });
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  neighbours_.assign(static_cast<std::size_t>(parts_), {});
  for (const auto& [a, b] : pairs) neighbours_[static_cast<std::size_t>(a)].push_back(b);
}

std::vector<int> CellPartition::neighbour_ranks(int rank) const {
  if (rank < 0 || rank >= parts_)
    throw std::invalid_argument("CellPartition::neighbour_ranks: rank " + std::to_string(rank) + " is outside [0, " +
                                std::to_string(parts_) + ")");
  return neighbours_[static_cast<std::size_t>(rank)];
}

double load_imbalance(std::span<const std::int64_t> part_loads) {
  std::int64_t total = 0;
  for (const auto load : part_loads) total += load;
  if (total == 0 || part_loads.empty()) return 1.0;
  const double mean = static_cast<double>(total) / static_cast<double>(part_loads.size());
  return static_cast<double>(*std::max_element(part_loads.begin(), part_loads.end())) / mean;
}

double CellPartition::imbalance(std::span<const std::int64_t> loads) const {
  if (loads.size() != owners_.size())
    throw std::invalid_argument("CellPartition::imbalance: " + std::to_string(loads.size()) + " loads for " +
                                std::to_string(owners_.size()) + " cells");
  std::vector<std::int64_t> per_part(static_cast<std::size_t>(parts_), 0);
  for (std::size_t c = 0; c < loads.size(); ++c) per_part[static_cast<std::size_t>(owners_[c])] += loads[c];
  return load_imbalance(per_part);
}

std::vector<std::int64_t> CellPartition::global_part_loads(MPI_Comm comm,
                                                           std::span<const std::int32_t> local_cells) const {
  const auto parts = static_cast<std::size_t>(parts_);
  // One extra slot counts the indices outside the grid, so the check costs no extra message.
  std::vector<std::int64_t> buffer(parts + 1, 0);
  for (const auto c : local_cells) {
    if (c < 0 || static_cast<std::size_t>(c) >= owners_.size())
      ++buffer[parts];
    else
      ++buffer[static_cast<std::size_t>(owners_[static_cast<std::size_t>(c)])];
  }
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, buffer.data(), static_cast<int>(buffer.size()), MPI_INT64_T, MPI_SUM, comm));
  if (buffer[parts] != 0)
    throw std::invalid_argument("CellPartition::global_part_loads: " + std::to_string(buffer[parts]) +
                                " cell indices outside [0, " + std::to_string(owners_.size()) + ") over all ranks");
  buffer.pop_back();
  return buffer;
}

}  // namespace geospar::parallel
