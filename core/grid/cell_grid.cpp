// Cell grid sizing and counting-sort binning.
#include "core/grid/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace geospar::core {

void CellGrid::cover(const Vec2& lo, const Vec2& hi, double min_side, std::int64_t max_cells) {
  origin_ = lo;
  const Vec2 extent = (hi - lo).cwiseMax(Vec2(min_side, min_side));
  side_ = min_side;
  auto count = [&](double s) {
    return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(extent.x() / s))) *
           std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(extent.y() / s)));
  };
  while (count(side_) > max_cells) side_ *= 2.0;
  nx_ = static_cast<int>(std::max(1.0, std::ceil(extent.x() / side_)));
  ny_ = static_cast<int>(std::max(1.0, std::ceil(extent.y() / side_)));
  inverse_side_ = 1.0 / side_;
}

void CellGrid::bin(std::span<const std::int32_t> keys) {
  start_.assign(static_cast<std::size_t>(cells()) + 1, 0);
  for (const auto key : keys) ++start_[static_cast<std::size_t>(key) + 1];
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(keys.size());
  // Stable: items of one cell keep their index order.
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < keys.size(); ++k)
    items_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(keys[k])]++)] = static_cast<std::int32_t>(k);
}

}  // namespace geospar::core
