// Taking discs away from rigid bodies and making the rest of each a body again.
#include "core/bodies/cut_bodies.hpp"

#include <stdexcept>

#include "core/bodies/add_body.hpp"
#include "core/storage/rigid_layout.hpp"

namespace geospar::core {

CutCount cut_bodies(BodyStore& bodies, DiscStore& discs, const std::vector<char>& drop, const ContactTable& table) {
  if (drop.size() != discs.size()) throw std::invalid_argument("cut_bodies: one drop flag per disc");
  CutCount count;
  std::vector<char> keep_body(bodies.size(), 1);
  std::vector<std::int32_t> disc_order;  // the discs kept, body by body, then the others
  std::vector<std::int32_t> dropped;
  std::vector<DiscSpec> rest;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const std::int32_t first = bodies.disc_begin[k];
    const std::int32_t last = first + bodies.disc_count[k];
    rest.clear();
    for (std::int32_t d = first; d < last; ++d) {
      const auto i = static_cast<std::size_t>(d);
      if (drop[i]) {
        dropped.push_back(d);
      } else {
        rest.push_back({discs.gid[i], discs.x[i], discs.radius[i], discs.material[i]});
        disc_order.push_back(d);
      }
    }
    if (rest.size() == static_cast<std::size_t>(bodies.disc_count[k])) continue;
    if (rest.empty()) {
      keep_body[k] = 0;
      bodies.disc_count[k] = 0;
      ++count.removed;
      continue;
    }
    ++count.cut;
    const BodyMassProperties p = mass_properties(rest, table);
    const Vec2 shift = p.centroid - bodies.x[k];
    bodies.v[k] += bodies.omega[k] * Vec2(-shift.y(), shift.x());
    bodies.x[k] = p.centroid;
    bodies.theta[k] = 0.0;
    bodies.mass[k] = p.mass;
    bodies.inertia[k] = p.inertia;
    bodies.disc_count[k] = static_cast<std::int32_t>(rest.size());
    for (std::size_t j = 0; j < rest.size(); ++j) {
      const auto i = static_cast<std::size_t>(disc_order[disc_order.size() - rest.size() + j]);
      discs.offset[i] = rest[j].centre - p.centroid;
    }
  }
  // The discs kept, contiguous per body and in their order; then the bodies kept.
  const std::size_t kept_discs = disc_order.size();
  disc_order.insert(disc_order.end(), dropped.begin(), dropped.end());
  std::vector<char> scratch;
  discs.permute(disc_order, scratch);
  discs.resize(kept_discs);
  std::int32_t next = 0;  // keep_bodies reads each body's first disc, and rewrites disc.body
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    bodies.disc_begin[k] = next;
    next += bodies.disc_count[k];
  }
  std::vector<std::int32_t> order, body_discs;
  keep_bodies(bodies, discs, keep_body, order, body_discs, scratch);
  return count;
}

}  // namespace geospar::core
