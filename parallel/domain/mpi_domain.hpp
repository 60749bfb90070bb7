// The Domain of the ranks of a communicator: square cells assigned by METIS, bodies
// owned by the rank of their centroid's cell, ghosts within one cell of another rank's
// cells, chains owned whole by one rank with ghost pieces elsewhere (DESIGN §4). The
// step that calls these verbs is core::Engine::step.
#pragma once

#include <mpi.h>

#include <limits>
#include <memory>

#include "core/system/domain.hpp"
#include "core/system/engine.hpp"
#include "parallel/decomposition/cell_partition.hpp"
#include "parallel/halo/halo_exchange.hpp"
#include "parallel/halo/sheet_halo.hpp"

namespace geospar::parallel {

struct DecompositionParams {
  double rebalance_threshold = 1.2;  // repartition when max/mean load exceeds this (at a list rebuild)
  double min_cell_side = 0.0;        // m; the cells are at least 2·(body reach) + skin anyway
  // A box the decomposition grid covers besides the initial bodies (where bodies will
  // be inserted or grow later); empty by default.
  core::Vec2 cover_lower = core::Vec2::Constant(std::numeric_limits<double>::infinity());
  core::Vec2 cover_upper = core::Vec2::Constant(-std::numeric_limits<double>::infinity());
};

class MpiDomain final : public core::Domain {
 public:
  MpiDomain(MPI_Comm comm, const DecompositionParams& params);

  void decompose(core::SystemState& s) override;
  void insert_owned(core::SystemState& s, core::SystemState& incoming) override;
  void migrate(core::SystemState& s) override;
  void build_halo(core::SystemState& s) override;
  void start_forward(core::SystemState& s) override { halo_->start_update(s); }
  void finish_forward(core::SystemState& s) override { halo_->finish_update(s); }
  void reverse_sheet_sums(core::SystemState& s) override { sheet_halo_.reverse(s.sheet_node_sums()); }
  void forward_sheet_nodes(core::SystemState& s) override { sheet_halo_.forward(s.sheets); }

  void sum(std::span<core::ExactSum> values) const override;
  void sum(std::span<std::int64_t> values) const override;
  void max(std::span<double> values) const override;
  using Domain::max;
  // Prints "rank R, step S, gid G: what" and aborts every rank (errors.hpp).
  void report_local(const std::string& what, std::int64_t step, std::int64_t gid) const override;
  int ranks() const override { return size_; }
  int repartitions() const override { return repartitions_; }

  MPI_Comm comm() const { return comm_; }
  const HaloExchange& halo() const { return *halo_; }
  const SheetHalo& sheet_halo() const { return sheet_halo_; }

 private:
  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
  DecompositionParams params_;
  DecompositionGrid grid_;
  std::unique_ptr<CellPartition> partition_;
  std::unique_ptr<HaloExchange> halo_;
  SheetHalo sheet_halo_;
  double reach_ = 0.0;  // the largest body reach, m
  int repartitions_ = 0;
};

// An engine on the ranks of `comm`, not yet prepared.
core::Engine mpi_engine(MPI_Comm comm, core::SystemState setup, const DecompositionParams& params = {});

}  // namespace geospar::parallel
