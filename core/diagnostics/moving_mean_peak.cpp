#include "core/diagnostics/moving_mean_peak.hpp"

namespace geospar::core {

void MovingMeanPeak::add(double x, double y) {
  if (samples_ == 0 || y > raw_peak_) {
    raw_peak_ = y;
    raw_peak_x_ = x;
  }
  ++samples_;
  window_.emplace_back(x, y);
  sum_.add(y);
  // Drop the oldest samples while the rest still span the width.
  while (window_.size() > 1 && x - window_[1].first >= width_) {
    sum_.add(-window_.front().second);
    window_.pop_front();
  }
  if (x - window_.front().first < width_) return;
  const double mean = sum_.value() / static_cast<double>(window_.size());
  if (!has_peak_ || mean > peak_) {
    peak_ = mean;
    peak_x_ = 0.5 * (window_.front().first + x);
    has_peak_ = true;
  }
}

}  // namespace geospar::core
