// Quantities averaged over a peak's window (peak_window_means.hpp).
#include "core/diagnostics/peak_window_means.hpp"

#include <stdexcept>

namespace geospar::core {

PeakWindowMeans::PeakWindowMeans(double width, std::size_t count)
    : width_(width), count_(count), sums_(count), at_peak_(count, 0.0) {}

void PeakWindowMeans::add(double x, std::span<const double> values, const MovingMeanPeak& peak) {
  if (values.size() != count_) throw std::logic_error("PeakWindowMeans::add: wrong number of values");
  x_.push_back(x);
  values_.emplace_back(values.begin(), values.end());
  for (std::size_t k = 0; k < count_; ++k) sums_[k].add(values[k]);
  while (x_.size() > 1 && x - x_[1] >= width_) {
    for (std::size_t k = 0; k < count_; ++k) sums_[k].add(-values_.front()[k]);
    x_.pop_front();
    values_.pop_front();
  }
  const bool window = peak.has_peak();
  const double value = window ? peak.peak() : peak.raw_peak(), at = window ? peak.peak_x() : peak.raw_peak_x();
  if (seen_ && window == seen_window_ && value == seen_peak_ && at == seen_x_) return;
  seen_ = true;
  seen_window_ = window;
  seen_peak_ = value;
  seen_x_ = at;
  for (std::size_t k = 0; k < count_; ++k)
    at_peak_[k] = window ? sums_[k].value() / static_cast<double>(x_.size()) : values[k];
}

void PeakWindowMeans::save(ByteWriter& out) const {
  out.put(width_);
  out.put(static_cast<std::uint64_t>(count_));
  out.put(std::vector<double>(x_.begin(), x_.end()));
  std::vector<double> flat;
  for (const std::vector<double>& v : values_) flat.insert(flat.end(), v.begin(), v.end());
  out.put(flat);
  out.put(sums_);
  out.put(at_peak_);
  out.put(static_cast<std::uint8_t>(seen_));
  out.put(static_cast<std::uint8_t>(seen_window_));
  out.put(seen_peak_);
  out.put(seen_x_);
}

void PeakWindowMeans::restore(ByteReader& in) {
  in.get(width_);
  count_ = static_cast<std::size_t>(in.get<std::uint64_t>());
  std::vector<double> x, flat;
  in.get(x);
  in.get(flat);
  if (flat.size() != x.size() * count_) in.fail("window values do not match their samples");
  x_.assign(x.begin(), x.end());
  values_.clear();
  for (std::size_t i = 0; i < x.size(); ++i)
    values_.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(i * count_),
                         flat.begin() + static_cast<std::ptrdiff_t>((i + 1) * count_));
  in.get(sums_);
  in.get(at_peak_);
  if (sums_.size() != count_ || at_peak_.size() != count_) in.fail("window sums do not match their count");
  seen_ = in.get<std::uint8_t>() != 0;
  seen_window_ = in.get<std::uint8_t>() != 0;
  in.get(seen_peak_);
  in.get(seen_x_);
}

}  // namespace geospar::core
