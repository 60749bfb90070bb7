// 2D vector type and the planar cross products used throughout the physics.
#pragma once

#include <Eigen/Core>

namespace geospar::core {

using Vec2 = Eigen::Vector2d;

// z-component of a × b.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// ω ẑ × r: velocity of a point at arm r on a body spinning at ω.
inline Vec2 cross(double omega, const Vec2& r) { return {-omega * r.y(), omega * r.x()}; }

}  // namespace geospar::core
