// Wall geometry and motion: closest point, servo control, advance.
#include "core/walls/wall_store.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace geospar::core {

Wall line_wall(std::int64_t gid, std::string name, const Vec2& point, const Vec2& normal, int material) {
  Wall w;
  w.gid = gid;
  w.name = std::move(name);
  w.shape = WallShape::line;
  w.a = point;
  w.normal = normal.normalized();
  w.material = material;
  return w;
}

Wall segment_wall(std::int64_t gid, std::string name, const Vec2& a, const Vec2& b, int material) {
  Wall w;
  w.gid = gid;
  w.name = std::move(name);
  w.shape = WallShape::segment;
  w.a = a;
  w.b = b;
  const Vec2 d = (b - a).normalized();
  w.normal = Vec2(-d.y(), d.x());
  w.length = (b - a).norm();
  w.material = material;
  return w;
}

Vec2 closest_point(const Wall& wall, const Vec2& p) {
  if (wall.shape == WallShape::line) return p - (p - wall.a).dot(wall.normal) * wall.normal;
  const Vec2 ab = wall.b - wall.a;
  const double t = std::clamp((p - wall.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return wall.a + t * ab;
}

WallContactGeometry wall_contact_geometry(const Wall& wall, const Vec2& x, double r) {
  if (wall.shape == WallShape::line) return {wall.normal, r - (x - wall.a).dot(wall.normal)};
  const Vec2 d = x - closest_point(wall, x);
  const double dist = d.norm();
  return {dist > 0.0 ? Vec2(d / dist) : wall.normal, r - dist};
}

void update_servo_velocity(Wall& wall, double dt) {
  ServoParams& servo = wall.servo;
  const double error = servo.target_stress - wall.normal_stress();  // > 0: push harder
  const double max_step = servo.max_speed * dt;
  double step = error > 0.0 ? max_step : 0.0;  // no contact: advance towards the discs
  if (wall.stiffness > 0.0) {
    const double sum = servo.error_sum + error;
    const double wanted = (servo.gain * error + servo.integral_gain * sum) * wall.length / wall.stiffness;
    step = std::clamp(wanted, -max_step, max_step);
    if (step == wanted) servo.error_sum = sum;  // no wind-up while the speed is capped
  }
  wall.velocity = (step / dt) * wall.normal;
}

void update_spanned_lengths(WallStore& walls) {
  auto anchor = [&](const Wall& of, std::int64_t gid) -> const Vec2& {
    for (const Wall& w : walls)
      if (w.gid == gid) return w.a;
    throw std::invalid_argument("wall '" + of.name + "': its length spans wall gid " + std::to_string(gid) +
                                ", which does not exist");
  };
  for (Wall& w : walls) {
    if (w.length_from < 0) continue;
    const Vec2 tangent(-w.normal.y(), w.normal.x());
    w.length = std::abs((anchor(w, w.length_to) - anchor(w, w.length_from)).dot(tangent));
  }
}

double advance_wall(Wall& wall, double dt) {
  const Vec2 dx = wall.velocity * dt;
  wall.a += dx;
  wall.b += dx;
  return dx.norm();
}

}  // namespace geospar::core
