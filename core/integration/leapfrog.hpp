// Summing contact forces onto bodies and the leap-frog update (DESIGN §2.4;
// Cundall & Strack 1979):
//   v(t+dt/2) = v(t−dt/2) + dt·F(t)/m,   x(t+dt) = x(t) + dt·v(t+dt/2),
// the same for ω, θ with the torque and I; then every disc is placed rigidly.
#pragma once

#include "core/grid/contact_pairs.hpp"
#include "core/sheets/sheet_pairs.hpp"

namespace geospar::core {

// Σ of the contact forces and torques on body k: each disc's row sum (its disc partners
// in gid order), then its walls in gid order, then its sheet elements in gid order
// (forces, and torques about the disc's centre); the body adds its discs in body order,
// each disc's force with its arm x_disc − x_body (the canonical order).
inline void body_contact_resultant(const BodyStore& bodies, const DiscStore& discs, const DiscRows& rows,
                                   const WallPairs& wall_pairs, const SheetPairs& sheet_pairs, std::size_t k, Vec2& f,
                                   double& t) {
  f = Vec2::Zero();
  t = 0.0;
  const auto first = static_cast<std::size_t>(bodies.disc_begin[k]);
  const auto last = first + static_cast<std::size_t>(bodies.disc_count[k]);
  for (std::size_t d = first; d < last; ++d) {
    Vec2 fd = rows.force[d];
    double td = rows.torque[d];
    for (auto w = wall_pairs.begin[d]; w < wall_pairs.begin[d + 1]; ++w) {
      fd += wall_pairs.force[static_cast<std::size_t>(w)];
      td += wall_pairs.torque[static_cast<std::size_t>(w)];
    }
    for (auto e = sheet_pairs.begin[d]; e < sheet_pairs.begin[d + 1]; ++e) {
      fd += sheet_pairs.force[static_cast<std::size_t>(e)];
      td += sheet_pairs.torque[static_cast<std::size_t>(e)];
    }
    f += fd;
    const Vec2& o = discs.offset[d];
    t += (o.x() == 0.0 && o.y() == 0.0) ? td : td + cross(discs.x[d] - bodies.x[k], fd);
  }
}

// One pass over the first `owned_bodies` bodies, each by one thread:
//   F = Σ contact forces (body_contact_resultant's canonical order) + m·g, T likewise;
//   Cundall's local non-viscous damping per component, F_k ← F_k − α·|F_k|·sign(v̂_k)
//   with v̂ = v + F·dt/(2m) the velocity estimate at t (as Yade), the same for T
//   (α = 0 disables it); stored in bodies.force and bodies.torque;
//   the leap-frog update v += dt·F/m, ω += dt·T/I, x += dt·v, θ += dt·ω;
//   the world positions of the body's discs.
// Returns the largest squared distance of an owned disc from `reference` (its position
// at the last build).
double advance_bodies(BodyStore& bodies, DiscStore& discs, const DiscRows& rows, const WallPairs& wall_pairs,
                      const SheetPairs& sheet_pairs, const Vec2& gravity, double local_damping, double dt,
                      std::size_t owned_bodies, std::span<const Vec2> reference);

// World positions of the discs of bodies [first_body, last_body) (the ghosts).
void place_discs(const BodyStore& bodies, DiscStore& discs, std::size_t first_body, std::size_t last_body);

}  // namespace geospar::core
