// Progress of a long run on rank 0: step, simulated time, ETA and one monitored
// value, printed at most once every `interval_s` seconds of wall time (and never
// when quiet).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace geospar::io {

class Progress {
 public:
  // Steps first_step … total_steps (the ETA counts from first_step).
  Progress(std::int64_t first_step, std::int64_t total_steps, bool enabled, double interval_s = 5.0);

  // Call every step; true when a line is due (reads the clock every 64 steps only).
  bool due(std::int64_t step);
  void print(std::int64_t step, double time, const std::string& label, double value) const;
  double elapsed_s() const;

 private:
  std::int64_t first_;
  std::int64_t total_;
  bool enabled_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace geospar::io
