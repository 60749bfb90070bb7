// Threaded loops of the linear law over disc–disc and disc–wall candidate pairs.
#include "core/contact/pair_forces.hpp"

#include <cmath>

#include "core/contact/linear_law.hpp"
#include "core/storage/threading.hpp"

namespace geospar::core {

void set_pair_dashpots(const BodyStore& bodies, const DiscStore& discs, const WallStore& walls,
                       const ContactTable& table, DiscPairs& pairs, WallPairs& wall_pairs) {
  const auto np = static_cast<std::ptrdiff_t>(pairs.size());
  pairs.dashpots.resize(pairs.size());
#pragma omp parallel for schedule(static) if (np >= min_parallel_items())
  for (std::ptrdiff_t sp = 0; sp < np; ++sp) {
    const auto p = static_cast<std::size_t>(sp);
    const auto i = static_cast<std::size_t>(pairs.a[p]);
    const auto j = static_cast<std::size_t>(pairs.b[p]);
    const double mi = bodies.mass[static_cast<std::size_t>(discs.body[i])];
    const double mj = bodies.mass[static_cast<std::size_t>(discs.body[j])];
    pairs.dashpots[p] = pair_dashpots(table(discs.material[i], discs.material[j]), mi * mj / (mi + mj));
  }
  wall_pairs.dashpots.resize(wall_pairs.size());
  for (std::size_t p = 0; p < wall_pairs.size(); ++p) {
    const auto i = static_cast<std::size_t>(wall_pairs.disc[p]);
    const Wall& wall = walls[static_cast<std::size_t>(wall_pairs.wall[p])];
    wall_pairs.dashpots[p] =
        pair_dashpots(table(wall.material, discs.material[i]), bodies.mass[static_cast<std::size_t>(discs.body[i])]);
  }
}

void compute_disc_pair_forces(const DiscStore& discs, const ContactTable& table, double dt, DiscPairs& pairs,
                              std::size_t first, std::size_t last) {
  // Raw pointers: the compiler cannot prove that the output arrays do not alias the
  // inputs, and would otherwise reload every vector's data pointer each iteration.
  const std::int32_t* __restrict pa = pairs.a.data();
  const std::int32_t* __restrict pb = pairs.b.data();
  const Vec2* __restrict dx = discs.x.data();
  const Vec2* __restrict dv = discs.v.data();
  const double* __restrict dw = discs.omega.data();
  const double* __restrict dr = discs.radius.data();
  const std::int32_t* __restrict dmat = discs.material.data();
  const PairDashpots* __restrict dashpots = pairs.dashpots.data();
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
    const DiscPairContact c = disc_pair_contact(table(dmat[i], dmat[j]), dashpots[p], dt, {dx[i], dv[i], dw[i], dr[i]},
                                                {dx[j], dv[j], dw[j], dr[j]}, history[p]);
    if (!c.touching && !touching[p]) continue;  // apart before and now: its entries are zero already
    touching[p] = c.touching;
    force[p] = c.force;
    torque_a[p] = c.torque_a;
    torque_b[p] = c.torque_b;
  }
}

void compute_wall_pair_forces(const DiscStore& discs, const WallStore& walls, const ContactTable& table, double dt,
                              WallPairs& pairs) {
  const auto np = static_cast<std::ptrdiff_t>(pairs.size());
#pragma omp parallel for schedule(static) if (np >= min_parallel_items())
  for (std::ptrdiff_t p = 0; p < np; ++p) {
    const auto up = static_cast<std::size_t>(p);
    const auto i = static_cast<std::size_t>(pairs.disc[up]);
    const Wall& wall = walls[static_cast<std::size_t>(pairs.wall[up])];
    const double r = discs.radius[i];
    const auto [n, overlap] = wall_contact_geometry(wall, discs.x[i], r);
    if (overlap <= 0.0) {
      pairs.touching[up] = 0;
      pairs.history[up] = ContactHistory{};
      pairs.force[up] = Vec2::Zero();
      pairs.torque[up] = 0.0;
      pairs.kn[up] = 0.0;
      continue;
    }
    // n from the wall to the disc; the contact point at −arm·n from the disc's centre.
    const Vec2 t(-n.y(), n.x());
    const double arm = r - 0.5 * overlap;
    const Vec2 dv = discs.v[i] - wall.velocity;
    const double vn = dv.dot(n);
    const double vt = dv.dot(t) - discs.omega[i] * arm;
    const ContactParams& params = table(wall.material, discs.material[i]);
    // Walls are not bodies: they never carry a bond (bond_size unused).
    const ContactForce f = linear_contact(params, pairs.dashpots[up], overlap, vn, vt, dt, 0.0, pairs.history[up]);
    pairs.touching[up] = 1;
    pairs.force[up] = f.normal * n + f.tangential * t;
    pairs.torque[up] = -arm * f.tangential;
    pairs.kn[up] = params.kn;
  }
}

}  // namespace geospar::core
