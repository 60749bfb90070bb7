// The geometry of a geosynthetic anchorage test (the paper's §3, Fig. 4/9): a rigid box
// of foundation soil, a trench cut in it, the sheet laid along the run-out and the
// trench, and the backfill filling the trench and covering the run-out.
//
//        front wall (x = 0)                                     back wall (x = W)
//   y = s + H  ┌──────────────── cover (backfill) ────────────────────────┐
//   y = s      │ head ══════ run-out L ═════╗  trench  ┌──────────────────│
//              │                            ║ B wide   │                  │
//   y = s − D  │      foundation            ╚══════════┘                  │
//   y = 0      └──────────────────────────────────────────────────────────┘
//
// The head is at the front wall, the run-out on the foundation's surface y = s; an
// L-shaped anchorage goes down the trench's near face (x = L) to its bottom, a V-shaped one
// down and up the faces of a V trench (top width B, depth D). Behind the trench (or
// beyond the run-out's end) the box extends by back_length; below the trench bottom (or
// below the run-out) the foundation is base_depth deep.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/bodies/polygon.hpp"
#include "core/storage/vec2.hpp"

namespace geospar::core {

enum class AnchorageShape { runout, l_shaped, v_shaped };

// "runout", "L", "V" and back; the parse throws std::invalid_argument for another word.
AnchorageShape anchorage_shape(const std::string& keyword);
std::string anchorage_keyword(AnchorageShape shape);

struct AnchorageGeometry {
  AnchorageShape shape = AnchorageShape::l_shaped;
  double runout_length = 1.0;  // L, m
  double trench_depth = 0.5;   // D, m (not used by a run-out)
  double trench_width = 0.3;   // B, m (not used by a run-out)
  double cover_height = 0.3;   // H, m
  double back_length = 0.2;    // m of soil behind the trench or the run-out's end
  double base_depth = 0.2;     // m of foundation below the trench bottom or the run-out

  bool has_trench() const { return shape != AnchorageShape::runout; }
  // The foundation's surface s (the run-out level), the box length W, the cover's top.
  double surface() const { return base_depth + (has_trench() ? trench_depth : 0.0); }
  double box_length() const { return runout_length + (has_trench() ? trench_width : 0.0) + back_length; }
  double cover_top() const { return surface() + cover_height; }
};

// "" when the dimensions make a box, else a sentence naming the first problem.
std::string geometry_problem(const AnchorageGeometry& g);

// The trench's faces from the run-out's end to the far top corner (empty for a run-out):
// L: (L, s), (L, s − D), (L + B, s − D), (L + B, s); V: (L, s), (L + B/2, s − D), (L + B, s).
std::vector<Vec2> trench_outline(const AnchorageGeometry& g);

// The box below `top`: where the foundation is deposited before its trench is dug.
Polygon box_region(const AnchorageGeometry& g, double top);

// The foundation once its trench is dug: the box below `top` (≥ s) without trench_cut.
Polygon foundation_region(const AnchorageGeometry& g, double top);

// What the excavation removes from the box below `top` (≥ s): the trench, and the
// columns over its top corners up to `top` (empty for a run-out).
Polygon trench_cut(const AnchorageGeometry& g, double top);

// `line` with every segment moved by `offset` along its left normal (−d_y, d_x): up from a
// segment running in +x, into the trench from its faces. A vertex where two moved
// segments meet is their lines' intersection.
std::vector<Vec2> offset_polyline(const std::vector<Vec2>& line, double offset);

// The trench's backfill: the trench inside its faces and above its bottom moved in by
// `clearance` (clear of the sheet laid on a face), rising vertically from its moved top
// corners to `top` (> s), where its grains are inserted. Empty for a run-out.
Polygon trench_backfill_region(const AnchorageGeometry& g, double top, double clearance);

// The cover: the box width from `clearance` above the foundation's surface s (above the
// sheet, and above the trench's backfill levelled at s) up to `top`.
Polygon cover_region(const AnchorageGeometry& g, double top, double clearance);

// The sheet's polyline: the head at the front wall, the run-out, then the trench faces
// (L: the near face down to the bottom; V: both faces), moved by `offset` to the
// backfill side (offset_polyline: the sheet lies on the foundation); its last vertex is
// moved back along its segment by `offset`, off the trench bottom or the surface.
std::vector<Vec2> sheet_path(const AnchorageGeometry& g, double offset);

// The trench's faces, held by formwork from the excavation until the backfill is in:
// L: the near and the far face (its bottom is the excavated soil's); V: both faces.
std::vector<std::pair<Vec2, Vec2>> trench_faces(const AnchorageGeometry& g);

}  // namespace geospar::core
