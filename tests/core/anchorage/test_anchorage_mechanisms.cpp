// The mechanisms read from a hand-built L-shaped sheet (core/anchorage/anchorage_mechanisms.hpp):
// contacts of known force on each face of the run-out and on the leg, one on the lip node
// (the bend's, counted in neither) and one shared between it and the run-out, tensions either side
// of the lip, the front wall on a cover disc and on a foundation disc; and the readouts and
// restated estimate against their formulas.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/anchorage/anchorage_mechanisms.hpp"

using namespace geospar::core;

namespace {

// An L: the run-out from the head (0, 1) to the lip (1, 1) in four elements, the leg down
// to (1, 0.5) in two; node 4 is the lip.
struct HandBuiltL {
  SheetStore sheets;
  SheetPairs pairs;
  DiscStore discs;
  WallPairs walls;
  MechanismSites sites;

  HandBuiltL() {
    sites.path = {{0.0, 1.0}, {1.0, 1.0}, {1.0, 0.5}};
    sites.cover_base = 1.0;
    sites.front_wall = 0;
    SheetSpec spec;
    spec.name = "sheet";
    spec.stiffness = 1e6;
    spec.areal_mass = 0.5;
    spec.element_length = 0.25;
    add_sheet(sheets, sites.path, spec, 1, 100);
    sheets.tension[3] = 3000.0;  // ends at the lip node: T_in
    sheets.tension[4] = 1500.0;  // starts at it, down the leg: T_out
    // (element, normal from the sheet to the disc, force on the disc, touching, s: the
    // share s goes to the element's second node)
    add(1, {0.0, 1.0}, {-100.0, 500.0}, true);         // upper face: R = 100, N = 500
    add(2, {0.0, -1.0}, {-80.0, -400.0}, true);        // lower face: R = 80, N = 400
    add(0, {0.0, 1.0}, {-1e4, 1e4}, false);            // not touching: nothing
    add(4, {1.0, 0.0}, {300.0, 60.0}, true, 1.0);      // leg, backfill side (ê = −y), on node 5: R = 60, N = 300
    add(5, {-1.0, 0.0}, {-200.0, 40.0}, true);         // leg, foundation side: R = 40, N = 200
    add(3, {-0.6, 0.8}, {5000.0, 5000.0}, true, 1.0);  // on the lip node: the bend's
    add(3, {0.0, 1.0}, {-40.0, 200.0}, true, 0.5);     // half on node 3 (R = 20, N = 100), half on the lip
    discs.x = {{0.05, 1.2}, {0.05, 0.8}, {0.05, 1.3}};
    wall(0, 0, {250.0, 0.0});  // the front wall on a cover disc
    wall(1, 0, {999.0, 0.0});  // on a foundation disc: not the cover's
    wall(2, 1, {777.0, 0.0});  // another wall
  }
  void add(std::int32_t element, Vec2 normal, Vec2 force, bool touching, double s = 0.0) {
    pairs.disc.push_back(0);
    pairs.element.push_back(element);
    pairs.touching.push_back(touching ? 1 : 0);
    pairs.force.push_back(force);
    SheetContactGeometry g;
    g.normal = normal;
    g.s = s;
    pairs.geometry.push_back(g);
  }
  void wall(std::int32_t disc, std::int32_t wall_index, Vec2 force) {
    walls.disc.push_back(disc);
    walls.wall.push_back(wall_index);
    walls.touching.push_back(1);
    walls.force.push_back(force);
  }
};

}  // namespace

TEST_CASE("an element belongs to the segment of the laid path nearest its midpoint", "[anchorage]") {
  HandBuiltL l;
  for (std::size_t e = 0; e < 4; ++e) CHECK(sheet_part(l.sheets, e, l.sites.path) == 0);
  CHECK(sheet_part(l.sheets, 4, l.sites.path) == 1);
  CHECK(sheet_part(l.sheets, 5, l.sites.path) == 1);
  // Drawn round the lip, an element on the run-out's line counts as the run-out's.
  l.sheets.x[5] = {0.75, 1.0};
  CHECK(sheet_part(l.sheets, 4, l.sites.path) == 0);
}

TEST_CASE("the mechanisms of a hand-built L: face shears, lip tensions, leg forces, front wall", "[anchorage]") {
  HandBuiltL l;
  const Mechanisms m = combined_mechanisms(
      mechanism_sums(l.sheets, l.pairs, l.discs, l.walls, l.sites, lip_node_gid(l.sheets, l.sites)));
  CHECK(lip_node_gid(l.sheets, l.sites) == 104.0);
  CHECK(m.upper_resistance == Approx(120.0));
  CHECK(m.upper_normal == Approx(600.0));
  CHECK(m.lower_resistance == Approx(80.0));
  CHECK(m.lower_normal == Approx(400.0));
  CHECK(m.near_leg_resistance == Approx(100.0));
  CHECK(m.near_leg_normal == Approx(500.0));
  CHECK(m.far_leg_normal == 0.0);
  CHECK(m.lip_tension_runout == 3000.0);
  CHECK(m.lip_tension_trench == 1500.0);
  CHECK(m.front_wall_on_cover == Approx(250.0));
  CHECK(mechanisms_from_values(mechanism_values(m)).front_wall_on_cover == m.front_wall_on_cover);

  // A rank not owning the chain reads no lip (combined by max), but its pairs count.
  l.sheets.chains[0].owned = false;
  CHECK(lip_node_gid(l.sheets, l.sites) == -std::numeric_limits<double>::infinity());
  const MechanismSums ghost = mechanism_sums(l.sheets, l.pairs, l.discs, l.walls, l.sites, 104.0);
  CHECK(ghost.lip[0] == -std::numeric_limits<double>::infinity());
  CHECK(ghost.exact[MechanismSums::upper_resistance].value() == Approx(120.0));
}

TEST_CASE("a face's resistance and normal force are along and across its segment, not its element", "[anchorage]") {
  HandBuiltL l;
  // A grain on a waving stretch of the run-out's upper face (contact normal tilted 37°):
  // its horizontal push against the pull is the face's resistance, and nothing of its
  // normal force is across the face.
  l.add(2, {0.6, 0.8}, {-50.0, 0.0}, true);
  const Mechanisms m = combined_mechanisms(
      mechanism_sums(l.sheets, l.pairs, l.discs, l.walls, l.sites, lip_node_gid(l.sheets, l.sites)));
  CHECK(m.upper_resistance == Approx(170.0));
  CHECK(m.upper_normal == Approx(600.0));
}

TEST_CASE("the readouts: K = N/(2ℓσv), μ = ΣR/ΣN, the components' sum and the restated estimate", "[anchorage]") {
  HandBuiltL l;
  const Mechanisms m = combined_mechanisms(
      mechanism_sums(l.sheets, l.pairs, l.discs, l.walls, l.sites, lip_node_gid(l.sheets, l.sites)));
  AnchorageGeometry g;  // L = 1, D = 0.5, H = 0.3
  g.shape = AnchorageShape::l_shaped;
  const SoilStresses soil{16.0e3, 0.0, std::numbers::pi / 6.0};  // K0 = 0.5
  const double tan_delta = 0.6;
  const MechanismReadouts r = read_mechanisms(m, g, soil, tan_delta, 0.0);
  const double sigma_mid = 16.0e3 * (0.3 + 0.25);  // 8.8 kPa
  CHECK(r.face_estimate == Approx(16.0e3 * 0.3 * 1.0 * 0.6));
  CHECK(r.lip_ratio == Approx(2.0));
  CHECK(r.lip_gain_estimate == Approx(std::exp(0.5 * std::numbers::pi * 0.6)));
  CHECK(r.leg_pressure[0] == Approx(500.0 / (2.0 * 0.5 * sigma_mid)));
  CHECK(r.assumed_leg_pressure == Approx(0.5));
  CHECK(r.mobilised_friction == Approx(300.0 / 1500.0));
  CHECK(r.components_sum == Approx(200.0 + 2.0 * 100.0));
  // Restated: the run-out under its assumed overburden at μ; the leg's 2·K·σv·D·μ is its N·μ.
  CHECK(r.restated.runout == Approx(2.0 * 16.0e3 * 0.3 * 1.0 * 0.2));
  CHECK(r.restated.legs == Approx(500.0 * 0.2));
  CHECK(r.restated.total == Approx(r.restated.runout + r.restated.legs));

  g.shape = AnchorageShape::runout;  // no trench: no lip, no legs
  const MechanismReadouts runout = read_mechanisms(m, g, soil, tan_delta, 0.0);
  CHECK(runout.lip_ratio == 0.0);
  CHECK(runout.components_sum == Approx(200.0));
}
