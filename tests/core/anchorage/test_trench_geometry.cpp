// The anchorage geometry (core/anchorage/trench_geometry.hpp): regions that tile the box,
// a sheet path at the stated distance from the soil, formwork on the trench's faces.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/anchorage/trench_geometry.hpp"
#include "core/bodies/polygon.hpp"

using namespace geospar::core;

namespace {

AnchorageGeometry geometry(AnchorageShape shape) {
  AnchorageGeometry g;
  g.shape = shape;
  g.runout_length = 1.0;
  g.trench_depth = 0.5;
  g.trench_width = 0.3;
  g.cover_height = 0.3;
  g.back_length = 0.2;
  g.base_depth = 0.2;
  return g;
}

double trench_area(const AnchorageGeometry& g) {
  switch (g.shape) {
    case AnchorageShape::runout:
      return 0.0;
    case AnchorageShape::l_shaped:
      return g.trench_depth * g.trench_width;
    case AnchorageShape::v_shaped:
      return 0.5 * g.trench_depth * g.trench_width;
  }
  return 0.0;
}

}  // namespace

TEST_CASE("the foundation, the trench's backfill and the cover tile the box below the cover's top", "[anchorage]") {
  for (const AnchorageShape shape : {AnchorageShape::runout, AnchorageShape::l_shaped, AnchorageShape::v_shaped}) {
    const AnchorageGeometry g = geometry(shape);
    INFO(anchorage_keyword(shape));
    REQUIRE(geometry_problem(g).empty());
    const double s = g.surface(), W = g.box_length(), top = g.cover_top();
    CHECK(W == Approx(g.has_trench() ? 1.5 : 1.2));
    const Polygon foundation = foundation_region(g, s);
    const Polygon trench = trench_backfill_region(g, s + 0.1, 0.0);  // its columns rise 0.1 m above s
    const Polygon cover = cover_region(g, top, 0.0);
    REQUIRE(polygon_problem(foundation).empty());
    REQUIRE(polygon_problem(cover).empty());
    CHECK(polygon_area(foundation) == Approx(W * s - trench_area(g)));
    CHECK(polygon_area(cover) == Approx(W * g.cover_height));
    if (g.has_trench()) {
      REQUIRE(polygon_problem(trench).empty());
      CHECK(polygon_area(trench) == Approx(trench_area(g) + 0.1 * g.trench_width));
      CHECK(polygon_contains(trench, {g.runout_length + 0.5 * g.trench_width, s - 0.25 * g.trench_depth}));
    } else {
      CHECK(trench.vertices.empty());
    }
    CHECK(polygon_area(foundation) + trench_area(g) + polygon_area(cover) == Approx(W * top));
    // Deposited above s, the foundation keeps out of the trench's columns.
    const Polygon tall = foundation_region(g, s + 0.1);
    REQUIRE(polygon_problem(tall).empty());
    const double columns = g.has_trench() ? 0.1 * g.trench_width : 0.0;
    CHECK(polygon_area(tall) == Approx(polygon_area(foundation) + 0.1 * W - columns));
    if (g.has_trench()) CHECK_FALSE(polygon_contains(tall, {g.runout_length + 0.5 * g.trench_width, s + 0.05}));
    // The excavation: the box deposited, the trench and its columns cut out, the foundation left.
    const Polygon box = box_region(g, s + 0.1);
    CHECK(polygon_area(box) == Approx(W * (s + 0.1)));
    if (!g.has_trench()) {
      CHECK(trench_cut(g, s + 0.1).vertices.empty());
      continue;
    }
    const Polygon cut = trench_cut(g, s + 0.1);
    REQUIRE(polygon_problem(cut).empty());
    CHECK(polygon_area(cut) == Approx(trench_area(g) + columns));
    CHECK(polygon_area(tall) + polygon_area(cut) == Approx(polygon_area(box)));
    const Vec2 inside(g.runout_length + 0.5 * g.trench_width, s - 0.25 * g.trench_depth);
    CHECK(polygon_contains(cut, inside));
    CHECK_FALSE(polygon_contains(tall, inside));
    CHECK(polygon_problem(trench_cut(g, s)).empty());  // cut at the surface: the trench alone
    CHECK(polygon_area(trench_cut(g, s)) == Approx(trench_area(g)));
  }
}

TEST_CASE("the clearance moves the trench's backfill and the cover off the soil by that distance", "[anchorage]") {
  const AnchorageGeometry g = geometry(AnchorageShape::l_shaped);
  const double c = 0.004, s = g.surface();
  // The trench loses c on its three faces; above s its columns rise B − 2c wide.
  const double B = g.trench_width, D = g.trench_depth, W = g.box_length();
  const Polygon trench = trench_backfill_region(g, s + 0.1, c);
  REQUIRE(polygon_problem(trench).empty());
  CHECK(polygon_area(trench) == Approx((B - 2.0 * c) * (D - c + 0.1)).epsilon(1e-12));
  const Polygon cover = cover_region(g, g.cover_top(), c);
  CHECK(polygon_area(cover) == Approx(W * (g.cover_height - c)).epsilon(1e-12));
}

TEST_CASE("the sheet follows the run-out and the trench's faces at the offset", "[anchorage]") {
  const double o = 0.002;
  SECTION("run-out: one segment from the front wall, o above the surface") {
    const AnchorageGeometry g = geometry(AnchorageShape::runout);
    const auto path = sheet_path(g, o);
    REQUIRE(path.size() == 2);
    CHECK(path[0].x() == 0.0);
    CHECK(path[0].y() == Approx(g.surface() + o));
    CHECK(path[1].x() == Approx(g.runout_length));
  }
  SECTION("L: along the near face, o inside the trench, ending o above its bottom") {
    const AnchorageGeometry g = geometry(AnchorageShape::l_shaped);
    const auto path = sheet_path(g, o);
    REQUIRE(path.size() == 3);
    CHECK(path[1].x() == Approx(g.runout_length + o));
    CHECK(path[1].y() == Approx(g.surface() + o));
    CHECK(path[2].x() == Approx(g.runout_length + o));
    CHECK(path[2].y() == Approx(g.surface() - g.trench_depth + o));
  }
  SECTION("V: every vertex at distance o from both faces it joins") {
    const AnchorageGeometry g = geometry(AnchorageShape::v_shaped);
    const auto path = sheet_path(g, o);
    REQUIRE(path.size() == 4);
    const auto outline = trench_outline(g);
    const Vec2 apex = outline[1];
    // The apex vertex lies on the trench's axis, o / sin(half opening) above the apex.
    const double half_opening = std::atan2(0.5 * g.trench_width, g.trench_depth);
    CHECK(path[2].x() == Approx(apex.x()));
    CHECK(path[2].y() - apex.y() == Approx(o / std::sin(half_opening)));
    // Every moved segment lies at distance o from the face it follows.
    const std::vector<Vec2> faces = {{0.0, g.surface()}, outline[0], outline[1], outline[2]};
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const Vec2 d = (faces[k + 1] - faces[k]).normalized();
      const Vec2 mid = 0.5 * (path[k] + path[k + 1]);
      const Vec2 r = mid - faces[k];
      CHECK(std::abs(d.x() * r.y() - d.y() * r.x()) == Approx(o));
    }
  }
}

TEST_CASE("formwork holds the trench's sloping or vertical faces, not an L's bottom", "[anchorage]") {
  const AnchorageGeometry l = geometry(AnchorageShape::l_shaped);
  const auto l_faces = trench_faces(l);
  REQUIRE(l_faces.size() == 2);  // near face, far face
  for (const auto& [a, b] : l_faces) CHECK(a.x() == b.x());
  CHECK(l_faces[0].first.x() == Approx(l.runout_length));
  CHECK(l_faces[1].first.x() == Approx(l.runout_length + l.trench_width));
  const AnchorageGeometry v = geometry(AnchorageShape::v_shaped);
  const auto v_faces = trench_faces(v);
  REQUIRE(v_faces.size() == 2);
  CHECK(v_faces[0].second.y() == Approx(v.surface() - v.trench_depth));  // meeting at the apex
  CHECK(v_faces[1].first == v_faces[0].second);
  CHECK(trench_faces(geometry(AnchorageShape::runout)).empty());
}

TEST_CASE("shapes and dimensions are checked", "[anchorage]") {
  CHECK(anchorage_shape("V") == AnchorageShape::v_shaped);
  CHECK_THROWS_AS(anchorage_shape("U"), std::invalid_argument);
  AnchorageGeometry g = geometry(AnchorageShape::l_shaped);
  g.trench_depth = 0.0;
  CHECK_FALSE(geometry_problem(g).empty());
  g.shape = AnchorageShape::runout;  // a run-out has no trench to check
  CHECK(geometry_problem(g).empty());
}
