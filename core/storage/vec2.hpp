// 2D vector type and the planar cross products used throughout the physics.
#pragma once

#include <Eigen/Core>

namespace geospar::core {

using Vec2 = Eigen::Vector2d;
// The same vector without Eigen's 16-byte alignment, for a member of a record stored by
// the million: beside an 8-byte or smaller member it spares the padding (a contact's
// history is 24 bytes with it, 32 with Vec2). Arithmetic on it is Vec2's, bit for bit.
using PackedVec2 = Eigen::Matrix<double, 2, 1, Eigen::DontAlign>;

// z-component of a × b.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// ω ẑ × r: velocity of a point at arm r on a body spinning at ω.
inline Vec2 cross(double omega, const Vec2& r) { return {-omega * r.y(), omega * r.x()}; }

}  // namespace geospar::core
