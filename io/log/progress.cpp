// Rate-limited progress lines.
#include "io/log/progress.hpp"

#include <cstdio>

namespace geospar::io {

Progress::Progress(std::int64_t first_step, std::int64_t total_steps, bool enabled, double interval_s)
    : first_(first_step),
      total_(total_steps),
      enabled_(enabled),
      interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool Progress::due(std::int64_t step) {
  if (!enabled_ || (step & 63) != 0) return false;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return false;
  last_ = now;
  return true;
}

void Progress::print(std::int64_t step, double time, const std::string& label, double value) const {
  const double elapsed = elapsed_s();
  const double eta =
      step > first_ ? elapsed * static_cast<double>(total_ - step) / static_cast<double>(step - first_) : 0.0;
  std::printf("step %lld/%lld  t = %.6g s  %s = %.6g  elapsed %.0f s  ETA %.0f s\n", static_cast<long long>(step),
              static_cast<long long>(total_), time, label.c_str(), value, elapsed, eta);
  std::fflush(stdout);
}

}  // namespace geospar::io
