// Small helpers for core tests: a DemSystem with one disc material and one wall
// material, and one-call creation of single-disc bodies and walls.
#pragma once

#include <cmath>
#include <numbers>

#include "core/bodies/add_body.hpp"
#include "core/system/dem_system.hpp"

namespace geospar::test {

using core::Vec2;

struct Materials {
  int grain = 0;
  int wall = 1;
};

// kn, ks, friction coefficient, viscous damping γn, γt.
inline Materials add_materials(core::DemSystem& s, double density, const core::ContactParams& grain_grain,
                               const core::ContactParams& grain_wall) {
  Materials m;
  m.grain = s.table.add_material("grain", density);
  m.wall = s.table.add_material("wall", 0.0);
  s.table.set_pair(m.grain, m.grain, grain_grain);
  s.table.set_pair(m.grain, m.wall, grain_wall);
  return m;
}

inline std::int32_t add_disc(core::DemSystem& s, std::int64_t gid, const Vec2& x, double r, int material,
                             const Vec2& v = Vec2::Zero(), double omega = 0.0) {
  const core::DiscSpec spec{gid, x, r, material};
  const std::int32_t k = core::add_body(s.bodies, s.discs, gid, std::span(&spec, 1), s.table);
  s.bodies.v[static_cast<std::size_t>(k)] = v;
  s.bodies.omega[static_cast<std::size_t>(k)] = omega;
  return k;
}

inline void add_line_wall(core::DemSystem& s, std::int64_t gid, const Vec2& point, const Vec2& normal, int material) {
  core::Wall w;
  w.gid = gid;
  w.name = "wall" + std::to_string(gid);
  w.shape = core::WallShape::line;
  w.a = point;
  w.normal = normal.normalized();
  w.material = material;
  s.walls.push_back(w);
}

// Index of the body with this gid (storage is reordered by the system).
inline std::size_t body_index(const core::DemSystem& s, std::int64_t gid) {
  for (std::size_t k = 0; k < s.bodies.size(); ++k)
    if (s.bodies.gid[k] == gid) return k;
  throw std::runtime_error("no body with gid " + std::to_string(gid));
}

}  // namespace geospar::test
