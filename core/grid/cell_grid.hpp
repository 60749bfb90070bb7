// Square cell grid over a rectangle, with a counting-sort binning of points:
// items of cell c are items()[start(c) .. start(c+1)). O(N + cells).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/storage/vec2.hpp"

namespace geospar::core {

class CellGrid {
 public:
  // Covers [lo, hi] with square cells of side ≥ min_side. When that would need more
  // than max_cells cells the side grows instead (bounded memory for stray bodies).
  void cover(const Vec2& lo, const Vec2& hi, double min_side, std::int64_t max_cells = 1 << 24);

  // Cell of p in row-major order (x fastest), clamped to the grid.
  int cell_of(const Vec2& p) const {
    int cx = static_cast<int>((p.x() - origin_.x()) * inverse_side_);
    int cy = static_cast<int>((p.y() - origin_.y()) * inverse_side_);
    cx = cx < 0 ? 0 : (cx >= nx_ ? nx_ - 1 : cx);
    cy = cy < 0 ? 0 : (cy >= ny_ ? ny_ - 1 : cy);
    return cy * nx_ + cx;
  }

  // Bins item k at cell keys[k]; keys must lie in [0, cells()).
  void bin(std::span<const std::int32_t> keys);

  std::span<const std::int32_t> items_in(int cell) const {
    const auto b = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell)]);
    const auto e = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell) + 1]);
    return {items_.data() + b, e - b};
  }
  std::span<const std::int32_t> items() const { return items_; }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int cells() const { return nx_ * ny_; }
  double side() const { return side_; }
  const Vec2& origin() const { return origin_; }

 private:
  Vec2 origin_ = Vec2::Zero();
  double side_ = 1.0;
  double inverse_side_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  std::vector<std::int32_t> start_;  // cells + 1
  std::vector<std::int32_t> items_;  // item indices grouped by cell
  std::vector<std::int32_t> fill_;   // binning cursor, kept to avoid reallocation
};

}  // namespace geospar::core
