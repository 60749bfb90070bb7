// Rigid walls: infinite lines (one-sided, contact on the side the normal points to)
// and finite segments (two-sided), each with its own material row in the contact
// table, moving kinematically or servo-controlled to a target normal stress.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/storage/vec2.hpp"

namespace geospar::core {

enum class WallShape : std::uint8_t { line, segment };
enum class WallMotion : std::uint8_t { fixed, kinematic, servo };

// Servo (DESIGN §2.5, after Yade's TriaxialStressController): each step the wall
// moves along its normal by (gain·e + integral_gain·Σe)·length / K, e = σ_target − σ
// the stress error, Σe its sum over the steps with contacts, K the summed normal
// stiffness of its contacts, capped at max_speed·dt; with no contact it advances at
// max_speed. The integral term (0 by default: Yade's proportional servo) removes the
// steady lag of a proportional servo behind a sample that dilates or contracts
// steadily (a biaxial test); the sum is not accumulated while the step is capped.
struct ServoParams {
  double target_stress = 0.0;  // Pa, compression positive
  double gain = 0.5;           // dimensionless, (0, 1]
  double integral_gain = 0.0;  // dimensionless, ≥ 0, small beside gain (e.g. gain/50)
  double max_speed = 0.0;      // m/s
  double error_sum = 0.0;      // Σe, Pa (state)
};

struct Wall {
  std::int64_t gid = 0;
  std::string name;
  WallShape shape = WallShape::line;
  Vec2 a = Vec2::Zero();        // line: a point on it; segment: first end
  Vec2 b = Vec2::Zero();        // segment: second end
  Vec2 normal = Vec2::UnitY();  // line: unit normal towards the discs; segment: unit left normal of b − a
  double length = 1.0;          // m over which the normal force is spread for the stress
  int material = 0;             // row of the contact table
  WallMotion motion = WallMotion::fixed;
  Vec2 velocity = Vec2::Zero();  // m/s (kinematic: prescribed; servo: set by the servo)
  ServoParams servo;
  bool formwork = false;      // removed during sample preparation (a support taken away)
  std::string removed_after;  // formwork: the sample whose preparation ends it; empty: when all are prepared
  std::string placed_after;   // non-empty: absent until that sample is prepared (a face of its excavation)
  // When ≥ 0: the gids of two walls whose distance along this wall's tangent is its
  // length, updated as they move (the side of a biaxial box spans bottom to top).
  std::int64_t length_from = -1;
  std::int64_t length_to = -1;

  // Outputs, refreshed every step.
  Vec2 force = Vec2::Zero();  // force the discs exert on the wall, N/m
  double stiffness = 0.0;     // Σ kn of its contacts, Pa
  int contacts = 0;

  // Normal stress the discs exert on the wall, Pa (compression positive).
  double normal_stress() const { return -force.dot(normal) / length; }
};

using WallStore = std::vector<Wall>;

// The two ways to make a wall; every wall (a deck's, a sample's edges, a driver's box,
// a benchmark's) is made by one of them and then given its motion, length or formwork.
// A fixed line through `point`, its normal `normal` scaled to unit length (towards the
// discs); length 1 m.
Wall line_wall(std::int64_t gid, std::string name, const Vec2& point, const Vec2& normal, int material);
// A fixed segment from `a` to `b` (distinct), its normal the unit left normal of b − a,
// its length |b − a|.
Wall segment_wall(std::int64_t gid, std::string name, const Vec2& a, const Vec2& b, int material);

// Sets the length of every wall with length_from/length_to to the distance between
// those two walls' anchor points along its tangent. Throws std::invalid_argument
// naming a wall whose length walls do not exist.
void update_spanned_lengths(WallStore& walls);

// Closest point of the wall to p (lines: the projection; segments: clamped).
Vec2 closest_point(const Wall& wall, const Vec2& p);

// Contact geometry of a disc (centre x, radius r) on a wall: unit normal from the
// wall to the disc and overlap (> 0 when touching).
struct WallContactGeometry {
  Vec2 normal;
  double overlap;
};
WallContactGeometry wall_contact_geometry(const Wall& wall, const Vec2& x, double r);

// Sets the servo wall's velocity from this step's force and stiffness (DESIGN §2.5).
void update_servo_velocity(Wall& wall, double dt);

// Moves the wall by velocity·dt; returns the displacement length.
double advance_wall(Wall& wall, double dt);

}  // namespace geospar::core
