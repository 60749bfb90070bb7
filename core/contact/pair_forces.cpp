// Threaded loops of the linear law over disc–disc and disc–wall candidate pairs.
#include "core/contact/pair_forces.hpp"

#include <cmath>

#include "core/contact/disc_row_kernels.hpp"
#include "core/contact/linear_law.hpp"
#include "core/storage/threading.hpp"

namespace geospar::core {

void set_pair_dashpots(const BodyStore& bodies, const DiscStore& discs, const WallStore& walls,
                       const ContactTable& table, DiscRows& rows, WallPairs& wall_pairs) {
  const auto owned = static_cast<std::ptrdiff_t>(rows.discs());
  rows.dashpots.resize(rows.size());
  rows.partner_material.resize(rows.discs());
#pragma omp parallel for schedule(static) if (owned >= min_parallel_items())
  for (std::ptrdiff_t si = 0; si < owned; ++si) {
    const auto i = static_cast<std::size_t>(si);
    const double mi = bodies.mass[static_cast<std::size_t>(discs.body[i])];
    std::int32_t shared = -1;
    bool mixed = false;
    for (auto e = static_cast<std::size_t>(rows.begin[i]); e < static_cast<std::size_t>(rows.begin[i + 1]); ++e) {
      const auto j = static_cast<std::size_t>(rows.partner[e]);
      const double mj = bodies.mass[static_cast<std::size_t>(discs.body[j])];
      rows.dashpots[e] = pair_dashpots(table(discs.material[j], discs.material[i]), mi * mj / (mi + mj));
      mixed = mixed || (shared >= 0 && discs.material[j] != shared);
      shared = discs.material[j];
    }
    rows.partner_material[i] = mixed ? -1 : shared;
  }
  wall_pairs.dashpots.resize(wall_pairs.size());
  for (std::size_t p = 0; p < wall_pairs.size(); ++p) {
    const auto i = static_cast<std::size_t>(wall_pairs.disc[p]);
    const Wall& wall = walls[static_cast<std::size_t>(wall_pairs.wall[p])];
    wall_pairs.dashpots[p] =
        pair_dashpots(table(wall.material, discs.material[i]), bodies.mass[static_cast<std::size_t>(discs.body[i])]);
  }
}

RowKernel best_row_kernel() {
  if (avx512_rows_available()) return RowKernel::avx512;
  if (avx2_rows_available()) return RowKernel::avx2;
  return RowKernel::scalar;
}

void compute_disc_row_forces(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows,
                             std::span<const std::int32_t> which, RowKernel kernel) {
  using Kernel = void (*)(const DiscStore&, const ContactTable&, double, DiscRows&, std::size_t);
  const Kernel vectorised = kernel == RowKernel::avx512 ? disc_row_avx512
                            : kernel == RowKernel::avx2 ? disc_row_avx2
                                                        : disc_row_scalar;
  const auto count = static_cast<std::ptrdiff_t>(which.size());
#pragma omp parallel for schedule(static) if (count >= min_parallel_items())
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(which[static_cast<std::size_t>(k)]);
    (rows.partner_material[i] >= 0 ? vectorised : disc_row_scalar)(discs, table, dt, rows, i);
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
