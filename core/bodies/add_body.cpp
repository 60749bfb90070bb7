// Mass properties of a rigid set of discs and appending it to the stores.
#include "core/bodies/add_body.hpp"

#include <numbers>
#include <stdexcept>

namespace geospar::core {

BodyMassProperties mass_properties(std::span<const DiscSpec> discs, const ContactTable& table) {
  BodyMassProperties p;
  for (const DiscSpec& d : discs) {
    const double m = table.density(d.material) * std::numbers::pi * d.radius * d.radius;
    p.mass += m;
    p.centroid += m * d.centre;
  }
  if (!(p.mass > 0.0)) throw std::invalid_argument("a body needs at least one disc of positive mass");
  // A single disc is its own centroid exactly (m·c/m may differ from c in the last bit,
  // which would give the disc a tiny offset and a needless rotation each step).
  p.centroid = discs.size() == 1 ? discs.front().centre : Vec2(p.centroid / p.mass);
  for (const DiscSpec& d : discs) {
    const double m = table.density(d.material) * std::numbers::pi * d.radius * d.radius;
    p.inertia += 0.5 * m * d.radius * d.radius + m * (d.centre - p.centroid).squaredNorm();
  }
  return p;
}

std::int32_t add_body(BodyStore& bodies, DiscStore& discs, std::int64_t gid, std::span<const DiscSpec> specs,
                      const ContactTable& table) {
  const BodyMassProperties p = mass_properties(specs, table);
  const std::size_t k = bodies.size();
  bodies.resize(k + 1);
  bodies.gid[k] = gid;
  bodies.x[k] = p.centroid;
  bodies.mass[k] = p.mass;
  bodies.inertia[k] = p.inertia;
  bodies.disc_begin[k] = static_cast<std::int32_t>(discs.size());
  bodies.disc_count[k] = static_cast<std::int32_t>(specs.size());
  for (const DiscSpec& d : specs) {
    if (!(d.radius > 0.0)) throw std::invalid_argument("disc radius must be > 0");
    const std::size_t i = discs.size();
    discs.resize(i + 1);
    discs.gid[i] = d.gid;
    discs.body[i] = static_cast<std::int32_t>(k);
    discs.offset[i] = d.centre - p.centroid;
    discs.radius[i] = d.radius;
    discs.material[i] = d.material;
    discs.x[i] = d.centre;
  }
  return static_cast<std::int32_t>(k);
}

}  // namespace geospar::core
