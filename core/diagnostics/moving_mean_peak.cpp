#include "core/diagnostics/moving_mean_peak.hpp"

#include <vector>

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
  const double now = mean();
  if (!has_peak_ || now > peak_) {
    peak_ = now;
    peak_x_ = 0.5 * (window_.front().first + x);
    has_peak_ = true;
  }
}

void MovingMeanPeak::save(ByteWriter& out) const {
  out.put(width_);
  out.put(std::vector<std::pair<double, double>>(window_.begin(), window_.end()));
  out.put(sum_);
  out.put(static_cast<std::uint8_t>(has_peak_));
  out.put(peak_);
  out.put(peak_x_);
  out.put(raw_peak_);
  out.put(raw_peak_x_);
  out.put(static_cast<std::uint64_t>(samples_));
}

void MovingMeanPeak::restore(ByteReader& in) {
  in.get(width_);
  std::vector<std::pair<double, double>> window;
  in.get(window);
  window_.assign(window.begin(), window.end());
  in.get(sum_);
  has_peak_ = in.get<std::uint8_t>() != 0;
  in.get(peak_);
  in.get(peak_x_);
  in.get(raw_peak_);
  in.get(raw_peak_x_);
  samples_ = static_cast<std::size_t>(in.get<std::uint64_t>());
}

}  // namespace geospar::core
