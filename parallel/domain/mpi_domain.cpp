// The decomposition's verbs over MPI: cells, ownership, migration, halos, chain ghosts
// and exact collectives.
#include "parallel/domain/mpi_domain.hpp"

#include <algorithm>

#include "parallel/mpi/errors.hpp"
#include "parallel/mpi/mpi_check.hpp"
#include "parallel/reduce/exact_allreduce.hpp"

namespace geospar::parallel {

namespace {

// Reach of a body: the farthest point of its discs from its centroid (the largest here).
double body_reach(const core::SystemState& s) {
  double reach = 0.0;
  for (std::size_t d = 0; d < s.discs.size(); ++d)
    reach = std::max(reach, s.discs.offset[d].norm() + s.discs.radius[d]);
  return reach;
}

}  // namespace

MpiDomain::MpiDomain(MPI_Comm comm, const DecompositionParams& params)
    : comm_(comm), params_(params), sheet_halo_(comm) {
  GEOSPAR_MPI(MPI_Comm_rank(comm_, &rank_));
  GEOSPAR_MPI(MPI_Comm_size(comm_, &size_));
}

void MpiDomain::decompose(core::SystemState& s) {
  // Every rank holds the same bodies here: the grid and the loads are the same everywhere.
  core::Vec2 lo = params_.cover_lower;
  core::Vec2 hi = params_.cover_upper;
  for (const core::Vec2& x : s.bodies.x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (!(lo.x() <= hi.x() && lo.y() <= hi.y())) lo = hi = core::Vec2::Zero();  // no body, no cover box
  // Two bodies can touch within a skin only when their centroids are closer than
  // 2·reach + skin, so cells of that side make the 8 neighbour cells hold every
  // possible partner.
  reach_ = max(body_reach(s));
  const double side = std::max(params_.min_cell_side, 2.0 * reach_ + s.params.skin);
  grid_ = make_decomposition_grid(lo - core::Vec2::Constant(side), hi + core::Vec2::Constant(side), side);
  std::vector<std::int64_t> loads(static_cast<std::size_t>(grid_.cells()), 0);
  for (const core::Vec2& x : s.bodies.x) ++loads[static_cast<std::size_t>(grid_.cell_of(x))];
  partition_ = std::make_unique<CellPartition>(CellPartition::compute(comm_, grid_, loads));
  halo_ = std::make_unique<HaloExchange>(comm_, grid_, *partition_);
  halo_->keep_owned(s);
  sheet_halo_.assign_owners(s.sheets, *partition_);
}

void MpiDomain::insert_owned(core::SystemState& s, core::SystemState& incoming) {
  const double incoming_reach = body_reach(incoming);  // the same on every rank
  if (2.0 * incoming_reach + s.params.skin > grid_.side)
    throw std::invalid_argument(
        "new bodies are larger than the decomposition cells allow: set parallel.min_cell_side "
        "to at least 2·(body reach) + skin");
  reach_ = std::max(reach_, incoming_reach);
  halo_->insert_owned(s, incoming);
}

void MpiDomain::migrate(core::SystemState& s) {
  std::vector<std::int32_t> cells(s.owned_bodies);
  for (std::size_t k = 0; k < cells.size(); ++k) cells[k] = grid_.cell_of(s.bodies.x[k]);
  // The check costs one reduction of a value per rank; only a repartition sums the
  // loads of every cell.
  if (load_imbalance(partition_->global_part_loads(comm_, cells)) > params_.rebalance_threshold && size_ > 1) {
    *partition_ = CellPartition::compute(comm_, grid_, global_cell_loads(comm_, grid_, cells));
    halo_->set_partition(*partition_);
    ++repartitions_;
  }
  halo_->migrate(s);
}

void MpiDomain::build_halo(core::SystemState& s) {
  halo_->build_halo(s);
  if (!s.sheets.chains.empty()) sheet_halo_.build(s.sheets, *partition_, reach_ + s.params.skin);
}

void MpiDomain::sum(std::span<core::ExactSum> values) const { exact_allreduce(comm_, values); }

void MpiDomain::sum(std::span<std::int64_t> values) const {
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_INT64_T, MPI_SUM, comm_));
}

void MpiDomain::max(std::span<double> values) const {
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MAX, comm_));
}

void MpiDomain::report_local(const std::string& what, std::int64_t step, std::int64_t gid) const {
  report_local_error(what, step, gid);
}

core::Engine mpi_engine(MPI_Comm comm, core::SystemState setup, const DecompositionParams& params) {
  return core::Engine(std::move(setup), std::make_unique<MpiDomain>(comm, params));
}

}  // namespace geospar::parallel
