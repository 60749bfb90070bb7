// The decomposition as the engine sees it: which bodies a rank holds, how ghosts are
// made and refreshed, and the collectives of the step. core::SerialDomain (one rank,
// no MPI) and parallel::MpiDomain (cells over the ranks of a communicator) implement
// it; the step itself is written once, in core/system/engine.cpp.
//
// Contract of every verb taking a SystemState: the engine calls it in the order of
// Engine::step (engine.hpp), identically on every rank; "collective" verbs must be
// called by every rank of the domain. A verb never computes a force.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "core/diagnostics/exact_sum.hpp"

namespace geospar::core {

class SystemState;

class Domain {
 public:
  virtual ~Domain() = default;

  // ---- set-up ----
  // Collective. `s` holds the same complete set of bodies, walls and chains on every
  // rank; afterwards it holds this rank's owned bodies (sorted bodies not required) and
  // the chains it owns whole (the others' nodes dropped). The cells must cover `s` and
  // the region where bodies will be added later.
  virtual void decompose(SystemState& s) = 0;
  // Local. Appends to the owned bodies of `s` those of `incoming` (the same set on every
  // rank) whose place this rank owns. Throws std::invalid_argument (on every rank alike)
  // when the new bodies are larger than the cells allow. Ghosts must have been dropped.
  virtual void insert_owned(SystemState& s, SystemState& incoming) = 0;

  // ---- the list rebuild ----
  // Collective. Ghosts dropped and contacts remembered: owned bodies whose place belongs
  // to another rank move there with their remembered contact histories (the domain may
  // repartition first, when the load has drifted).
  virtual void migrate(SystemState& s) = 0;
  // Collective. Owned bodies final (sorted): ghosts of bodies, then the ghost pieces of
  // the chains, appended after the owned entries.
  virtual void build_halo(SystemState& s) = 0;

  // ---- every step ----
  // Forward in two halves (interior work may overlap the messages): the ghosts' bodies
  // take their owners' current state, then the ghost discs are placed.
  virtual void start_forward(SystemState& s) = 0;
  virtual void finish_forward(SystemState& s) = 0;
  // Reverse: the ghost sheet nodes' contact sums added into their owners' sums.
  virtual void reverse_sheet_sums(SystemState& s) = 0;
  // Forward: the owners' advanced sheet nodes copied to their ghosts.
  virtual void forward_sheet_nodes(SystemState& s) = 0;

  // ---- collectives (exact or order-independent: results do not depend on the ranks) ----
  virtual void sum(std::span<ExactSum> values) const = 0;  // element-wise, in place
  virtual void sum(std::span<std::int64_t> values) const = 0;
  virtual void max(std::span<double> values) const = 0;
  double max(double value) const {
    max(std::span(&value, 1));
    return value;
  }
  // Prints a fault this rank found, with the rank, the step and the gid it concerns
  // (the engine then stops the run on every rank: core::StepFault).
  virtual void report_local(const std::string& what, std::int64_t step, std::int64_t gid) const = 0;

  virtual int ranks() const = 0;
  virtual int repartitions() const = 0;  // load rebalances so far
};

}  // namespace geospar::core
