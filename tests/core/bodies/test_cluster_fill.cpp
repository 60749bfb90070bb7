// Random sequential insertion of two-disc clusters (Chareyre & Villard's soil): size
// classes, disc shapes, no overlaps, inside the region and band, gids, determinism,
// reported solid area and the porosity helpers.
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "core/bodies/add_body.hpp"
#include "core/bodies/cluster_fill.hpp"

using namespace geospar;
using core::Polygon;
using core::Vec2;

namespace {

constexpr double density = 2600.0;

struct Sample {
  core::ContactTable table;
  core::BodyStore bodies;
  core::DiscStore discs;
  Sample() { table.add_material("grain", density); }
};

Polygon box(double width, double height) {
  return {{Vec2(0, 0), Vec2(width, 0), Vec2(width, height), Vec2(0, height)}};
}

// [0, 0.6] × [0, 0.4] m with the trench [0.2, 0.4] × [0.1, 0.4] cut from the top.
Polygon trench() {
  return {{Vec2(0, 0), Vec2(0.6, 0), Vec2(0.6, 0.4), Vec2(0.4, 0.4), Vec2(0.4, 0.1), Vec2(0.2, 0.1), Vec2(0.2, 0.4),
           Vec2(0, 0.4)}};
}

core::ClusterFill soil(const Polygon& region, std::int64_t count) {
  core::ClusterFill f;
  f.region = region;
  f.mix.radius = 0.003;
  f.count = count;
  f.seed = 42;
  return f;
}

// Distance from p to the rectangle [lo, hi] (0 inside).
double distance_to_box(const Vec2& p, const Vec2& lo, const Vec2& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

// No two discs of different bodies overlap (tangency allowed), by brute force.
bool no_overlaps(const core::DiscStore& d) {
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      if (d.body[i] == d.body[j]) continue;
      const double reach = d.radius[i] + d.radius[j];
      if ((d.x[i] - d.x[j]).squaredNorm() < reach * reach) return false;
    }
  return true;
}

bool inside(const Polygon& region, const core::DiscStore& d) {
  for (std::size_t i = 0; i < d.size(); ++i)
    if (!core::polygon_contains(region, d.x[i]) || core::distance_to_boundary(region, d.x[i]) < d.radius[i])
      return false;
  return true;
}

}  // namespace

TEST_CASE("the size class rule keeps one large cluster in five in every prefix", "[cluster_fill]") {
  std::int64_t large = 0;
  for (std::int64_t k = 0; k < 1000; ++k) {
    large += core::cluster_is_large(k, 4.0) ? 1 : 0;
    REQUIRE(large == (k + 1) / 5);
    REQUIRE(core::large_cluster_count(0, k + 1, 4.0) == large);
  }
  CHECK(core::large_cluster_count(7, 13, 4.0) == 4 - 1);  // k = 9, 14, 19 of 7 … 19
  CHECK(core::cluster_is_large(0, 0.0));                  // no small clusters: all large
  CHECK(core::large_cluster_count(3, 10, 0.0) == 10);
}

TEST_CASE("a box is filled with tangent clusters of the paper's shape", "[cluster_fill]") {
  Sample s;
  const Polygon region = box(0.3, 0.3);
  const core::ClusterFill f = soil(region, 200);
  const auto result = core::cluster_fill(f, 100, s.table, s.bodies, s.discs);
  REQUIRE(result.placed == 200);
  CHECK(result.large == 40);
  REQUIRE(s.bodies.size() == 200);
  REQUIRE(s.discs.size() == 400);
  std::int64_t large = 0;
  double body_area = 0.0;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    CAPTURE(k);
    CHECK(s.bodies.gid[k] == 100 + 2 * static_cast<std::int64_t>(k));
    CHECK(s.bodies.disc_count[k] == 2);
    const auto a = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    CHECK(s.discs.gid[a] == s.bodies.gid[k]);
    CHECK(s.discs.gid[a + 1] == s.bodies.gid[k] + 1);
    const double r1 = s.discs.radius[a];
    const double r2 = s.discs.radius[a + 1];
    const bool is_large = core::cluster_is_large(static_cast<std::int64_t>(k), 4.0);
    large += is_large ? 1 : 0;
    CHECK(large == (static_cast<std::int64_t>(k) + 1) / 5);  // exact in every prefix
    CHECK(r1 == Approx(is_large ? 0.006 : 0.003).epsilon(1e-15));
    CHECK(r2 == Approx(0.9 * r1).epsilon(1e-15));
    CHECK(std::abs((s.discs.x[a + 1] - s.discs.x[a]).norm() - (r1 + r2)) < 1e-12 * (r1 + r2));
    body_area += s.bodies.mass[k] / density;
  }
  CHECK(result.solid_area == Approx(body_area).epsilon(1e-12));
  CHECK(no_overlaps(s.discs));
  CHECK(inside(region, s.discs));
  for (std::size_t i = 0; i < s.discs.size(); ++i) {  // the box itself, without polygon code
    const Vec2& c = s.discs.x[i];
    const double r = s.discs.radius[i];
    CHECK((c.x() >= r && c.y() >= r && c.x() + r <= 0.3 && c.y() + r <= 0.3));
  }
}

TEST_CASE("overlap and spread change the clusters' shape and sizes as documented", "[cluster_fill]") {
  Sample s;
  core::ClusterFill f = soil(box(0.3, 0.3), 150);
  f.mix.overlap = 0.2;
  f.mix.spread = 0.25;
  f.scale = 0.8;
  const auto result = core::cluster_fill(f, 1, s.table, s.bodies, s.discs);
  REQUIRE(result.placed == 150);
  double body_area = 0.0;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    const auto a = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    const double r1 = s.discs.radius[a];
    const double r2 = s.discs.radius[a + 1];
    const double nominal = 0.8 * 0.003 * (core::cluster_is_large(static_cast<std::int64_t>(k), 4.0) ? 2.0 : 1.0);
    CHECK(r1 >= 0.75 * nominal * (1 - 1e-15));
    CHECK(r1 <= 1.25 * nominal * (1 + 1e-15));
    CHECK(r2 == Approx(0.9 * r1).epsilon(1e-15));
    CHECK(std::abs((s.discs.x[a + 1] - s.discs.x[a]).norm() - 0.8 * (r1 + r2)) < 1e-12 * (r1 + r2));
    body_area += s.bodies.mass[k] / density;
  }
  CHECK(result.solid_area == Approx(body_area).epsilon(1e-12));
  CHECK(no_overlaps(s.discs));
}

TEST_CASE("a U-shaped trench is filled inside its walls only", "[cluster_fill]") {
  Sample s;
  const Polygon region = trench();
  const auto result = core::cluster_fill(soil(region, 600), 1, s.table, s.bodies, s.discs);
  REQUIRE(result.placed == 600);
  CHECK(no_overlaps(s.discs));
  CHECK(inside(region, s.discs));
  bool clear = true;  // every disc stays out of the trench and in the outer box
  for (std::size_t i = 0; i < s.discs.size(); ++i) {
    const Vec2& c = s.discs.x[i];
    const double r = s.discs.radius[i];
    clear = clear && distance_to_box(c, Vec2(0.2, 0.1), Vec2(0.4, 0.5)) >= r && c.x() >= r && c.y() >= r &&
            c.x() + r <= 0.6 && c.y() + r <= 0.4;
  }
  CHECK(clear);
}

TEST_CASE("clusters inserted into a band stay in it and avoid the discs already there", "[cluster_fill]") {
  Sample s;
  // An obstacle: one disc crossing the band.
  const core::DiscSpec big{1, Vec2(0.15, 0.12), 0.03, 0};
  core::add_body(s.bodies, s.discs, 1, std::span(&big, 1), s.table);
  core::ClusterFill f = soil(box(0.3, 0.3), 40);
  f.y_min = 0.1;
  f.y_max = 0.15;
  f.first_index = 3;
  const auto result = core::cluster_fill(f, 10, s.table, s.bodies, s.discs);
  REQUIRE(result.placed == 40);
  CHECK(result.large == core::large_cluster_count(3, 40, 4.0));
  CHECK(core::cluster_is_large(4, 4.0));
  CHECK(s.discs.radius[3] == Approx(0.006).epsilon(1e-15));  // k = 4 is the second cluster
  for (std::size_t i = 1; i < s.discs.size(); ++i) {
    const double y = s.discs.x[i].y();
    CHECK((y - s.discs.radius[i] >= 0.1 && y + s.discs.radius[i] <= 0.15));
  }
  CHECK(no_overlaps(s.discs));
}

TEST_CASE("the same seed gives the same bits, another seed another sample", "[cluster_fill]") {
  core::ClusterFill f = soil(trench(), 300);
  f.mix.spread = 0.1;
  Sample a;
  Sample b;
  Sample c;
  core::cluster_fill(f, 1, a.table, a.bodies, a.discs);
  core::cluster_fill(f, 1, b.table, b.bodies, b.discs);
  f.seed = 43;
  core::cluster_fill(f, 1, c.table, c.bodies, c.discs);
  REQUIRE(a.discs.size() == b.discs.size());
  CHECK(std::memcmp(a.discs.x.data(), b.discs.x.data(), a.discs.size() * sizeof(Vec2)) == 0);
  CHECK(std::memcmp(a.discs.radius.data(), b.discs.radius.data(), a.discs.size() * sizeof(double)) == 0);
  CHECK(std::memcmp(a.bodies.inertia.data(), b.bodies.inertia.data(), a.bodies.size() * sizeof(double)) == 0);
  REQUIRE(c.discs.size() == a.discs.size());
  CHECK(c.discs.x[0] != a.discs.x[0]);
  CHECK(c.discs.radius[0] != a.discs.radius[0]);
}

TEST_CASE("scale_for_porosity reaches the target porosity", "[cluster_fill]") {
  core::ClusterFill f = soil(box(0.3, 0.3), 200);
  f.mix.overlap = 0.1;
  f.y_max = 0.2;
  f.scale = core::scale_for_porosity(f, 0.8);
  Sample s;
  const auto result = core::cluster_fill(f, 1, s.table, s.bodies, s.discs);
  REQUIRE(result.placed == 200);
  CHECK(core::band_area(f.region, f.y_min, f.y_max) == Approx(0.06).epsilon(1e-14));
  CHECK(result.solid_area / 0.06 == Approx(0.2).epsilon(1e-12));  // spread 0: exact
  // With spread the expectation is (1 + spread²/3) times the spread-free area.
  core::ClusterMix m = f.mix;
  const double exact = core::expected_solid_area(m, 0, 200);
  m.spread = 0.3;
  CHECK(core::expected_solid_area(m, 0, 200) == Approx(exact * 1.03).epsilon(1e-14));
  // A small cluster at ratio 0.9, tangent: π·r²·(1 + 0.81).
  CHECK(core::cluster_area(core::cluster_shape(core::ClusterMix{.radius = 0.01}, false, 1.0)) ==
        Approx(std::numbers::pi * 1e-4 * 1.81).epsilon(1e-14));
}

TEST_CASE("a full region stops the fill after max_attempts", "[cluster_fill]") {
  Sample s;
  core::ClusterFill f = soil(box(0.03, 0.03), 100);
  f.max_attempts = 500;
  const auto result = core::cluster_fill(f, 1, s.table, s.bodies, s.discs);
  CHECK(result.placed > 0);
  CHECK(result.placed < 100);
  CHECK(static_cast<std::int64_t>(s.bodies.size()) == result.placed);
  CHECK(result.attempts >= 500);
  CHECK(no_overlaps(s.discs));
}

TEST_CASE("cluster_fill refuses inputs out of range, naming the value", "[cluster_fill]") {
  Sample s;
  core::ClusterFill f = soil(box(0.3, 0.3), 10);
  const auto refused = [&](const core::ClusterFill& g, const std::string& what) {
    CHECK_THROWS_WITH(core::cluster_fill(g, 1, s.table, s.bodies, s.discs), Catch::Contains(what));
  };
  core::ClusterFill g = f;
  g.mix.disc_ratio = 1.2;
  refused(g, "disc_ratio 1.2");
  g = f;
  g.mix.overlap = 0.95;
  refused(g, "overlap 0.95");
  g = f;
  g.mix.radius = -1.0;
  refused(g, "radius -1");
  g = f;
  g.mix.spread = 1.0;
  refused(g, "spread 1");
  g = f;
  g.scale = 0.0;
  refused(g, "scale 0");
  g = f;
  g.material = 3;
  refused(g, "material 3");
  g = f;
  g.region = {{Vec2(0, 0), Vec2(2, 2), Vec2(2, 0), Vec2(0, 2)}};
  refused(g, "not simple");
  g = f;
  g.y_min = 0.5;
  g.y_max = 0.6;
  refused(g, "misses the region");
  CHECK(s.bodies.size() == 0);
}
