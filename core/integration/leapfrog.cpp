// Force summation in canonical order, local damping and the leap-frog update.
#include "core/integration/leapfrog.hpp"

#include <algorithm>
#include <cmath>

#include "core/storage/rigid_layout.hpp"
#include "core/storage/threading.hpp"

namespace geospar::core {

namespace {

// Cundall local damping of one component (DESIGN §2.4).
inline double damp(double f, double v_estimate, double alpha) {
  if (v_estimate == 0.0) return f;
  return f - alpha * std::abs(f) * (v_estimate > 0.0 ? 1.0 : -1.0);
}

}  // namespace

double advance_bodies(BodyStore& bodies, DiscStore& discs, const DiscRows& rows, const WallPairs& wall_pairs,
                      const SheetPairs& sheet_pairs, const Vec2& gravity, double local_damping, double dt,
                      std::size_t owned_bodies, std::span<const Vec2> reference) {
  const auto nb = static_cast<std::ptrdiff_t>(owned_bodies);
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2) if (nb >= min_parallel_items())
  for (std::ptrdiff_t kk = 0; kk < nb; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    Vec2 f;
    double t;
    body_contact_resultant(bodies, discs, rows, wall_pairs, sheet_pairs, k, f, t);
    const double m = bodies.mass[k];
    f += m * gravity;
    if (local_damping > 0.0) {
      const Vec2 v_est = bodies.v[k] + (0.5 * dt / m) * f;
      const double w_est = bodies.omega[k] + (0.5 * dt / bodies.inertia[k]) * t;
      f = Vec2(damp(f.x(), v_est.x(), local_damping), damp(f.y(), v_est.y(), local_damping));
      t = damp(t, w_est, local_damping);
    }
    bodies.force[k] = f;
    bodies.torque[k] = t;
    bodies.v[k] += (dt / m) * f;
    bodies.omega[k] += (dt / bodies.inertia[k]) * t;
    bodies.x[k] += dt * bodies.v[k];
    bodies.theta[k] += dt * bodies.omega[k];
    place_body_discs(bodies, discs, k);
    const auto first = static_cast<std::size_t>(bodies.disc_begin[k]);
    const auto last = first + static_cast<std::size_t>(bodies.disc_count[k]);
    for (std::size_t d = first; d < last; ++d) max_d2 = std::max(max_d2, (discs.x[d] - reference[d]).squaredNorm());
  }
  return max_d2;
}

void place_discs(const BodyStore& bodies, DiscStore& discs, std::size_t first_body, std::size_t last_body) {
  const auto begin = static_cast<std::ptrdiff_t>(first_body);
  const auto end = static_cast<std::ptrdiff_t>(last_body);
#pragma omp parallel for schedule(static) if (end - begin >= min_parallel_items())
  for (std::ptrdiff_t k = begin; k < end; ++k) place_body_discs(bodies, discs, static_cast<std::size_t>(k));
}

}  // namespace geospar::core
