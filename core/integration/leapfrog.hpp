// Summing contact forces onto bodies and the leap-frog update (DESIGN §2.4;
// Cundall & Strack 1979):
//   v(t+dt/2) = v(t−dt/2) + dt·F(t)/m,   x(t+dt) = x(t) + dt·v(t+dt/2),
// the same for ω, θ with the torque and I; then every disc is placed rigidly.
#pragma once

#include "core/grid/contact_pairs.hpp"

namespace geospar::core {

// F = Σ contact forces (each disc's disc partners in gid order, then its walls in
// gid order, discs in body order) + m·g, then Cundall's local non-viscous damping
// per component, F_k ← F_k − α·|F_k|·sign(F_k·v̂_k) with v̂ = v + F·dt/(2m) the
// velocity estimate at t (as Yade), the same for the torque. α = 0 disables it.
void sum_body_forces(BodyStore& bodies, const DiscPairs& pairs, const WallPairs& wall_pairs,
                     const Vec2& gravity, double local_damping, double dt, std::size_t owned_bodies);

// Leap-frog step of the first `owned_bodies` bodies.
void integrate_bodies(BodyStore& bodies, double dt, std::size_t owned_bodies);

// World positions of discs [first, last) from their bodies; returns the largest
// squared distance of one of them from `reference` (its position at the last build;
// an empty reference skips the measure).
double place_discs(const BodyStore& bodies, DiscStore& discs, std::span<const Vec2> reference, std::size_t first,
                   std::size_t last);

}  // namespace geospar::core
