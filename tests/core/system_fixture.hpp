// Small helpers for core tests: a SystemState with one disc material and one wall
// material, and one-call creation of single-disc bodies and walls. A test builds the
// set-up here, then runs it on core::serial_engine (serial_domain.hpp).
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include "core/bodies/add_body.hpp"
#include "core/system/serial_domain.hpp"
#include "core/system/system_state.hpp"

namespace geospar::test {

using core::Vec2;

struct Materials {
  int grain = 0;
  int wall = 1;
};

// kn, ks, friction coefficient, viscous damping γn, γt.
inline Materials add_materials(core::SystemState& s, double density, const core::ContactParams& grain_grain,
                               const core::ContactParams& grain_wall) {
  Materials m;
  m.grain = s.table.add_material("grain", density);
  m.wall = s.table.add_material("wall", 0.0);
  s.table.set_pair(m.grain, m.grain, grain_grain);
  s.table.set_pair(m.grain, m.wall, grain_wall);
  return m;
}

inline std::int32_t add_disc(core::SystemState& s, std::int64_t gid, const Vec2& x, double r, int material,
                             const Vec2& v = Vec2::Zero(), double omega = 0.0) {
  const core::DiscSpec spec{gid, x, r, material};
  const std::int32_t k = core::add_body(s.bodies, s.discs, gid, std::span(&spec, 1), s.table);
  s.bodies.v[static_cast<std::size_t>(k)] = v;
  s.bodies.omega[static_cast<std::size_t>(k)] = omega;
  return k;
}

inline void add_line_wall(core::SystemState& s, std::int64_t gid, const Vec2& point, const Vec2& normal, int material) {
  core::Wall w;
  w.gid = gid;
  w.name = "wall" + std::to_string(gid);
  w.shape = core::WallShape::line;
  w.a = point;
  w.normal = normal.normalized();
  w.material = material;
  s.walls.push_back(w);
}

// The servo tests' packing: 12 rows of 10 discs (radii 8–9.5 mm) in a box 0.2 m wide of
// four line walls, bottom, left, right and top (1 cm above the packing); bottom and top
// spread their force over the box width. kn = 10⁷ Pa, friction 0.3, no gravity, α = 0.5.
inline void add_servo_box(core::SystemState& s) {
  const double kn = 1.0e7;
  const core::ContactParams law{kn, 0.5 * kn, 0.3, 0.0, 0.0};
  const Materials m = add_materials(s, 2650.0, law, law);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double width = 0.2;
  int gid = 1;
  for (int iy = 0; iy < 12; ++iy)
    for (int ix = 0; ix < 10; ++ix)
      add_disc(s, gid++, Vec2(0.01 + 0.02 * ix, 0.01 + 0.021 * iy), 0.008 + 0.0015 * u(rng), m.grain);
  add_line_wall(s, 1000, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  add_line_wall(s, 1001, Vec2(0.0, 0.0), Vec2(1.0, 0.0), m.wall);
  add_line_wall(s, 1002, Vec2(width, 0.0), Vec2(-1.0, 0.0), m.wall);
  add_line_wall(s, 1003, Vec2(0.0, 0.26), Vec2(0.0, -1.0), m.wall);
  s.walls.front().length = width;
  s.walls.back().length = width;
  s.params.gravity = Vec2::Zero();
  s.params.local_damping = 0.5;
  s.params.skin = 0.002;
}

// Index of the body with this gid (storage is reordered by the system).
inline std::size_t body_index(const core::SystemState& s, std::int64_t gid) {
  for (std::size_t k = 0; k < s.bodies.size(); ++k)
    if (s.bodies.gid[k] == gid) return k;
  throw std::runtime_error("no body with gid " + std::to_string(gid));
}

}  // namespace geospar::test
