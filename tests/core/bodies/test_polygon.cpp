// Polygon geometry against hand values on a square, a triangle and a U-shaped trench
// (non-convex), in both orientations, and the checks of polygon_problem.
#include <algorithm>
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "core/bodies/polygon.hpp"

using namespace geospar;
using core::Polygon;
using core::Vec2;

namespace {

Polygon reversed(Polygon p) {
  std::reverse(p.vertices.begin(), p.vertices.end());
  return p;
}

// [0, 2] × [0, 2], counter-clockwise.
Polygon square() { return {{Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2)}}; }

// Right triangle with legs 4 (x) and 3 (y): hypotenuse 3x + 4y = 12.
Polygon triangle() { return {{Vec2(0, 0), Vec2(4, 0), Vec2(0, 3)}}; }

// [0, 6] × [0, 4] with the trench [2, 4] × [1, 4] cut from the top.
Polygon trench() {
  return {{Vec2(0, 0), Vec2(6, 0), Vec2(6, 4), Vec2(4, 4), Vec2(4, 1), Vec2(2, 1), Vec2(2, 4), Vec2(0, 4)}};
}

}  // namespace

TEST_CASE("a square: area, inclusion, distance, area below and bounds", "[polygon]") {
  for (const Polygon& p : {square(), reversed(square())}) {
    CHECK(core::polygon_area(p) == 4.0);
    CHECK(core::polygon_contains(p, Vec2(1.0, 1.0)));
    CHECK(core::polygon_contains(p, Vec2(0.1, 1.9)));
    CHECK_FALSE(core::polygon_contains(p, Vec2(3.0, 1.0)));
    CHECK_FALSE(core::polygon_contains(p, Vec2(2.0, 1.0)));  // on an edge
    CHECK_FALSE(core::polygon_contains(p, Vec2(0.0, 0.0)));  // a vertex
    CHECK(core::distance_to_boundary(p, Vec2(1.0, 0.5)) == 0.5);
    CHECK(core::distance_to_boundary(p, Vec2(3.0, 1.0)) == 1.0);
    CHECK(core::distance_to_boundary(p, Vec2(3.0, 3.0)) == Approx(std::sqrt(2.0)).epsilon(1e-15));
    CHECK(core::polygon_area_below(p, 0.5) == 1.0);
    CHECK(core::polygon_area_below(p, -1.0) == 0.0);
    CHECK(core::polygon_area_below(p, 5.0) == 4.0);
    Vec2 lo;
    Vec2 hi;
    core::polygon_bounds(p, lo, hi);
    CHECK(lo == Vec2(0.0, 0.0));
    CHECK(hi == Vec2(2.0, 2.0));
  }
}

TEST_CASE("a triangle: area, inclusion, distance and area below", "[polygon]") {
  for (const Polygon& p : {triangle(), reversed(triangle())}) {
    CHECK(core::polygon_area(p) == 6.0);
    CHECK(core::polygon_contains(p, Vec2(1.0, 1.0)));
    CHECK_FALSE(core::polygon_contains(p, Vec2(2.0, 2.0)));  // beyond the hypotenuse
    // (1, 1) is 1 from both legs and |3 + 4 − 12|/5 = 1 from the hypotenuse.
    CHECK(core::distance_to_boundary(p, Vec2(1.0, 1.0)) == Approx(1.0).epsilon(1e-15));
    CHECK(core::distance_to_boundary(p, Vec2(2.0, 2.0)) == Approx(0.4).epsilon(1e-15));
    // Width 4·(1 − y/3): ∫₀^c = 4c − 2c²/3.
    CHECK(core::polygon_area_below(p, 1.5) == Approx(4.5).epsilon(1e-15));
    CHECK(core::polygon_area_below(p, 3.0) == Approx(6.0).epsilon(1e-15));
  }
}

TEST_CASE("a U-shaped trench: inclusion, distance and area below of a non-convex polygon", "[polygon]") {
  for (const Polygon& p : {trench(), reversed(trench())}) {
    CHECK(core::polygon_area(p) == 18.0);
    CHECK(core::polygon_contains(p, Vec2(1.0, 2.0)));
    CHECK(core::polygon_contains(p, Vec2(5.0, 3.0)));
    CHECK(core::polygon_contains(p, Vec2(3.0, 0.5)));        // under the trench
    CHECK(core::polygon_contains(p, Vec2(1.0, 1.0)));        // the ray runs along the trench floor
    CHECK_FALSE(core::polygon_contains(p, Vec2(3.0, 2.0)));  // in the trench
    CHECK_FALSE(core::polygon_contains(p, Vec2(3.0, 1.0)));  // on the trench floor
    CHECK(core::distance_to_boundary(p, Vec2(3.0, 2.0)) == 1.0);
    CHECK(core::distance_to_boundary(p, Vec2(0.5, 3.0)) == 0.5);
    CHECK(core::distance_to_boundary(p, Vec2(3.0, 0.25)) == 0.25);
    CHECK(core::distance_to_boundary(p, Vec2(1.5, 3.5)) == 0.5);
    CHECK(core::polygon_area_below(p, 0.5) == 3.0);
    CHECK(core::polygon_area_below(p, 1.0) == 6.0);
    CHECK(core::polygon_area_below(p, 2.5) == 12.0);  // two arms of width 2 above y = 1
    CHECK(core::polygon_area_below(p, 4.0) == 18.0);
    Vec2 lo;
    Vec2 hi;
    core::polygon_bounds(p, lo, hi);
    CHECK(lo == Vec2(0.0, 0.0));
    CHECK(hi == Vec2(6.0, 4.0));
  }
}

TEST_CASE("polygon_problem accepts simple polygons and names what is wrong", "[polygon]") {
  CHECK(core::polygon_problem(square()) == "");
  CHECK(core::polygon_problem(reversed(trench())) == "");
  CHECK(core::polygon_problem(triangle()) == "");
  CHECK_THAT(core::polygon_problem({{Vec2(0, 0), Vec2(1, 0)}}), Catch::Contains("at least 3 vertices"));
  CHECK_THAT(core::polygon_problem({{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(1, 0)}}),
             Catch::Contains("vertices 1 and 3"));
  CHECK_THAT(core::polygon_problem({{Vec2(0, 0), Vec2(1, 0), Vec2(2, 1e-13)}}), Catch::Contains("zero area"));
  CHECK_THAT(core::polygon_problem({{Vec2(0, 0), Vec2(1, 1), Vec2(2, 2)}}), Catch::Contains("not simple"));
  // Bow-tie: edge 0–1 crosses edge 2–3 at (1, 1).
  CHECK_THAT(core::polygon_problem({{Vec2(0, 0), Vec2(2, 2), Vec2(2, 0), Vec2(0, 2)}}),
             Catch::Contains("edges 0–1 and 2–3"));
  // A spike folding back along its own edge: vertex 2 lies on edge 0–1.
  CHECK_THAT(core::polygon_problem({{Vec2(0, 0), Vec2(3, 0), Vec2(1, 0), Vec2(1, 2)}}), Catch::Contains("not simple"));
  // Two edges touching at a point that is a vertex of only one of them.
  CHECK_THAT(core::polygon_problem({{Vec2(0, 0), Vec2(4, 0), Vec2(4, 2), Vec2(2, 0), Vec2(0, 2)}}),
             Catch::Contains("not simple"));
}
