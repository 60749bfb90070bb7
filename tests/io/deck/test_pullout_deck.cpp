// The pull-out deck's expansion (io/deck/pullout_deck.hpp): an L-shaped anchorage
// becomes the box walls, the trench formwork, the three deposited samples and the sheet
// laid along the trench, its head pulled at the angle β; a [surcharge] adds the plate that
// will hold q on the cover; the pull's end at its passed peak read from [pull]; tables the expansion makes itself are
// refused in the user's deck; a soil state ([soils.<material>]) gives the samples' porosity and the estimate's φ.
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <catch2/catch.hpp>

#include "io/deck/pullout_deck.hpp"
#include "io/deck/sample_placement.hpp"
#include "io/deck/system_deck.hpp"

using namespace geospar;

namespace {

const char* shared = R"(
[run]
[physics]
skin = 0.001
[[materials]]
name = "sand"
density = 2650.0
[[materials]]
name = "steel"
wall = true
[[materials]]
name = "geotextile"
wall = true
[[contacts]]
pair = ["sand", "sand"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 30.0
[[contacts]]
pair = ["sand", "steel"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 0.0
[[contacts]]
pair = ["sand", "geotextile"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 20.0
)";

// L = 1.0 m, H = 0.3 m, D = 0.5 m, B = 0.3 m, head pulled at 20 mm/s, 30° above the horizontal.
const char* l_shaped = R"(
kind = "pullout"
[anchorage]
shape = "L"
runout_length = 1.0
cover_height = 0.3
soil_friction_deg = 40.0
[trench]
depth = 0.5
width = 0.3
[box]
back_length = 0.2
base_depth = 0.2
wall_material = "steel"
[pull]
speed = 0.02
angle_deg = 30.0
max_displacement = 0.1
local_damping = 0.02
[sheet]
material = "geotextile"
element_length = 0.02
stiffness_kN_m = 500.0
areal_mass = 0.5
thickness = 0.002
[soil]
material = "sand"
layer_thickness = 0.1
[soil.clusters]
radius = 0.01
seed = 1
[soil.preparation]
porosity = 0.25
)";

// The deck read into a spec and expanded (what drivers/pullout.cpp does before building).
struct Expanded {
  io::Deck deck;
  io::RunSpec run;
  io::PulloutSpec pullout;
};
Expanded expand(const std::string& extra = "") {
  Expanded e{io::Deck::from_string(std::string(l_shaped) + extra + shared, "pullout.toml"), {}, {}};
  const io::DeckTable root = e.deck.root();
  io::refuse_own_tables(root);
  e.run = io::read_run_spec(root, "pullout");
  e.pullout = io::expand_pullout(root, e.run);
  io::check_run_spec(root, e.run);
  e.deck.check_all_keys_used();
  return e;
}

}  // namespace

TEST_CASE("an L-shaped pull-out deck expands into box, samples and a sheet pulled at β", "[deck][pullout]") {
  const Expanded e = expand();
  const io::PulloutSpec& spec = e.pullout;
  CHECK(spec.speed == 0.02);
  CHECK(spec.head_angle == Approx(std::numbers::pi / 6.0).epsilon(1e-15));
  REQUIRE(spec.pull_damping);
  CHECK(*spec.pull_damping == 0.02);
  const core::AnchorageGeometry& g = spec.geometry;
  CHECK(g.trench_depth == 0.5);

  // The box: floor, front and back lines around W × cover top, then the trench's formwork.
  const double W = g.box_length(), top = g.cover_top(), s = g.surface(), layer = 0.1;
  REQUIRE(e.run.walls.size() >= 5);
  const core::Wall& floor = e.run.walls[0].wall;
  CHECK(floor.name == "floor");
  CHECK(floor.a == core::Vec2(0.0, 0.0));
  CHECK(floor.normal == core::Vec2(0.0, 1.0));
  CHECK(floor.length == W);
  CHECK(e.run.walls[1].wall.name == "front");
  CHECK(e.run.walls[1].wall.normal == core::Vec2(1.0, 0.0));
  CHECK(e.run.walls[1].wall.length == top);
  CHECK(e.run.walls[2].wall.a == core::Vec2(W, 0.0));
  CHECK(e.run.walls[2].wall.normal == core::Vec2(-1.0, 0.0));
  int formwork = 0;
  for (const io::WallSpec& w : e.run.walls) {
    CHECK(w.wall.name != io::pullout_surcharge);
    if (w.wall.name.rfind("formwork.", 0) != 0) continue;
    ++formwork;
    CHECK(w.wall.formwork);
    CHECK(w.wall.shape == core::WallShape::segment);
    CHECK(w.wall.removed_after.empty());  // when every sample is prepared
    CHECK(w.wall.placed_after == io::pullout_foundation);
  }
  CHECK(formwork == 2);  // the trench's faces, from its excavation until the backfill is in
  CHECK_FALSE(spec.surcharge);

  // The samples: the user's [soil] read as each, the geometry's region, seed, layers and levels set.
  REQUIRE(e.run.samples.size() == 3);
  const io::SampleSpec& foundation = e.run.samples[0];
  const io::SampleSpec& trench = e.run.samples[1];
  const io::SampleSpec& backfill = e.run.samples[2];
  CHECK(foundation.name == io::pullout_foundation);
  CHECK(trench.name == io::pullout_trench_backfill);
  CHECK(backfill.name == io::pullout_backfill);
  CHECK(foundation.method == io::PreparationMethod::deposition);
  CHECK(foundation.fill.region.vertices == core::box_region(g, s + 5.0 * layer).vertices);
  REQUIRE(foundation.excavation);  // deposited in the whole box, then the trench dug
  CHECK(foundation.excavation->trench.vertices == core::trench_cut(g, s + 5.0 * layer).vertices);
  CHECK(foundation.excavation->region.vertices == core::foundation_region(g, s + 5.0 * layer).vertices);
  CHECK_FALSE(backfill.excavation);
  CHECK(foundation.fill_height == s + layer);
  CHECK(foundation.trim_above == s);
  CHECK(foundation.layers == static_cast<int>(std::ceil((s + layer) / layer)));
  // The trench's backfill: inside its faces (clear of the sheet by two thicknesses), up to
  // a layer above s and levelled at s; then the cover over it and the run-out.
  CHECK_FALSE(trench.excavation);
  CHECK(trench.fill.region.vertices == core::trench_backfill_region(g, s + 5.0 * layer, 0.004).vertices);
  CHECK(trench.fill_height == s + layer);
  CHECK(trench.trim_above == s);
  CHECK(trench.layers == static_cast<int>(std::ceil((g.trench_depth + layer) / layer)));
  // The sheet's lip, over the trench, rests on the trench's backfill once it is levelled;
  // the foundation's and the cover's laid sheet nodes rest on their own regions.
  REQUIRE(trench.sheet_ground);
  CHECK(trench.sheet_ground->vertices == core::trench_cut(g, s + 5.0 * layer).vertices);
  CHECK_FALSE(foundation.sheet_ground);
  CHECK_FALSE(backfill.sheet_ground);
  CHECK(backfill.fill.region.vertices == core::cover_region(g, top + 5.0 * layer, 0.004).vertices);
  CHECK(backfill.fill_height == top + layer);
  CHECK(backfill.trim_above == top);
  // The cover's fill, a layer above H = 0.3 m, is (1.1 − 0.7) / 0.1 = 4.000000000000001 layers: 4.
  CHECK((backfill.fill_height - s) / layer > 4.0);
  CHECK(backfill.layers == 4);
  CHECK(foundation.fill.seed == 1);
  CHECK(backfill.fill.seed == 2);      // the cover's own packing
  CHECK(trench.fill.seed == 3);        // and the trench's
  CHECK(foundation.porosity == 0.25);  // the user's [soil.preparation]
  CHECK(backfill.porosity == 0.25);
  CHECK(foundation.fill.mix.radius == 0.01);
  CHECK_FALSE(foundation.edge_wall_material);

  // The sheet: the user's [sheet], laid along the trench after the foundation, its head pulled.
  REQUIRE(e.run.sheets.size() == 1);
  const io::SheetLayout& sheet = e.run.sheets[0];
  CHECK(sheet.sheet.name == io::pullout_sheet);
  CHECK(sheet.sheet.stiffness == 500.0e3);
  CHECK(sheet.laid_after == std::optional<std::string>(io::pullout_foundation));
  CHECK(sheet.points == core::sheet_path(g, 0.002));
  REQUIRE(sheet.pull);
  CHECK(sheet.pull->node == 0);
  // The head (node 0) moves at speed·(−cos β, sin β): out through the front wall and up.
  CHECK(sheet.pull->velocity.x() == Approx(-0.02 * std::sqrt(3.0) / 2.0).epsilon(1e-14));
  CHECK(sheet.pull->velocity.y() == Approx(0.01).epsilon(1e-14));
  // The sheet runs along the run-out, then down the trench's near face to its bottom.
  REQUIRE(sheet.points.size() >= 3);
  CHECK(sheet.points.front().y() == Approx(sheet.points[1].y()));
  CHECK(sheet.points[1].y() - sheet.points.back().y() == Approx(0.5).margin(0.01));
}

TEST_CASE("a pull-out spec builds its walls, sheet and the foundation's first layer", "[deck][pullout]") {
  const Expanded e = expand();
  const io::Setup setup = io::build_setup(e.run);
  const core::SystemState& s = setup.state;
  // Walls: the spec's in order, gids 1, 2, …; no edge walls. The trench's formwork waits
  // for the foundation's excavation.
  REQUIRE(s.walls.size() + s.waiting_walls.size() == e.run.walls.size());
  REQUIRE(s.waiting_walls.size() == 2);
  for (std::size_t k = 0; k < e.run.walls.size(); ++k) {
    const core::Wall& w = k < s.walls.size() ? s.walls[k] : s.waiting_walls[k - s.walls.size()];
    CHECK(w.gid == static_cast<std::int64_t>(k + 1));
    CHECK(w.name == e.run.walls[k].wall.name);
    CHECK(w.placed_after == (k < s.walls.size() ? "" : io::pullout_foundation));
  }
  // The sheet waits for the foundation, its head held until the pull starts.
  REQUIRE(s.sheets.chains.size() == 1);
  CHECK_FALSE(s.sheets.chains[0].laid);
  CHECK(s.sheets.motion[0] == core::NodeMotion::fixed);
  CHECK(s.sheets.drive_velocity[0] == e.run.sheets[0].pull->velocity);
  CHECK(s.sheets.x[0] == e.run.sheets[0].points.front());
  // The foundation's first layer is placed, gids after the walls; the backfill waits.
  const io::SampleSpec& foundation = setup.samples[0];
  CHECK(foundation.gid_first == static_cast<std::int64_t>(e.run.walls.size() + 1));
  CHECK(foundation.first_layer_placed);
  CHECK_FALSE(setup.samples[1].first_layer_placed);
  CHECK(setup.samples[1].gid_first == foundation.gid_last);
  CHECK(setup.samples[2].gid_first == setup.samples[1].gid_last);
  CHECK(static_cast<std::int64_t>(s.bodies.size()) == io::layer_count(foundation, 0));
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    CHECK(s.bodies.gid[i] >= foundation.gid_first);
    CHECK(s.bodies.gid[i] < foundation.gid_last);
  }
}

TEST_CASE("a surcharge is a plate above every deposit, its servo read from [surcharge]", "[deck][pullout]") {
  const Expanded e = expand("[surcharge]\nstress_kPa = 20.0\nmax_speed = 0.01\n");
  const io::PulloutSpec& spec = e.pullout;
  REQUIRE(spec.surcharge);
  CHECK(spec.surcharge->target_stress == 20.0e3);
  CHECK(spec.surcharge->max_speed == 0.01);
  CHECK(spec.surcharge->gain == 0.3);  // the defaults
  CHECK(spec.surcharge->integral_gain == 0.0);
  int plates = 0;
  for (const io::WallSpec& w : e.run.walls) {
    if (w.wall.name != io::pullout_surcharge) continue;
    ++plates;
    // Pressing down, and above the backfill's insertion region (cover top 1.0 m + 5 layers of 0.1 m):
    // fixed until the samples are prepared (drivers/pullout.cpp lowers it onto the cover).
    CHECK(w.wall.normal.y() == -1.0);
    CHECK(w.wall.a.y() > 1.0 + 5 * 0.1 - 1e-12);
    CHECK(w.wall.motion == core::WallMotion::fixed);
  }
  CHECK(plates == 1);
}

TEST_CASE("a pull-out deck refuses the tables its expansion makes", "[deck][pullout]") {
  for (const char* table :
       {"[[walls]]\nname = \"mine\"\n", "[[sample]]\nname = \"mine\"\n", "[[sheets]]\nname = \"mine\"\n"}) {
    io::Deck deck = io::Deck::from_string(std::string(l_shaped) + table, "pullout.toml");
    CHECK_THROWS_WITH(io::refuse_own_tables(deck.root()),
                      Catch::Matchers::Contains("a pull-out deck makes its box, soil and sheet"));
  }
}

TEST_CASE("the pull ends at its passed peak: window, drop and distance from [pull], with defaults", "[deck][pullout]") {
  const core::PeakPassedCriterion defaults = expand().pullout.peak;
  CHECK(defaults.window == 0.005);
  CHECK(defaults.margin == 0.1);
  CHECK(defaults.distance == 0.01);
  std::string text = std::string(l_shaped) + shared;
  const std::string pull = "local_damping = 0.02\n";
  text.replace(text.find(pull), pull.size(),
               pull + "peak_window = 0.004\npeak_drop = 0.2\npeak_drop_distance = 0.02\n");
  io::Deck deck = io::Deck::from_string(text, "pullout.toml");
  io::RunSpec run = io::read_run_spec(deck.root(), "pullout");
  const core::PeakPassedCriterion given = io::expand_pullout(deck.root(), run).peak;
  CHECK(given.window == 0.004);
  CHECK(given.margin == 0.2);
  CHECK(given.distance == 0.02);
  for (const auto& [value, key] : {std::pair{"peak_window = 0.1", "pull.peak_window"},
                                   {"peak_drop = 1.0", "pull.peak_drop"},
                                   {"peak_drop = 0.0", "pull.peak_drop"},
                                   {"peak_drop_distance = 0.0", "pull.peak_drop_distance"}}) {
    std::string bad = std::string(l_shaped) + shared;
    bad.replace(bad.find(pull), pull.size(), pull + value + "\n");
    io::Deck refused = io::Deck::from_string(bad, "pullout.toml");
    io::RunSpec r = io::read_run_spec(refused.root(), "pullout");
    CHECK_THROWS_WITH(io::expand_pullout(refused.root(), r),
                      Catch::Matchers::Contains(std::string("key '") + key + "'"));
  }
}

TEST_CASE("errors in the user's [soil] keys name the file, line and key", "[deck][pullout]") {
  std::string text = std::string(l_shaped) + shared;
  text.replace(text.find("porosity = 0.25"), 15, "porosity = 2.5");
  io::Deck deck = io::Deck::from_string(text, "pullout.toml");
  io::RunSpec run = io::read_run_spec(deck.root(), "pullout");
  CHECK_THROWS_WITH(
      io::expand_pullout(deck.root(), run),
      Catch::Matchers::Contains("pullout.toml:") && Catch::Matchers::Contains("key 'soil.preparation.porosity'"));
}

TEST_CASE("a deposit like one a search ended at is first made at that friction", "[deck][pullout]") {
  // [[soils.sand.found_deposits]]: the foundation of this sample name, cluster radius (0.01 m)
  // and layer thickness (0.1 m) takes its friction; the entries of another radius or layer
  // thickness, and the samples without an entry, the soil's deposition friction.
  std::string text = std::string(l_shaped) + shared + R"(
[soils.sand]
porosity = 0.185
deposition_friction_deg = 10.0
[[soils.sand.found_deposits]]
sample = "foundation"
cluster_radius = 0.01
layer_thickness = 0.1
preparation_friction_deg = 6.0
[[soils.sand.found_deposits]]
sample = "trench_backfill"
cluster_radius = 0.012
layer_thickness = 0.1
preparation_friction_deg = 7.0
[[soils.sand.found_deposits]]
sample = "backfill"
cluster_radius = 0.01
layer_thickness = 0.05
preparation_friction_deg = 8.0
)";
  text.erase(text.find("[soil.preparation]\nporosity = 0.25\n"), 35);
  io::Deck deck = io::Deck::from_string(text, "pullout.toml");
  io::RunSpec run = io::read_run_spec(deck.root(), "pullout");
  io::expand_pullout(deck.root(), run);
  REQUIRE(run.samples.size() == 3);  // foundation, the trench's backfill, the cover
  const double degree = std::numbers::pi / 180.0;
  CHECK(*run.samples[0].tan_friction == Approx(std::tan(6.0 * degree)));
  CHECK(*run.samples[1].tan_friction == Approx(std::tan(10.0 * degree)));
  CHECK(*run.samples[2].tan_friction == Approx(std::tan(10.0 * degree)));
}

TEST_CASE("a soil state gives the pull-out its porosity target and φ, once", "[deck][pullout]") {
  // The deck's own porosity and φ give way to the soil's: [soils.sand] defines both.
  std::string text = std::string(l_shaped) + shared +
                     "[soils.sand]\nporosity = 0.185\ndeposition_friction_deg = 10.0\nfriction_angle_deg = 38.0\n";
  text.erase(text.find("[soil.preparation]\nporosity = 0.25\n"), 35);
  const auto without = [&](const std::string& line) {
    std::string t = text;
    t.erase(t.find(line), line.size());
    return t;
  };
  {
    io::Deck deck = io::Deck::from_string(without("soil_friction_deg = 40.0\n"), "pullout.toml");
    io::RunSpec run = io::read_run_spec(deck.root(), "pullout");
    const io::PulloutSpec spec = io::expand_pullout(deck.root(), run);
    CHECK(*spec.soil_friction == Approx(38.0 * std::numbers::pi / 180.0));
    REQUIRE(run.samples.size() == 3);  // foundation, the trench's backfill, the cover
    for (const io::SampleSpec& s : run.samples) {
      CHECK(s.target_porosity == 0.185);
      CHECK(*s.tan_friction == Approx(std::tan(10.0 * std::numbers::pi / 180.0)));
    }
  }
  io::Deck both = io::Deck::from_string(text, "pullout.toml");
  io::RunSpec run = io::read_run_spec(both.root(), "pullout");
  CHECK_THROWS_WITH(io::expand_pullout(both.root(), run),
                    Catch::Matchers::Contains("key 'anchorage.soil_friction_deg'") &&
                        Catch::Matchers::Contains("defined by the soil's state at pullout.toml:"));
}
