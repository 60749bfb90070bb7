// Rigid bodies of several discs: mass, centroid and inertia of the union of the discs
// (pairwise lenses removed, as add_body documents) against hand sums, a closed-form
// lens and a numerical integration; and a free spinning body that keeps its momentum
// and angular momentum with its discs following rigidly.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

constexpr double density = 2000.0;

core::SystemState system_with_grain() {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  test::add_materials(s, density, law, law);
  return s;
}

// Two discs (radii r and 0.9 r) whose centres are `distance` apart along x.
std::array<core::DiscSpec, 2> pair_of_discs(double r, double distance) {
  return {core::DiscSpec{1, Vec2(0.3, 0.2), r, 0}, core::DiscSpec{2, Vec2(0.3 + distance, 0.2), 0.9 * r, 0}};
}

// Mass properties of the union of the discs (uniform density) by the midpoint rule
// over `columns` vertical strips of its bounding box: in each strip the union of the
// discs' chords is an exact union of intervals [a, b], integrated in closed form
// (∫dy = b − a, ∫y dy = (b² − a²)/2, ∫y² dy = (b³ − a³)/3). Coordinates relative to
// the first centre. Independent of the lens formulas; the error of the x-rule is
// about h^1.5 near the ends of the discs (h = strip width).
core::BodyMassProperties integrate_union(std::span<const core::DiscSpec> discs, int columns) {
  const Vec2 origin = discs.front().centre;
  double x_lo = discs.front().centre.x() - discs.front().radius;
  double x_hi = discs.front().centre.x() + discs.front().radius;
  for (const core::DiscSpec& d : discs) {
    x_lo = std::min(x_lo, d.centre.x() - d.radius);
    x_hi = std::max(x_hi, d.centre.x() + d.radius);
  }
  x_lo -= origin.x();
  x_hi -= origin.x();
  const double h = (x_hi - x_lo) / columns;
  double area = 0.0;
  Vec2 first = Vec2::Zero();
  double polar = 0.0;  // about the first centre
  std::vector<std::array<double, 2>> chords;
  for (int i = 0; i < columns; ++i) {
    const double x = x_lo + (i + 0.5) * h;
    chords.clear();
    for (const core::DiscSpec& d : discs) {
      const Vec2 c = d.centre - origin;
      const double u = x - c.x();
      if (std::abs(u) < d.radius) {
        const double half = std::sqrt(d.radius * d.radius - u * u);
        chords.push_back({c.y() - half, c.y() + half});
      }
    }
    std::sort(chords.begin(), chords.end());
    for (std::size_t k = 0; k < chords.size();) {
      const double a = chords[k][0];
      double b = chords[k][1];
      for (++k; k < chords.size() && chords[k][0] <= b; ++k) b = std::max(b, chords[k][1]);
      area += (b - a) * h;
      first += Vec2(x * (b - a), 0.5 * (b * b - a * a)) * h;
      polar += (x * x * (b - a) + (b * b * b - a * a * a) / 3.0) * h;
    }
  }
  const Vec2 g = first / area;
  return {density * area, origin + g, density * (polar - area * g.squaredNorm())};
}

}  // namespace

TEST_CASE("a two-disc body of tangent discs has the parallel-axis mass properties", "[bodies]") {
  const core::SystemState s = system_with_grain();
  const double r = 0.01;
  const double distance = 1.9 * r;
  const auto discs = pair_of_discs(r, distance);
  const auto p = core::mass_properties(discs, s.table);
  const double m1 = density * std::numbers::pi * r * r;
  const double m2 = density * std::numbers::pi * 0.81 * r * r;
  const double x1 = 0.3;
  const double x2 = 0.3 + distance;
  const double xc = (m1 * x1 + m2 * x2) / (m1 + m2);
  const double inertia =
      0.5 * m1 * r * r + 0.5 * m2 * 0.81 * r * r + m1 * (x1 - xc) * (x1 - xc) + m2 * (x2 - xc) * (x2 - xc);
  CHECK(p.mass == Approx(m1 + m2).epsilon(1e-14));
  CHECK(p.centroid.x() == Approx(xc).epsilon(1e-14));
  CHECK(p.centroid.y() == Approx(0.2).epsilon(1e-14));
  CHECK(p.inertia == Approx(inertia).epsilon(1e-12));
}

TEST_CASE("two equal discs at d = r·√2 lose the lens r²·(π/2 − 1)", "[bodies]") {
  const core::SystemState s = system_with_grain();
  const double r = 0.01;
  const double d = r * std::sqrt(2.0);
  // The chord is the common diameter of the quarter circles: h = c = r/√2, α = π/4.
  CHECK(core::disc_lens(r, r, d).area == Approx(r * r * (std::numbers::pi / 2.0 - 1.0)).epsilon(1e-13));
  const Vec2 c1(0.3, 0.2);
  const Vec2 axis(0.6, 0.8);
  const std::array<core::DiscSpec, 2> discs{core::DiscSpec{1, c1, r, 0}, core::DiscSpec{2, c1 + d * axis, r, 0}};
  const auto p = core::mass_properties(discs, s.table);
  CHECK(p.mass == Approx(density * r * r * (1.5 * std::numbers::pi + 1.0)).epsilon(1e-13));
  CHECK((p.centroid - (c1 + 0.5 * d * axis)).norm() < 1e-15);
}

// Tolerance: with 400 000 strips the rule is within 4e-9 (relative) of these unions
// and its error falls 8-fold for 4 times as many strips (h^1.5); 1e-7 leaves a
// margin and is far below the lens itself (6 % to 65 % of the mass here).
TEST_CASE("overlapping bodies match a numerical integration of the union", "[bodies]") {
  core::SystemState s = system_with_grain();
  const double r = 0.01;
  const Vec2 c1(0.3, 0.2);
  const Vec2 axis(std::cos(0.6), std::sin(0.6));
  struct Case {
    double ratio;     // r2 / r1
    double distance;  // centre distance / r1
  };
  // 0.9 at d = 0.3·r: h2 = d − (d² + r1² − r2²)/(2d) < 0, the chord lies beyond the small centre.
  for (const Case c :
       {Case{1.0, 1.5}, Case{1.0, 1.0}, Case{1.0, 0.4}, Case{0.9, 1.5}, Case{0.9, 0.8}, Case{0.9, 0.3}}) {
    CAPTURE(c.ratio, c.distance);
    const std::array<core::DiscSpec, 2> discs{core::DiscSpec{1, c1, r, 0},
                                              core::DiscSpec{2, c1 + c.distance * r * axis, c.ratio * r, 0}};
    const auto p = core::mass_properties(discs, s.table);
    const auto q = integrate_union(discs, 400000);
    CHECK(p.mass == Approx(q.mass).epsilon(1e-7));
    CHECK((p.centroid - q.centroid).norm() < 1e-7 * r);
    CHECK(p.inertia == Approx(q.inertia).epsilon(1e-7));
    const double d = c.distance * r;
    const double r2 = c.ratio * r;
    const double h2 = d - (d * d + r * r - r2 * r2) / (2.0 * d);
    if (c.ratio == 0.9 && c.distance == 0.3) CHECK(h2 < 0.0);
  }
}

TEST_CASE("a thin lens stays positive and close to its asymptote", "[bodies]") {
  // Overlap δ ≪ r: sagittas c²/(2·r1) + c²/(2·r2) = δ and each segment ≈ (4/3)·c·sagitta,
  // so the lens ≈ (4/3)·c·δ with c² = 2·δ·r1·r2/(r1 + r2), to relative O(δ/r). Radii and
  // distances are exact binary numbers, so δ is exact. The closed form r²·α − c·h loses
  // about 1e-16·r/δ (relative) to cancellation: 1e-3 at δ ≈ 1e-13·r, still ≥ 0.
  const double r1 = 0.5;
  const double r2 = 0.25;
  for (const auto& [delta, tolerance] : {std::pair{0x1.0p-20, 1e-5}, std::pair{0x1.0p-43, 1e-2}}) {
    const double c = std::sqrt(2.0 * delta * r1 * r2 / (r1 + r2));
    CHECK(core::disc_lens(r1, r2, r1 + r2 - delta).area == Approx(4.0 / 3.0 * c * delta).epsilon(tolerance));
  }
}

TEST_CASE("three pairwise overlapping discs with no common point match the integration", "[bodies]") {
  const core::SystemState s = system_with_grain();
  const double r = 0.01;
  // Equilateral triangle of side 1.85·r: the circumradius 1.068·r exceeds r.
  const double side = 1.85 * r;
  const Vec2 c1(0.3, 0.2);
  const std::array<core::DiscSpec, 3> discs{core::DiscSpec{1, c1, r, 0}, core::DiscSpec{2, c1 + Vec2(side, 0.0), r, 0},
                                            core::DiscSpec{3, c1 + side * Vec2(0.5, std::sqrt(0.75)), r, 0}};
  const auto p = core::mass_properties(discs, s.table);
  const auto q = integrate_union(discs, 400000);
  CHECK(p.mass == Approx(q.mass).epsilon(1e-7));
  CHECK((p.centroid - q.centroid).norm() < 1e-7 * r);
  CHECK(p.inertia == Approx(q.inertia).epsilon(1e-7));
}

TEST_CASE("mass_properties refuses nested discs, mixed densities in a lens and triple regions", "[bodies]") {
  core::SystemState s = system_with_grain();
  const int heavy = s.table.add_material("heavy", 3000.0);
  const double r = 0.01;
  SECTION("a disc inside another") {
    const auto discs = pair_of_discs(r, 0.05 * r);  // d ≤ r − 0.9·r
    CHECK_THROWS_WITH(core::mass_properties(discs, s.table), Catch::Contains("disc 2 lies inside disc 1"));
    const std::array<core::DiscSpec, 2> same{core::DiscSpec{1, Vec2(0.3, 0.2), r, 0},
                                             core::DiscSpec{2, Vec2(0.3, 0.2), r, 0}};
    CHECK_THROWS_AS(core::mass_properties(same, s.table), std::invalid_argument);
  }
  SECTION("overlapping discs of different densities") {
    auto discs = pair_of_discs(r, 1.5 * r);
    discs[1].material = heavy;
    CHECK_THROWS_WITH(core::mass_properties(discs, s.table), Catch::Contains("disc 1") && Catch::Contains("disc 2"));
    discs = pair_of_discs(r, 1.9 * r);  // tangent: no lens, densities may differ
    discs[1].material = heavy;
    CHECK(core::mass_properties(discs, s.table).mass ==
          Approx(std::numbers::pi * r * r * (density + 0.81 * 3000.0)).epsilon(1e-14));
  }
  SECTION("three discs sharing a region") {
    const double side = 1.5 * r;  // circumradius 0.87·r < r
    const Vec2 c1(0.3, 0.2);
    const std::array<core::DiscSpec, 3> discs{core::DiscSpec{1, c1, r, 0},
                                              core::DiscSpec{2, c1 + Vec2(side, 0.0), r, 0},
                                              core::DiscSpec{3, c1 + side * Vec2(0.5, std::sqrt(0.75)), r, 0}};
    CHECK_THROWS_WITH(core::mass_properties(discs, s.table), Catch::Contains("share a region"));
  }
}

TEST_CASE("a free spinning two-disc body keeps its momenta and its shape", "[bodies]") {
  core::SystemState s = system_with_grain();
  const double r = 0.01;
  const auto discs = pair_of_discs(r, 1.9 * r);
  core::add_body(s.bodies, s.discs, 1, discs, s.table);
  s.bodies.v[0] = Vec2(0.05, -0.02);
  s.bodies.omega[0] = 12.0;
  s.params.gravity = Vec2::Zero();
  s.params.skin = 0.002;
  s.params.dt = 1e-5;
  core::Engine e = core::serial_engine(std::move(s));
  const core::SystemState& st = e.state();
  const Vec2 x0 = st.bodies.x[0];
  for (int k = 0; k < 20000; ++k) e.step();
  CHECK(st.bodies.v[0] == Vec2(0.05, -0.02));
  CHECK(st.bodies.omega[0] == 12.0);
  CHECK((st.bodies.x[0] - (x0 + 0.2 * Vec2(0.05, -0.02))).norm() < 1e-12);
  CHECK((st.discs.x[1] - st.discs.x[0]).norm() == Approx(1.9 * r).epsilon(1e-12));
  CHECK(st.bodies.theta[0] == Approx(12.0 * 0.2).epsilon(1e-12));
  CHECK(e.diagnostics().disc_contacts == 0);  // discs of one body never touch each other
}
