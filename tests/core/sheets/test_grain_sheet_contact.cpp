// Grains on sheets (DESIGN §2.6): the contact force of a disc on an element is split
// (1 − s)·f, s·f onto its nodes with −f on the disc; a disc sliding along a straight
// chain keeps exactly one contact and a constant normal force across the nodes; a
// disc thrown hard at a sheet of zero thickness bounces back instead of passing; a disc
// that passes round a free end meets the sheet from the side it came round to.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/sheets/element_forces.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

struct Bench {
  core::SystemState s;
  int grain = 0, sheet = 0;
};

// One grain material (ρ = 2650) and one sheet material with the grain–sheet law `law`.
void add_sheet_materials(Bench& b, const core::ContactParams& law) {
  b.grain = b.s.table.add_material("grain", 2650.0);
  b.sheet = b.s.table.add_material("sheet", 0.0);
  b.s.table.set_pair(b.grain, b.grain, law);
  b.s.table.set_pair(b.grain, b.sheet, law);
}

// A sheet of fixed nodes along the polyline.
void add_fixed_sheet(Bench& b, const std::vector<Vec2>& polyline, double element_length, double thickness) {
  core::SheetSpec spec;
  spec.name = "sheet";
  spec.material = b.sheet;
  spec.stiffness = 1.0e6;
  spec.areal_mass = 0.5;
  spec.thickness = thickness;
  spec.element_length = element_length;
  core::add_sheet(b.s.sheets, polyline, spec, 0, 0);
  for (auto& m : b.s.sheets.motion) m = core::NodeMotion::fixed;
}

int touching_pairs(const core::SystemState& s) {
  int n = 0;
  for (const std::uint8_t t : s.sheet_pairs().touching) n += t;
  return n;
}

}  // namespace

TEST_CASE("a disc pressed on an element loads its nodes with (1 − s)·f and s·f", "[sheets][contact]") {
  for (const double at : {0.0, 0.2, 0.5, 0.9}) {
    Bench b;
    const double kn = 2.0e6;
    add_sheet_materials(b, core::ContactParams{kn, 0.5 * kn, 0.5, 0.0, 0.0});
    const double h = 0.001, r = 0.01, overlap = 1.0e-4;
    add_fixed_sheet(b, {Vec2(0.0, 0.0), Vec2(1.0, 0.0)}, 1.0, 2.0 * h);
    test::add_disc(b.s, 1, Vec2(at, r + h - overlap), r, b.grain);
    b.s.params.gravity = Vec2::Zero();
    b.s.params.skin = 0.2 * r;
    b.s.params.dt = 1e-6;
    core::Engine e = core::serial_engine(std::move(b.s));
    const core::SystemState& s = e.state();
    INFO("s = " << at);
    REQUIRE(touching_pairs(s) == 1);
    const Vec2 f = s.sheet_pairs().force[0];
    CHECK(f.x() == Approx(0.0).margin(1e-12));
    CHECK(f.y() == Approx(kn * overlap).epsilon(1e-9));
    CHECK(s.sheet_pairs().torque[0] == Approx(0.0).margin(1e-15));
    CHECK(s.sheets.contact_force[0].y() == Approx(-(1.0 - at) * f.y()).epsilon(1e-12).margin(1e-15));
    CHECK(s.sheets.contact_force[1].y() == Approx(-at * f.y()).epsilon(1e-12).margin(1e-15));
    CHECK((s.sheets.contact_force[0] + s.sheets.contact_force[1] + f).norm() < 1e-12 * f.norm());
  }
}

TEST_CASE("a disc sliding along a straight sheet keeps one contact and a steady normal force", "[sheets][contact]") {
  Bench b;
  const double kn = 1.0e6;
  add_sheet_materials(b, core::ContactParams{kn, 0.5 * kn, 0.0, 0.0, 0.0});  // frictionless
  const double r = 0.02, h = 0.0005, g = 9.81;
  add_fixed_sheet(b, {Vec2(0.0, 0.0), Vec2(0.9, 0.0)}, 0.1, 2.0 * h);  // 10 nodes
  REQUIRE(b.s.sheets.nodes() == 10);
  const double mass = 2650.0 * std::numbers::pi * r * r;
  const double weight = mass * g;
  test::add_disc(b.s, 1, Vec2(0.05, r + h - weight / kn), r, b.grain, Vec2(0.5, 0.0));
  b.s.params.gravity = Vec2(0.0, -g);
  b.s.params.skin = 0.2 * r;
  b.s.params.dt = 0.05 * std::sqrt(mass / kn);
  core::Engine e = core::serial_engine(std::move(b.s));
  const core::SystemState& s = e.state();
  const std::size_t k = test::body_index(s, 1);
  double largest_deviation = 0.0;
  int steps = 0, nodes_crossed = 0;
  double x_before = s.bodies.x[k].x();
  while (s.bodies.x[k].x() < 0.85) {
    e.step();
    ++steps;
    REQUIRE(touching_pairs(s) == 1);
    const auto& pairs = s.sheet_pairs();
    for (std::size_t p = 0; p < pairs.size(); ++p)
      if (pairs.touching[p])
        largest_deviation = std::max(largest_deviation, std::abs(pairs.force[p].y() / weight - 1.0));
    const double x = s.bodies.x[k].x();
    nodes_crossed += std::floor(x / 0.1) != std::floor(x_before / 0.1);
    x_before = x;
  }
  INFO(steps << " steps, largest normal-force deviation " << largest_deviation);
  CHECK(nodes_crossed == 8);
  CHECK(largest_deviation < 0.01);
  CHECK(s.bodies.v[k].x() == Approx(0.5).epsilon(1e-9));  // frictionless: no drag at the joints
}

TEST_CASE("a disc thrown at a sheet of zero thickness does not pass through it", "[sheets][contact]") {
  for (const double x0 : {0.03, 0.0}) {  // inside an element, and exactly at a node
    Bench b;
    const double kn = 1.0e6;
    add_sheet_materials(b, core::ContactParams{kn, 0.5 * kn, 0.0, 0.0, 0.0});
    const double r = 0.01;
    add_fixed_sheet(b, {Vec2(-0.5, 0.0), Vec2(0.5, 0.0)}, 0.1, 0.0);
    const double mass = 2650.0 * std::numbers::pi * r * r;
    // The peak overlap of an elastic impact is v0·sqrt(m/kn): 1.5·r, so the centre
    // crosses the sheet's line by half a radius before the contact throws it back.
    const double v0 = 1.5 * r / std::sqrt(mass / kn);
    test::add_disc(b.s, 1, Vec2(x0, 2.0 * r), r, b.grain, Vec2(0.0, -v0));
    b.s.params.gravity = Vec2::Zero();
    b.s.params.skin = 0.5 * r;
    b.s.params.dt = 0.02 * std::sqrt(mass / kn);
    core::Engine e = core::serial_engine(std::move(b.s));
    const core::SystemState& s = e.state();
    const std::size_t k = test::body_index(s, 1);
    double lowest = 1.0;
    for (int step = 0; step < 400; ++step) {
      e.step();
      lowest = std::min(lowest, s.bodies.x[k].y());
    }
    INFO("x0 = " << x0 << ": lowest centre " << lowest << " m");
    CHECK(lowest < 0.0);                                   // the centre did cross the line…
    CHECK(s.bodies.x[k].y() > 2.0 * r);                    // …and the disc went back up
    CHECK(s.bodies.v[k].y() == Approx(v0).epsilon(1e-3));  // elastic rebound
  }
}

TEST_CASE("a disc that passes round a sheet's free end meets it from the side it came round to", "[sheets][contact]") {
  // A contact so soft that it does not deflect the disc: its centre runs straight from
  // above the end's extension (touching the end node, u > 1), across that extension
  // beyond the end, and into the element's range below its line, touching all the way.
  // Below the line its overlap is r + h − |d| (pushed down, away from the sheet), not
  // r + h + |d| (pushed up through it) as if it had crossed the sheet.
  Bench b;
  const double kn = 0.01;  // N/m per m: the forces are negligible beside the disc's inertia
  add_sheet_materials(b, core::ContactParams{kn, 0.5 * kn, 0.0, 0.0, 0.0});
  const double r = 0.01, h = 0.0005, L = 0.1;
  add_fixed_sheet(b, {Vec2(0.0, 0.0), Vec2(L, 0.0)}, L, 2.0 * h);  // one element, both ends free of others
  const Vec2 from(L + 0.5 * r, 0.4 * r), to(L - 0.3 * r, -0.5 * r);
  const double duration = 0.1;
  test::add_disc(b.s, 1, from, r, b.grain, (to - from) / duration);
  b.s.params.gravity = Vec2::Zero();
  b.s.params.skin = 0.2 * r;
  b.s.params.dt = 1.0e-4;
  core::Engine e = core::serial_engine(std::move(b.s));
  const core::SystemState& s = e.state();
  const std::size_t k = test::body_index(s, 1);
  bool crossed_beyond_end = false;
  for (int step = 0; step < 1000; ++step) {
    e.step();
    REQUIRE(touching_pairs(s) == 1);  // in contact all the way
    const Vec2 x = s.bodies.x[k];
    crossed_beyond_end = crossed_beyond_end || (x.y() < 0.0 && x.x() > L);
  }
  const Vec2 x = s.bodies.x[k];
  REQUIRE((x - to).norm() < 1e-3 * r);  // undeflected
  REQUIRE(crossed_beyond_end);          // it went round the end, not through the element
  const Vec2 f = s.sheet_pairs().force[0];
  CHECK(f.y() == Approx(-kn * (r + h + x.y())).epsilon(0.01));  // down: overlap r + h − |d| (a step before)
  CHECK(f.x() == Approx(0.0).margin(1e-12));
}

TEST_CASE("a sheet's interface sums its contacts' normal forces and counts those that slide", "[sheets][contact]") {
  Bench b;
  const double kn = 1.0e6, tan_delta = 0.5;
  add_sheet_materials(b, core::ContactParams{kn, 0.5 * kn, tan_delta, 0.0, 0.0});
  const double r = 0.01, h = 0.0005, g = 9.81;
  add_fixed_sheet(b, {Vec2(0.0, 0.0), Vec2(1.0, 0.0)}, 0.1, 2.0 * h);
  const double mass = 2650.0 * std::numbers::pi * r * r;
  const double weight = mass * g;
  // Two discs resting on the sheet under their weight: one still, one thrown along it.
  test::add_disc(b.s, 1, Vec2(0.2, r + h - weight / kn), r, b.grain);
  test::add_disc(b.s, 2, Vec2(0.6, r + h - weight / kn), r, b.grain, Vec2(0.3, 0.0));
  b.s.params.gravity = Vec2(0.0, -g);
  b.s.params.skin = 0.2 * r;
  b.s.params.dt = 0.05 * std::sqrt(mass / kn);
  core::Engine e = core::serial_engine(std::move(b.s));
  const core::SystemState& s = e.state();
  for (int k = 0; k < 200; ++k) e.step();  // the thrown disc's shear spring reaches tan δ·Fn in a few steps
  const core::Diagnostics d = e.diagnostics();
  REQUIRE(d.interfaces.size() == 1);
  const auto& pairs = s.sheet_pairs();
  double normal = 0.0;
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (pairs.touching[p]) normal += pairs.force[p].dot(pairs.geometry[p].normal);
  CHECK(d.sheet_contacts == 2);
  CHECK(d.interfaces[0].normal_force == Approx(normal).epsilon(1e-14));
  CHECK(d.interfaces[0].normal_force == Approx(2.0 * weight).epsilon(0.01));  // at rest vertically: Fn = m·g each
  CHECK(d.interfaces[0].sliding_fraction == 0.5);                             // the thrown one slides, the other sticks
  CHECK(s.bodies.v[test::body_index(s, 2)].x() < 0.3);                        // friction slows it ...
  CHECK(s.bodies.v[test::body_index(s, 2)].x() > 0.0);                        // ... not yet to rest
}
