// Square-lattice fill of a rectangle with jittered, polydisperse discs.
#include "core/bodies/lattice_fill.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "core/bodies/add_body.hpp"

namespace geospar::core {

double uniform01(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

std::int64_t lattice_fill(const LatticeFill& fill, std::int64_t first_gid, const ContactTable& table, BodyStore& bodies,
                          DiscStore& discs) {
  const double eps = 1e-9 * fill.spacing;
  const auto columns =
      static_cast<std::int64_t>(std::floor((fill.upper.x() - fill.lower.x() + eps) / fill.spacing)) + 1;
  const auto rows = static_cast<std::int64_t>(std::floor((fill.upper.y() - fill.lower.y() + eps) / fill.spacing)) + 1;
  if (columns <= 0 || rows <= 0) return 0;
  std::mt19937_64 rng(fill.seed);
  const auto count = static_cast<std::size_t>(columns * rows);
  std::vector<double> radius(count);
  for (double& r : radius) r = fill.radius_min + (fill.radius_max - fill.radius_min) * uniform01(rng());
  bodies.reserve(bodies.size() + count);
  discs.reserve(discs.size() + count);
  std::size_t k = 0;
  for (std::int64_t j = 0; j < rows; ++j)
    for (std::int64_t i = 0; i < columns; ++i, ++k) {
      const double dx = fill.jitter_x * (2.0 * uniform01(rng()) - 1.0);
      const Vec2 centre(fill.lower.x() + static_cast<double>(i) * fill.spacing + dx,
                        fill.lower.y() + static_cast<double>(j) * fill.spacing);
      const std::int64_t gid = first_gid + static_cast<std::int64_t>(k);
      const DiscSpec spec{gid, centre, radius[k], fill.material};
      add_body(bodies, discs, gid, std::span(&spec, 1), table);
    }
  return static_cast<std::int64_t>(count);
}

}  // namespace geospar::core
