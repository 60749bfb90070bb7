// Threaded loops of the linear law over disc–disc and disc–wall candidate pairs.
#include "core/contact/pair_forces.hpp"

#include <cmath>

#include "core/contact/linear_law.hpp"
#include "core/storage/threading.hpp"

namespace geospar::core {

void set_pair_dashpots(const BodyStore& bodies, const DiscStore& discs, const WallStore& walls,
                       const ContactTable& table, DiscRows& rows, WallPairs& wall_pairs) {
  const auto owned = static_cast<std::ptrdiff_t>(rows.discs());
  rows.dashpots.resize(rows.size());
#pragma omp parallel for schedule(static) if (owned >= min_parallel_items())
  for (std::ptrdiff_t si = 0; si < owned; ++si) {
    const auto i = static_cast<std::size_t>(si);
    const double mi = bodies.mass[static_cast<std::size_t>(discs.body[i])];
    for (auto e = static_cast<std::size_t>(rows.begin[i]); e < static_cast<std::size_t>(rows.begin[i + 1]); ++e) {
      const auto j = static_cast<std::size_t>(rows.partner[e]);
      const double mj = bodies.mass[static_cast<std::size_t>(discs.body[j])];
      rows.dashpots[e] = pair_dashpots(table(discs.material[i], discs.material[j]), mi * mj / (mi + mj));
    }
  }
  wall_pairs.dashpots.resize(wall_pairs.size());
  for (std::size_t p = 0; p < wall_pairs.size(); ++p) {
    const auto i = static_cast<std::size_t>(wall_pairs.disc[p]);
    const Wall& wall = walls[static_cast<std::size_t>(wall_pairs.wall[p])];
    wall_pairs.dashpots[p] =
        pair_dashpots(table(wall.material, discs.material[i]), bodies.mass[static_cast<std::size_t>(discs.body[i])]);
  }
}

void compute_disc_row_forces(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows,
                             std::span<const std::int32_t> which) {
  // Raw pointers: the compiler cannot prove that the output arrays do not alias the
  // inputs, and would otherwise reload every vector's data pointer each iteration.
  const std::int32_t* __restrict begin = rows.begin.data();
  const std::int32_t* __restrict partner = rows.partner.data();
  const Vec2* __restrict dx = discs.x.data();
  const Vec2* __restrict dv = discs.v.data();
  const double* __restrict dw = discs.omega.data();
  const double* __restrict dr = discs.radius.data();
  const std::int32_t* __restrict dmat = discs.material.data();
  const PairDashpots* __restrict dashpots = rows.dashpots.data();
  ContactHistory* __restrict history = rows.history.data();
  std::uint8_t* __restrict touching = rows.touching.data();
  Vec2* __restrict force = rows.force.data();
  double* __restrict torque = rows.torque.data();
  const auto count = static_cast<std::ptrdiff_t>(which.size());
#pragma omp parallel for schedule(static) if (count >= min_parallel_items())
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const std::int32_t i = which[static_cast<std::size_t>(k)];
    const DiscKinematics self{dx[i], dv[i], dw[i], dr[i]};
    const std::int32_t material = dmat[i];
    double fx = 0.0, fy = 0.0, t = 0.0;
    for (std::int32_t e = begin[i]; e < begin[i + 1]; ++e) {
      const std::int32_t j = partner[e];
      // Evaluated with the partner as a: the force on b is the force on this disc.
      const DiscPairContact c =
          disc_pair_contact(table(dmat[j], material), dashpots[e], dt, {dx[j], dv[j], dw[j], dr[j]}, self, history[e]);
      if (!c.touching && !touching[e]) continue;  // apart before and now: nothing to add
      touching[e] = c.touching;
      fx += c.force.x();
      fy += c.force.y();
      t += c.torque_b;
    }
    force[i] = Vec2(fx, fy);
    torque[i] = t;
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
