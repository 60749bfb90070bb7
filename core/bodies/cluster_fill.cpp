// Two-disc clusters of two sizes placed by random sequential insertion, with a
// uniform hash grid for the overlap checks.
#include "core/bodies/cluster_fill.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/bodies/add_body.hpp"
#include "core/bodies/lattice_fill.hpp"

namespace geospar::core {

namespace {

[[noreturn]] void refuse(const std::string& what, double value, const std::string& rule) {
  std::ostringstream msg;
  msg << "cluster fill: " << what << " " << value << " " << rule;
  throw std::invalid_argument(msg.str());
}

void check_mix(const ClusterMix& m) {
  if (!(m.radius > 0.0) || !std::isfinite(m.radius)) refuse("radius", m.radius, "m must be finite and > 0");
  if (!(m.disc_ratio > 0.0 && m.disc_ratio <= 1.0)) refuse("disc_ratio", m.disc_ratio, "is outside (0, 1]");
  // d = (1 − o)(r1 + r2) > r1 − r2 keeps the smaller disc out of the larger one.
  const double overlap_limit = 2.0 * m.disc_ratio / (1.0 + m.disc_ratio);
  if (!(m.overlap >= 0.0 && m.overlap < overlap_limit)) {
    std::ostringstream rule;
    rule << "is outside [0, " << overlap_limit << ") (at or beyond it the smaller disc lies inside the larger)";
    refuse("overlap", m.overlap, rule.str());
  }
  if (!(m.size_ratio >= 1.0) || !std::isfinite(m.size_ratio)) refuse("size_ratio", m.size_ratio, "must be ≥ 1");
  if (!(m.number_ratio >= 0.0) || !std::isfinite(m.number_ratio))
    refuse("number_ratio", m.number_ratio, "must be finite and ≥ 0");
  if (!(m.spread >= 0.0 && m.spread < 1.0)) refuse("spread", m.spread, "is outside [0, 1)");
}

void check_fill(const ClusterFill& f, const ContactTable& table) {
  const std::string problem = polygon_problem(f.region);
  if (!problem.empty()) throw std::invalid_argument("cluster fill: region: " + problem);
  if (!(f.y_min < f.y_max)) {
    std::ostringstream rule;
    rule << "m must lie below y_max (" << f.y_max << " m)";
    refuse("band y_min", f.y_min, rule.str());
  }
  check_mix(f.mix);
  if (!(f.scale > 0.0) || !std::isfinite(f.scale)) refuse("scale", f.scale, "must be finite and > 0");
  if (f.count < 0) refuse("count", static_cast<double>(f.count), "must be ≥ 0");
  if (f.first_index < 0) refuse("first_index", static_cast<double>(f.first_index), "must be ≥ 0");
  if (f.max_attempts < 1) refuse("max_attempts", static_cast<double>(f.max_attempts), "must be ≥ 1");
  if (f.material < 0 || f.material >= table.count())
    refuse("material", f.material, "is not a row of the contact table (" + std::to_string(table.count()) + " rows)");
  if (!(table.density(f.material) > 0.0))
    refuse("density", table.density(f.material), "kg/m³ of material '" + table.name(f.material) + "' must be > 0");
}

// Bounding box of region ∩ {y_min ≤ y ≤ y_max}: the parts of the edges inside the
// band, clipped by parameter t ∈ [0, 1] along each edge. False when it is empty.
bool band_bounds(const Polygon& region, double y_min, double y_max, Vec2& lo, Vec2& hi) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  lo = Vec2(inf, inf);
  hi = Vec2(-inf, -inf);
  const std::vector<Vec2>& v = region.vertices;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2& p = v[i];
    const Vec2 e = v[(i + 1) % n] - p;
    double t0 = 0.0;
    double t1 = 1.0;
    if (e.y() == 0.0) {
      if (p.y() < y_min || p.y() > y_max) continue;
    } else {
      const double ta = (y_min - p.y()) / e.y();
      const double tb = (y_max - p.y()) / e.y();
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
      if (t0 > t1) continue;
    }
    for (const double t : {t0, t1}) {
      const Vec2 q = p + t * e;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  return lo.x() <= hi.x();
}

// Discs bucketed by the cell of their centre; cells at least one largest diameter
// wide, so a disc can only overlap discs of the 3 × 3 cells around its own.
class DiscGrid {
 public:
  DiscGrid(const Vec2& lo, const Vec2& hi, double cell, std::int64_t expected_discs) : cell_(cell) {
    // Bound the number of cells by a few per disc: a larger cell keeps the 3 × 3 rule.
    const double cap = 4.0 * static_cast<double>(std::max<std::int64_t>(expected_discs, 256));
    const Vec2 size = hi - lo;
    while ((size.x() / cell_ + 3.0) * (size.y() / cell_ + 3.0) > cap) cell_ *= 2.0;
    lo_ = lo - Vec2(cell_, cell_);
    nx_ = static_cast<std::int64_t>(size.x() / cell_) + 3;
    ny_ = static_cast<std::int64_t>(size.y() / cell_) + 3;
    head_.assign(static_cast<std::size_t>(nx_ * ny_), -1);
  }

  void insert(const Vec2& c, double r) {
    const auto [ix, iy] = cell_of(c);
    const std::size_t h = static_cast<std::size_t>(iy * nx_ + ix);
    next_.push_back(head_[h]);
    head_[h] = static_cast<std::int64_t>(centre_.size());
    centre_.push_back(c);
    radius_.push_back(r);
  }

  // No disc of the grid with |c − c'| < r + r', for c in the box given at construction.
  bool free(const Vec2& c, double r) const {
    const auto [ix, iy] = cell_of(c);
    for (std::int64_t j = std::max<std::int64_t>(iy - 1, 0); j <= std::min(iy + 1, ny_ - 1); ++j)
      for (std::int64_t i = std::max<std::int64_t>(ix - 1, 0); i <= std::min(ix + 1, nx_ - 1); ++i)
        for (std::int64_t d = head_[static_cast<std::size_t>(j * nx_ + i)]; d >= 0;
             d = next_[static_cast<std::size_t>(d)]) {
          const double reach = r + radius_[static_cast<std::size_t>(d)];
          if ((c - centre_[static_cast<std::size_t>(d)]).squaredNorm() < reach * reach) return false;
        }
    return true;
  }

 private:
  std::array<std::int64_t, 2> cell_of(const Vec2& c) const {
    const Vec2 s = (c - lo_) / cell_;
    return {std::clamp<std::int64_t>(static_cast<std::int64_t>(s.x()), 0, nx_ - 1),
            std::clamp<std::int64_t>(static_cast<std::int64_t>(s.y()), 0, ny_ - 1)};
  }

  double cell_;
  Vec2 lo_;
  std::int64_t nx_ = 0;
  std::int64_t ny_ = 0;
  std::vector<std::int64_t> head_;  // first disc of each cell, −1 when empty
  std::vector<std::int64_t> next_;  // next disc of the same cell, −1 at the end
  std::vector<Vec2> centre_;
  std::vector<double> radius_;
};

// Whether a disc lies inside the region and the band.
bool disc_inside(const ClusterFill& f, const Vec2& c, double r) {
  return c.y() - r >= f.y_min && c.y() + r <= f.y_max && polygon_contains(f.region, c) &&
         distance_to_boundary(f.region, c) >= r;
}

}  // namespace

bool cluster_is_large(std::int64_t k, double number_ratio) {
  const double period = 1.0 + number_ratio;
  return std::floor(static_cast<double>(k + 1) / period) > std::floor(static_cast<double>(k) / period);
}

std::int64_t large_cluster_count(std::int64_t first_index, std::int64_t count, double number_ratio) {
  const double period = 1.0 + number_ratio;
  return static_cast<std::int64_t>(std::floor(static_cast<double>(first_index + count) / period) -
                                   std::floor(static_cast<double>(first_index) / period));
}

ClusterShape cluster_shape(const ClusterMix& mix, bool large, double factor) {
  ClusterShape s;
  s.r1 = mix.radius * factor * (large ? mix.size_ratio : 1.0);
  s.r2 = mix.disc_ratio * s.r1;
  s.distance = (1.0 - mix.overlap) * (s.r1 + s.r2);
  return s;
}

double cluster_area(const ClusterShape& shape) {
  return std::numbers::pi * (shape.r1 * shape.r1 + shape.r2 * shape.r2) -
         disc_lens(shape.r1, shape.r2, shape.distance).area;
}

double expected_solid_area(const ClusterMix& mix, std::int64_t first_index, std::int64_t count) {
  check_mix(mix);
  if (count < 0) refuse("count", static_cast<double>(count), "must be ≥ 0");
  if (first_index < 0) refuse("first_index", static_cast<double>(first_index), "must be ≥ 0");
  const std::int64_t large = large_cluster_count(first_index, count, mix.number_ratio);
  const double small_area = cluster_area(cluster_shape(mix, false, 1.0));
  const double weight =
      static_cast<double>(count - large) + mix.size_ratio * mix.size_ratio * static_cast<double>(large);
  return weight * small_area * (1.0 + mix.spread * mix.spread / 3.0);
}

double band_area(const Polygon& region, double y_min, double y_max) {
  return polygon_area_below(region, y_max) - polygon_area_below(region, y_min);
}

double scale_for_porosity(const ClusterFill& fill, double porosity) {
  if (!(porosity >= 0.0 && porosity < 1.0)) refuse("porosity", porosity, "is outside [0, 1)");
  if (!(fill.count > 0)) refuse("count", static_cast<double>(fill.count), "must be > 0 to reach a porosity");
  const std::string problem = polygon_problem(fill.region);
  if (!problem.empty()) throw std::invalid_argument("cluster fill: region: " + problem);
  const double area = band_area(fill.region, fill.y_min, fill.y_max);
  if (!(area > 0.0)) {
    std::ostringstream msg;
    msg << "cluster fill: the band [" << fill.y_min << ", " << fill.y_max << "] m holds no area of the region";
    throw std::invalid_argument(msg.str());
  }
  return std::sqrt((1.0 - porosity) * area / expected_solid_area(fill.mix, fill.first_index, fill.count));
}

ClusterFillResult cluster_fill(const ClusterFill& fill, std::int64_t first_gid, const ContactTable& table,
                               BodyStore& bodies, DiscStore& discs) {
  check_fill(fill, table);
  Vec2 lo;
  Vec2 hi;
  if (!band_bounds(fill.region, fill.y_min, fill.y_max, lo, hi)) {
    std::ostringstream msg;
    msg << "cluster fill: the band [" << fill.y_min << ", " << fill.y_max << "] m misses the region";
    throw std::invalid_argument(msg.str());
  }
  // Discs already stored that reach into the box are obstacles.
  const ClusterMix& mix = fill.mix;
  double r_max = mix.radius * fill.scale * mix.size_ratio * (1.0 + mix.spread);
  std::vector<std::size_t> obstacles;
  for (std::size_t d = 0; d < discs.size(); ++d) {
    const Vec2& c = discs.x[d];
    const double r = discs.radius[d];
    if (c.x() + r < lo.x() || c.x() - r > hi.x() || c.y() + r < lo.y() || c.y() - r > hi.y()) continue;
    obstacles.push_back(d);
    r_max = std::max(r_max, r);
  }
  DiscGrid grid(lo, hi, 2.0 * r_max, 2 * fill.count + static_cast<std::int64_t>(obstacles.size()));
  for (const std::size_t d : obstacles) grid.insert(discs.x[d], discs.radius[d]);

  std::mt19937_64 rng(fill.seed);
  ClusterFillResult result;
  bodies.reserve(bodies.size() + static_cast<std::size_t>(fill.count));
  discs.reserve(discs.size() + 2 * static_cast<std::size_t>(fill.count));
  for (std::int64_t i = 0; i < fill.count; ++i) {
    const bool large = cluster_is_large(fill.first_index + i, mix.number_ratio);
    const double factor = fill.scale * (1.0 + mix.spread * (2.0 * uniform01(rng()) - 1.0));
    const ClusterShape shape = cluster_shape(mix, large, factor);
    // Centroid of the union on the axis from the larger centre (at 0) to the smaller
    // (at distance): x_g = (A2·distance − ∫x dA of the lens) / area.
    const DiscLens lens = disc_lens(shape.r1, shape.r2, shape.distance);
    const double area = cluster_area(shape);
    const double x_g = (std::numbers::pi * shape.r2 * shape.r2 * shape.distance - lens.moment) / area;
    bool placed = false;
    std::array<Vec2, 2> centre;
    for (std::int64_t attempt = 0; attempt < fill.max_attempts && !placed; ++attempt) {
      const double x = lo.x() + (hi.x() - lo.x()) * uniform01(rng());
      const double y = lo.y() + (hi.y() - lo.y()) * uniform01(rng());
      const double angle = 2.0 * std::numbers::pi * uniform01(rng());
      ++result.attempts;
      const Vec2 axis(std::cos(angle), std::sin(angle));
      centre = {Vec2(x, y) - x_g * axis, Vec2(x, y) + (shape.distance - x_g) * axis};
      placed = disc_inside(fill, centre[0], shape.r1) && disc_inside(fill, centre[1], shape.r2) &&
               grid.free(centre[0], shape.r1) && grid.free(centre[1], shape.r2);
    }
    if (!placed) break;
    const std::int64_t gid = first_gid + 2 * i;
    const std::array<DiscSpec, 2> specs{DiscSpec{gid, centre[0], shape.r1, fill.material},
                                        DiscSpec{gid + 1, centre[1], shape.r2, fill.material}};
    add_body(bodies, discs, gid, specs, table);
    grid.insert(centre[0], shape.r1);
    grid.insert(centre[1], shape.r2);
    ++result.placed;
    result.large += large ? 1 : 0;
    result.solid_area += area;
  }
  return result;
}

}  // namespace geospar::core
