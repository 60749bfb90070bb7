// Global grid of square decomposition cells over the domain, the unit that
// CellPartition assigns to ranks. Header-only and MPI-free: any code may size and query it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/storage/vec2.hpp"

namespace geospar::parallel {

// Cells are numbered row-major, x fastest: cell = iy * nx + ix, with cell (ix, iy)
// covering [origin + (ix, iy) side, origin + (ix + 1, iy + 1) side).
struct DecompositionGrid {
  core::Vec2 origin = core::Vec2::Zero();  // lower-left corner of cell 0, m
  double side = 1.0;                       // cell side, m
  int nx = 1;                              // cells along x
  int ny = 1;                              // cells along y

  int cells() const { return nx * ny; }
  int ix(int cell) const { return cell % nx; }
  int iy(int cell) const { return cell / nx; }
  int cell_at(int cx, int cy) const { return cy * nx + cx; }

  // Cell of p, clamped to the grid: a point outside goes to the nearest border cell,
  // a NaN coordinate to index 0 along that axis.
  int cell_of(const core::Vec2& p) const {
    return cell_at(clamped_index(p.x() - origin.x(), nx), clamped_index(p.y() - origin.y(), ny));
  }

  // Calls f(n) for every cell n sharing an edge or a corner with `cell` (3, 5 or 8 of
  // them; fewer on grids one cell wide), in ascending cell order; never f(cell).
  template <class F>
  void for_each_neighbour(int cell, F&& f) const {
    const int cx = ix(cell);
    const int cy = iy(cell);
    for (int y = cy - 1; y <= cy + 1; ++y) {
      if (y < 0 || y >= ny) continue;
      for (int x = cx - 1; x <= cx + 1; ++x) {
        if (x < 0 || x >= nx || (x == cx && y == cy)) continue;
        f(cell_at(x, y));
      }
    }
  }

  // The cells for_each_neighbour visits, ascending.
  std::vector<int> neighbours(int cell) const {
    std::vector<int> out;
    out.reserve(8);
    for_each_neighbour(cell, [&out](int n) { out.push_back(n); });
    return out;
  }

 private:
  int clamped_index(double offset, int n) const {
    const double f = offset / side;
    if (!(f >= 0.0)) return 0;  // also NaN
    if (f >= static_cast<double>(n)) return n - 1;
    return static_cast<int>(f);
  }
};

// Sizes a grid covering [lo, hi] (origin lo) with square cells of side ≥ min_side,
// the largest interaction range: side = min_side, doubled while the grid would need
// more than max_cells cells (at most INT_MAX; bounded work for METIS on rank 0). Guarantees
// origin + (nx, ny) side ≥ hi componentwise and nx, ny ≥ 1. Throws
// std::invalid_argument on a non-finite box, hi < lo, or min_side not > 0: a
// collective error when every rank passes the same box.
inline DecompositionGrid make_decomposition_grid(const core::Vec2& lo, const core::Vec2& hi, double min_side,
                                                 std::int64_t max_cells = std::int64_t{1} << 20) {
  if (!lo.allFinite() || !hi.allFinite() || !(hi - lo).allFinite() || !(hi.array() >= lo.array()).all()) {
    std::ostringstream msg;
    msg << "decomposition grid: box [(" << lo.x() << ", " << lo.y() << "), (" << hi.x() << ", " << hi.y()
        << ")] is not a finite box with hi >= lo";
    throw std::invalid_argument(msg.str());
  }
  if (!(min_side > 0.0) || !std::isfinite(min_side)) {
    std::ostringstream msg;
    msg << "decomposition grid: cell side " << min_side << " m must be finite and > 0";
    throw std::invalid_argument(msg.str());
  }
  if (max_cells < 1) throw std::invalid_argument("decomposition grid: max_cells must be >= 1");
  const core::Vec2 extent = hi - lo;
  // Cells along one axis: ceil(extent / side), one more if rounding left the far edge uncovered.
  auto count = [](double length, double side) {
    double n = std::max(1.0, std::ceil(length / side));
    if (n * side < length) n += 1.0;
    return n;
  };
  // Cell indices are int: the cap never exceeds INT_MAX.
  const auto cap = static_cast<double>(std::min<std::int64_t>(max_cells, std::numeric_limits<int>::max()));
  double side = min_side;
  while (count(extent.x(), side) * count(extent.y(), side) > cap) side *= 2.0;
  DecompositionGrid grid;
  grid.origin = lo;
  grid.side = side;
  grid.nx = static_cast<int>(count(extent.x(), side));
  grid.ny = static_cast<int>(count(extent.y(), side));
  return grid;
}

}  // namespace geospar::parallel
