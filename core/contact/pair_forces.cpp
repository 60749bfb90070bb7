// Threaded loops of the linear law over disc–disc and disc–wall candidate pairs.
#include "core/contact/pair_forces.hpp"

#include <cmath>

#include "core/contact/linear_law.hpp"
#include "core/storage/threading.hpp"

namespace geospar::core {

void compute_disc_pair_forces(const BodyStore& bodies, const DiscStore& discs, const ContactTable& table, double dt,
                              DiscPairs& pairs) {
  const auto np = static_cast<std::ptrdiff_t>(pairs.size());
#pragma omp parallel for schedule(static) if (np >= min_parallel_items)
  for (std::ptrdiff_t p = 0; p < np; ++p) {
    const auto up = static_cast<std::size_t>(p);
    const auto i = static_cast<std::size_t>(pairs.a[up]);
    const auto j = static_cast<std::size_t>(pairs.b[up]);
    const Vec2 d = discs.x[j] - discs.x[i];
    const double ri = discs.radius[i];
    const double rsum = ri + discs.radius[j];
    const double dist2 = d.squaredNorm();
    if (dist2 >= rsum * rsum) {
      pairs.touching[up] = 0;
      pairs.history[up] = ContactHistory{};
      pairs.force[up] = Vec2::Zero();
      pairs.torque_a[up] = 0.0;
      pairs.torque_b[up] = 0.0;
      pairs.kn[up] = 0.0;
      continue;
    }
    const double dist = std::sqrt(dist2);
    const Vec2 n = d / dist;
    const double overlap = rsum - dist;
    const Vec2 xc = discs.x[i] + (ri - 0.5 * overlap) * n;  // contact point: middle of the overlap
    const auto bi = static_cast<std::size_t>(discs.body[i]);
    const auto bj = static_cast<std::size_t>(discs.body[j]);
    const Vec2 arm_i = xc - bodies.x[bi];
    const Vec2 arm_j = xc - bodies.x[bj];
    const Vec2 v_rel = (bodies.v[bj] + cross(bodies.omega[bj], arm_j)) - (bodies.v[bi] + cross(bodies.omega[bi], arm_i));
    const double mi = bodies.mass[bi];
    const double mj = bodies.mass[bj];
    const ContactParams& params = table(discs.material[i], discs.material[j]);
    const ContactForce f = linear_contact(params, n, overlap, v_rel, mi * mj / (mi + mj), dt, pairs.history[up].shear);
    pairs.touching[up] = 1;
    pairs.force[up] = f.force;
    pairs.torque_a[up] = -cross(arm_i, f.force);
    pairs.torque_b[up] = cross(arm_j, f.force);
    pairs.kn[up] = params.kn;
  }
}

void compute_wall_pair_forces(const BodyStore& bodies, const DiscStore& discs, const WallStore& walls,
                              const ContactTable& table, double dt, WallPairs& pairs) {
  const auto np = static_cast<std::ptrdiff_t>(pairs.size());
#pragma omp parallel for schedule(static) if (np >= min_parallel_items)
  for (std::ptrdiff_t p = 0; p < np; ++p) {
    const auto up = static_cast<std::size_t>(p);
    const auto i = static_cast<std::size_t>(pairs.disc[up]);
    const Wall& wall = walls[static_cast<std::size_t>(pairs.wall[up])];
    const Vec2& xi = discs.x[i];
    const double r = discs.radius[i];
    const auto [n, overlap] = wall_contact_geometry(wall, xi, r);
    if (overlap <= 0.0) {
      pairs.touching[up] = 0;
      pairs.history[up] = ContactHistory{};
      pairs.force[up] = Vec2::Zero();
      pairs.torque[up] = 0.0;
      pairs.kn[up] = 0.0;
      continue;
    }
    const auto bi = static_cast<std::size_t>(discs.body[i]);
    const Vec2 xc = xi - (r - 0.5 * overlap) * n;
    const Vec2 arm = xc - bodies.x[bi];
    const Vec2 v_rel = bodies.v[bi] + cross(bodies.omega[bi], arm) - wall.velocity;
    const ContactParams& params = table(wall.material, discs.material[i]);
    const ContactForce f = linear_contact(params, n, overlap, v_rel, bodies.mass[bi], dt, pairs.history[up].shear);
    pairs.touching[up] = 1;
    pairs.force[up] = f.force;
    pairs.torque[up] = cross(arm, f.force);
    pairs.kn[up] = params.kn;
  }
}

}  // namespace geospar::core
