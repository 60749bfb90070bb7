// The Domain of a single rank without MPI: this rank owns every body and every chain,
// there are no ghosts, and every collective is the identity. Core tests run the
// product's step (Engine::step) on it; runs of the geospar executable use
// parallel::MpiDomain, also on one rank.
#pragma once

#include "core/system/domain.hpp"
#include "core/system/engine.hpp"

namespace geospar::core {

class SerialDomain final : public Domain {
 public:
  void decompose(SystemState& s) override;
  void insert_owned(SystemState& s, SystemState& incoming) override;
  void migrate(SystemState&) override {}
  void build_halo(SystemState&) override {}
  void start_forward(SystemState&) override {}
  void finish_forward(SystemState&) override {}
  void reverse_sheet_sums(SystemState&) override {}
  void forward_sheet_nodes(SystemState&) override {}
  void sum(std::span<ExactSum>) const override {}
  void sum(std::span<std::int64_t>) const override {}
  void max(std::span<double>) const override {}
  using Domain::max;
  // Throws std::runtime_error "step S, gid G: what" (a test can catch it).
  void report_local(const std::string& what, std::int64_t step, std::int64_t gid) const override;
  int ranks() const override { return 1; }
  int repartitions() const override { return 0; }
};

// An engine on a SerialDomain, prepared (lists built, initial contacts evaluated).
Engine serial_engine(SystemState setup);

}  // namespace geospar::core
