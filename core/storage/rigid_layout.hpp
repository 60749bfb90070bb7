// How discs hang off their bodies: the world positions of a body's discs from its
// centroid and rotation, and reordering bodies with their discs kept contiguous.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::core {

// x_disc = x_body + R(θ)·offset, v_disc = v_body + ω×(R(θ)·offset), ω_disc = ω for
// every disc of body k; R(θ) is evaluated once per body, and not at all when every disc
// sits at the centroid.
inline void place_body_discs(const BodyStore& bodies, DiscStore& discs, std::size_t k) {
  const auto first = static_cast<std::size_t>(bodies.disc_begin[k]);
  const auto last = first + static_cast<std::size_t>(bodies.disc_count[k]);
  const Vec2& x = bodies.x[k];
  const Vec2& v = bodies.v[k];
  const double omega = bodies.omega[k];
  bool rotation_known = false;
  double c = 1.0;
  double s = 0.0;
  for (std::size_t d = first; d < last; ++d) {
    discs.omega[d] = omega;
    const Vec2& o = discs.offset[d];
    if (o.x() == 0.0 && o.y() == 0.0) {
      discs.x[d] = x;
      discs.v[d] = v;
      continue;
    }
    if (!rotation_known) {
      c = std::cos(bodies.theta[k]);
      s = std::sin(bodies.theta[k]);
      rotation_known = true;
    }
    const Vec2 arm(c * o.x() - s * o.y(), s * o.x() + c * o.y());
    discs.x[d] = x + arm;
    discs.v[d] = v + cross(omega, arm);
  }
}

// New body k is old body order[k] (a full permutation); discs follow their bodies,
// disc_begin and disc.body are rewritten. `disc_order` and `scratch` are reused buffers.
void reorder_bodies(BodyStore& bodies, DiscStore& discs, std::span<const std::int32_t> order,
                    std::vector<std::int32_t>& disc_order, std::vector<char>& scratch);

// Keeps the bodies whose keep[k] is true, in their order, with their discs; drops the
// others. The buffers are reused as in reorder_bodies.
void keep_bodies(BodyStore& bodies, DiscStore& discs, const std::vector<char>& keep, std::vector<std::int32_t>& order,
                 std::vector<std::int32_t>& disc_order, std::vector<char>& scratch);

// Appends body k of (from_bodies, from_discs) with its discs: every stored field, no
// force yet, disc positions derived from the body (as a migrated body arrives).
void append_body(BodyStore& bodies, DiscStore& discs, const BodyStore& from_bodies, const DiscStore& from_discs,
                 std::size_t k);

}  // namespace geospar::core
