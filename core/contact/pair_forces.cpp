// Threaded loops of the linear law over disc–disc and disc–wall candidate pairs.
#include "core/contact/pair_forces.hpp"

#include <cmath>

#include "core/contact/linear_law.hpp"
#include "core/storage/threading.hpp"

namespace geospar::core {

void compute_disc_pair_forces(const BodyStore& bodies, const DiscStore& discs, const ContactTable& table, double dt,
                              DiscPairs& pairs, std::size_t first, std::size_t last) {
  // Raw pointers: the compiler cannot prove that the output arrays do not alias the
  // inputs, and would otherwise reload every vector's data pointer each iteration.
  const std::int32_t* __restrict pa = pairs.a.data();
  const std::int32_t* __restrict pb = pairs.b.data();
  const Vec2* __restrict dx = discs.x.data();
  const double* __restrict dr = discs.radius.data();
  const std::int32_t* __restrict dbody = discs.body.data();
  const std::int32_t* __restrict dmat = discs.material.data();
  const Vec2* __restrict bx = bodies.x.data();
  const Vec2* __restrict bv = bodies.v.data();
  const double* __restrict bw = bodies.omega.data();
  const double* __restrict bm = bodies.mass.data();
  ContactHistory* __restrict history = pairs.history.data();
  std::uint8_t* __restrict touching = pairs.touching.data();
  Vec2* __restrict force = pairs.force.data();
  double* __restrict torque_a = pairs.torque_a.data();
  double* __restrict torque_b = pairs.torque_b.data();
  const auto begin = static_cast<std::ptrdiff_t>(first);
  const auto end = static_cast<std::ptrdiff_t>(last);
#pragma omp parallel for schedule(static) if (end - begin >= min_parallel_items())
  for (std::ptrdiff_t p = begin; p < end; ++p) {
    const std::int32_t i = pa[p];
    const std::int32_t j = pb[p];
    const Vec2 d = dx[j] - dx[i];
    const double ri = dr[i];
    const double rsum = ri + dr[j];
    const double dist2 = d.squaredNorm();
    if (dist2 >= rsum * rsum && history[p].bond != BondState::intact) {
      if (touching[p]) {  // else all of it is zero already
        touching[p] = 0;
        history[p] = ContactHistory{};
        force[p] = Vec2::Zero();
        torque_a[p] = 0.0;
        torque_b[p] = 0.0;
      }
      continue;
    }
    const double inverse_dist = 1.0 / std::sqrt(dist2);
    const Vec2 n = d * inverse_dist;
    const double overlap = rsum - dist2 * inverse_dist;
    const Vec2 xc = dx[i] + (ri - 0.5 * overlap) * n;  // contact point: middle of the overlap
    const std::int32_t bi = dbody[i];
    const std::int32_t bj = dbody[j];
    const Vec2 arm_i = xc - bx[bi];
    const Vec2 arm_j = xc - bx[bj];
    const Vec2 v_rel = (bv[bj] + cross(bw[bj], arm_j)) - (bv[bi] + cross(bw[bi], arm_i));
    const double mi = bm[bi];
    const double mj = bm[bj];
    const ContactParams& params = table(dmat[i], dmat[j]);
    const double rj = dr[j];
    const ContactForce f =
        linear_contact(params, n, overlap, v_rel, mi * mj / (mi + mj), dt, 2.0 * (ri < rj ? ri : rj), history[p]);
    // A bond broken while apart leaves a separated pair: it forgets its history.
    if (!(overlap > 0.0) && history[p].bond != BondState::intact) history[p] = ContactHistory{};
    touching[p] = overlap > 0.0 || history[p].bond == BondState::intact;
    force[p] = f.force;
    torque_a[p] = -cross(arm_i, f.force);
    torque_b[p] = cross(arm_j, f.force);
  }
}

void compute_wall_pair_forces(const BodyStore& bodies, const DiscStore& discs, const WallStore& walls,
                              const ContactTable& table, double dt, WallPairs& pairs) {
  const auto np = static_cast<std::ptrdiff_t>(pairs.size());
#pragma omp parallel for schedule(static) if (np >= min_parallel_items())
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
    // Walls are not bodies: they never carry a bond (bond_size unused).
    const ContactForce f = linear_contact(params, n, overlap, v_rel, bodies.mass[bi], dt, 0.0, pairs.history[up]);
    pairs.touching[up] = 1;
    pairs.force[up] = f.force;
    pairs.torque[up] = cross(arm, f.force);
    pairs.kn[up] = params.kn;
  }
}

}  // namespace geospar::core
