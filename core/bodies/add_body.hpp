// Creating a rigid body from its discs: mass, centroid and inertia of the union of
// the discs (DESIGN §2.1), and appending the body to the stores. Plane strain, per metre.
#pragma once

#include <cstdint>
#include <span>

#include "core/contact/contact_table.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::core {

struct DiscSpec {
  std::int64_t gid = 0;
  Vec2 centre = Vec2::Zero();  // world position, m
  double radius = 0.0;         // m
  int material = 0;            // row of the contact table (its density is used)
};

struct BodyMassProperties {
  double mass = 0.0;             // kg/m
  Vec2 centroid = Vec2::Zero();  // m
  double inertia = 0.0;          // kg·m²/m about the centroid
};

// Lens (intersection) of two discs of radii r1, r2 whose centres are d apart, in the
// frame with the centre of disc 1 at the origin and that of disc 2 at (d, 0). The lens
// is the segment of circle 1 cut by the chord at x = h1 = (d² + r1² − r2²)/(2d) plus the
// segment of circle 2 cut by the same chord, at signed distance h2 = d − h1 from its
// centre (h2 < 0 when the chord lies beyond the centre of the smaller disc). A segment
// of a circle of radius r whose chord is at signed distance h = r·cos α from the
// centre (half-chord c = r·sin α, α ∈ (0, π)) has
//   area A = r²·α − c·h,   first moment towards the chord (2/3)·c³,
//   polar second moment about the centre J = r⁴·α/2 − (c·h³/2 + c³·h/6).
// Summing the two segments in the frame of disc 1 gives ∫x dA = d·A2 (A2: area of
// the segment of circle 2) and ∫|x|² dA = J1 + J2 − (4/3)·d·c³ + d²·A2.
struct DiscLens {
  double area = 0.0;    // m²
  double moment = 0.0;  // ∫ x dA, m³ (∫ y dA = 0 by symmetry); centroid at x = moment / area
  double polar = 0.0;   // ∫ (x² + y²) dA about the centre of disc 1, m⁴
};

// All zero when d ≥ r1 + r2 (tangent or apart). Requires r1, r2 > 0 and d > |r1 − r2|
// (neither disc inside the other); throws std::invalid_argument otherwise.
DiscLens disc_lens(double r1, double r2, double d);

// Mass properties of the union of the discs, with mass = ρ·area:
//   union = Σ discs − Σ pairwise lenses,
// which is exact when no point lies inside three discs. Discs of one body that
// overlap must share a density (the lens is removed once, at that density); discs
// that do not overlap may differ. A disc has area π·r² and polar moment π·r⁴/2 about
// its centre; the inertia about the centroid follows from the parallel-axis theorem
// applied to every disc and every lens. A single disc returns its centre exactly as
// the centroid (m·c/m may differ from c in the last bit, which would give the disc a
// tiny offset and a needless rotation every step).
// Throws std::invalid_argument (naming the gids) when a radius is not > 0, when the
// mass is not > 0, when one disc lies inside another (d ≤ |r1 − r2|), when two
// overlapping discs have different densities, and when three discs share a region
// (then a point where two circles cross lies strictly inside the third disc: the
// boundary of a triple region has such corners unless it is a whole disc, which
// would lie inside another). Pair checks cost O(n²) and triple checks O(n³) in the
// number n of discs of the body.
BodyMassProperties mass_properties(std::span<const DiscSpec> discs, const ContactTable& table);

// Appends a body at rest with the given discs; returns its index. Discs are
// appended after the existing ones (bodies must be added before any reorder).
std::int32_t add_body(BodyStore& bodies, DiscStore& discs, std::int64_t gid, std::span<const DiscSpec> specs,
                      const ContactTable& table);

}  // namespace geospar::core
