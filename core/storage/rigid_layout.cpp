// Reordering bodies together with their discs.
#include "core/storage/rigid_layout.hpp"

namespace geospar::core {

void reorder_bodies(BodyStore& bodies, DiscStore& discs, std::span<const std::int32_t> order,
                    std::vector<std::int32_t>& disc_order, std::vector<char>& scratch) {
  bodies.permute(order, scratch);
  disc_order.clear();
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const std::int32_t first = bodies.disc_begin[k];
    bodies.disc_begin[k] = static_cast<std::int32_t>(disc_order.size());
    for (std::int32_t d = first; d < first + bodies.disc_count[k]; ++d) disc_order.push_back(d);
  }
  discs.permute(disc_order, scratch);
  for (std::size_t k = 0; k < bodies.size(); ++k)
    for (std::int32_t d = bodies.disc_begin[k]; d < bodies.disc_begin[k] + bodies.disc_count[k]; ++d)
      discs.body[static_cast<std::size_t>(d)] = static_cast<std::int32_t>(k);
}

void keep_bodies(BodyStore& bodies, DiscStore& discs, const std::vector<char>& keep, std::vector<std::int32_t>& order,
                 std::vector<std::int32_t>& disc_order, std::vector<char>& scratch) {
  const std::size_t n = bodies.size();
  order.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) order.push_back(static_cast<std::int32_t>(k));
  const std::size_t kept = order.size();
  for (std::size_t k = 0; k < n; ++k)
    if (!keep[k]) order.push_back(static_cast<std::int32_t>(k));
  reorder_bodies(bodies, discs, order, disc_order, scratch);
  const auto kept_discs = kept < n ? static_cast<std::size_t>(bodies.disc_begin[kept]) : discs.size();
  bodies.resize(kept);
  discs.resize(kept_discs);
}

void append_body(BodyStore& bodies, DiscStore& discs, const BodyStore& from_bodies, const DiscStore& from_discs,
                 std::size_t k) {
  const std::size_t b = bodies.size();
  bodies.resize(b + 1);
  bodies.gid[b] = from_bodies.gid[k];
  bodies.x[b] = from_bodies.x[k];
  bodies.theta[b] = from_bodies.theta[k];
  bodies.v[b] = from_bodies.v[k];
  bodies.omega[b] = from_bodies.omega[k];
  bodies.mass[b] = from_bodies.mass[k];
  bodies.inertia[b] = from_bodies.inertia[k];
  bodies.force[b] = Vec2::Zero();
  bodies.torque[b] = 0.0;
  bodies.disc_count[b] = from_bodies.disc_count[k];
  const std::size_t first = discs.size();
  bodies.disc_begin[b] = static_cast<std::int32_t>(first);
  const auto from_first = static_cast<std::size_t>(from_bodies.disc_begin[k]);
  discs.resize(first + static_cast<std::size_t>(from_bodies.disc_count[k]));
  for (std::size_t d = first; d < discs.size(); ++d) {
    const std::size_t f = from_first + (d - first);
    discs.gid[d] = from_discs.gid[f];
    discs.body[d] = static_cast<std::int32_t>(b);
    discs.offset[d] = from_discs.offset[f];
    discs.radius[d] = from_discs.radius[f];
    discs.material[d] = from_discs.material[f];
  }
  place_body_discs(bodies, discs, b);
}

}  // namespace geospar::core
