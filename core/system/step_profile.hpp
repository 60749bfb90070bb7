// Where a rank's steps spent their wall time, by phase of Engine::step (engine.hpp):
// read by the benchmarks (geospar bench), which print it beside their rates.
#pragma once

#include <chrono>
#include <cstdint>

namespace geospar::core {

struct StepProfile {
  double rebuild_s = 0.0;   // the rebuild check and, when stale, migration, sort, halo build, lists
  double contacts_s = 0.0;  // every contact force: disc pairs, walls, sheets
  double bodies_s = 0.0;    // the body pass (gather, damping, leap-frog, disc placing), sheet chains, walls
  double messages_s = 0.0;  // forwards, reverse sheet sums, wall sums, the move maximum over the ranks
  std::int64_t steps = 0;
  std::int64_t list_builds = 0;  // steps that rebuilt the lists

  double total_s() const { return rebuild_s + contacts_s + bodies_s + messages_s; }
};

// lap(phase) adds the wall time since the construction or the last lap to `phase`;
// a clock that is not running adds nothing.
class PhaseClock {
 public:
  explicit PhaseClock(bool running) : running_(running) {
    if (running_) last_ = std::chrono::steady_clock::now();
  }
  void lap(double& phase_s) {
    if (!running_) return;
    const auto now = std::chrono::steady_clock::now();
    phase_s += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool running_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace geospar::core
