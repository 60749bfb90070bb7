// Where a disc touches a sheet element (DESIGN §2.6). The element is the segment
// from node q (p0) to node q + 1 (p1) thickened by the half-thickness h; the disc
// (centre x, radius r) has raw parameter u = (x − p0)·(p1 − p0)/|p1 − p0|² and the
// contact point parameter s = clamp(u, 0, 1).
//
// Joints: one contact, not two, for a disc near a node. Element q handles the disc
// when u ∈ [0, 1) (the chain's last element: [0, 1]); beyond its end (u ≥ 1) only
// when the next element does not continue past the node (its u' < 0: the disc sits
// in the wedge outside a convex bend, both elements reach it at the node); before its
// start (u < 0) when it is the chain's first element or the previous element does not
// reach the node either (its u'' < 0: a fold sharper than a right angle). On a straight chain every
// position is handled by exactly one element and the distance is continuous across a
// node: no bump. Inside a concave bend both legs handle the disc (two true contacts).
//
// Sides: within its range (0 ≤ u ≤ 1) the normal is the element's unit left normal
// times the pair's remembered side σ = ±1, and the overlap r + h − σ·d, d the signed
// distance from the element's line: a disc whose centre crosses the line is pushed
// back to its side, never through a thin sheet. Beyond an end the normal points from
// the node to the disc and the overlap is r + h − |x − node|; there the disc may pass
// round the node to either side, so its pair takes the side it is on (at_node).
#pragma once

#include <cstdint>

#include "core/sheets/sheet_store.hpp"

namespace geospar::core {

struct SheetContactGeometry {
  bool handled = false;         // this element carries the disc's contact near it (joint rule)
  Vec2 normal = Vec2::UnitY();  // unit, from the sheet to the disc
  double overlap = 0.0;         // > 0 when touching
  double s = 0.0;               // contact point parameter on the element, [0, 1]
  bool at_node = false;         // beyond an end of the element: the contact is with the node
};

// Raw parameter u of point x on element e.
double element_parameter(const SheetStore& sheets, std::size_t e, const Vec2& x);

// The geometry of a disc on element e for a pair whose side is σ (±1). The joint
// rule may read element e's neighbours: MissingSheetNode when this rank's ghost piece
// lacks one.
SheetContactGeometry sheet_contact_geometry(const SheetStore& sheets, std::size_t e, const Vec2& x, double r, int side);

// The side of the element's line the point is on: +1 left (or on it), −1 right.
int side_of(const SheetStore& sheets, std::size_t e, const Vec2& x);

}  // namespace geospar::core
