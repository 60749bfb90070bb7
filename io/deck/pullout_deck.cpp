// The pull-out deck's expansion into walls, samples and a sheet (pullout_deck.hpp).
#include "io/deck/pullout_deck.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "core/storage/units.hpp"
#include "io/deck/deck_limits.hpp"
#include "io/deck/servo_deck.hpp"
#include "io/deck/sheet_deck.hpp"
#include "io/deck/soil_deck.hpp"

namespace geospar::io {

namespace {

using units::degree;
constexpr const char* origin = "the pull-out geometry ([anchorage], [trench], [box], [soil], [sheet], [surcharge])";

// A generated number as the TOML text it was once written to read back: -0 becomes 0.
double written(double v) { return v == 0.0 ? 0.0 : v; }
core::Vec2 written(const core::Vec2& p) { return {written(p.x()), written(p.y())}; }
std::vector<core::Vec2> written(std::vector<core::Vec2> ps) {
  for (core::Vec2& p : ps) p = written(p);
  return ps;
}

core::AnchorageGeometry read_geometry(const DeckTable& root) {
  core::AnchorageGeometry g;
  const DeckTable a = root.table("anchorage", "the anchorage: its shape, run-out length and cover height");
  const std::string shape =
      a.choice("shape", {"runout", "L", "V"}, "L", "the anchorage: a simple run-out, an L- or a V-shaped trench");
  g.shape = core::anchorage_shape(shape);
  g.runout_length = a.real_or("runout_length", g.runout_length, Range::positive(), "the run-out length L in m");
  g.cover_height = a.real_or("cover_height", g.cover_height, Range::positive(), "the cover height H in m");
  if (g.has_trench()) {
    const DeckTable t = root.table("trench", "the trench's depth D and width B");
    g.trench_depth = t.real_or("depth", g.trench_depth, Range::positive(), "the trench depth D in m");
    g.trench_width = t.real_or("width", g.trench_width, Range::positive(), "the trench (top) width B in m");
  }
  const DeckTable b = root.table("box", "the box around the anchorage");
  g.back_length = b.real_or("back_length", g.back_length, Range::positive(),
                            "the soil behind the trench (or beyond the run-out's end), m");
  g.base_depth = b.real_or("base_depth", g.base_depth, Range::positive(),
                           "the foundation below the trench bottom (or below the run-out), m");
  if (const std::string problem = core::geometry_problem(g); !problem.empty()) throw root.error("anchorage", problem);
  return g;
}

WallSpec wall_line(const std::string& name, int material, const core::Vec2& p, const core::Vec2& normal,
                   double length) {
  WallSpec w{core::line_wall(0, name, written(p), written(normal), material), std::nullopt};
  w.wall.length = written(length);
  return w;
}

// A trench face's formwork: placed when the foundation's trench is dug, removed when
// every sample is prepared.
WallSpec face_formwork(const std::string& name, int material, const core::Vec2& a, const core::Vec2& b) {
  WallSpec w{core::segment_wall(0, name, written(a), written(b), material), std::nullopt};
  w.wall.formwork = true;
  w.wall.placed_after = pullout_foundation;
  return w;
}

core::Polygon written(core::Polygon p) {
  p.vertices = written(p.vertices);
  return p;
}

}  // namespace

void refuse_own_tables(const DeckTable& root) {
  for (const char* own : {"walls", "sample", "sheets", "lattice"})
    if (root.has(own))
      throw root.error(own,
                       "a pull-out deck makes its box, soil and sheet from [anchorage], [trench], [box], "
                       "[soil] and [sheet]: no [[" +
                           std::string(own) + "]]");
}

PulloutSpec expand_pullout(const DeckTable& root, RunSpec& run) {
  refuse_own_tables(root);
  PulloutSpec spec;
  core::AnchorageGeometry& g = spec.geometry;
  g = read_geometry(root);

  const DeckTable pull = root.table("pull", "the pull of the sheet's head");
  spec.speed = pull.real("speed", Range::positive_at_most(limits::speed), "the head's speed in m/s");
  spec.head_angle = pull.real_unit_opt("angle", "deg", degree, {-90.0 * degree, 90.0 * degree, true, true},
                                       "the pull's angle β above the horizontal")
                        .value_or(0.0);
  spec.max_displacement =
      pull.real("max_displacement", Range::positive(), "the head displacement in m the test ends at");
  if (spec.max_displacement / spec.speed > limits::duration)
    throw pull.error(
        "max_displacement",
        "the pull would last max_displacement / speed = " + limits::text(spec.max_displacement / spec.speed) +
            " s of simulated time, more than " + limits::text(limits::duration) + " s");
  core::PeakPassedCriterion& peak = spec.peak;
  peak.window = pull.real_or("peak_window", peak.window, Range::positive(),
                             "the head displacement in m over which T_peak's moving mean of T is taken");
  if (!(peak.window < spec.max_displacement))
    throw pull.error("peak_window", "the moving mean's window, " + limits::text(peak.window) +
                                        " m, must be shorter than max_displacement, " +
                                        limits::text(spec.max_displacement) + " m");
  peak.margin = pull.real_or("peak_drop", peak.margin, {0.0, 1.0, true, true},
                             "the fall of the moving mean below T_peak that ends the pull, a fraction in (0, 1)");
  peak.distance =
      pull.real_or("peak_drop_distance", peak.distance, Range::positive(),
                   "the further head displacement in m over which the moving mean stays peak_drop below T_peak");
  if (pull.has("profile_displacements"))
    spec.profile_displacements =
        pull.reals("profile_displacements", "head displacements in m at which the tension along the sheet is saved");
  for (const double u : spec.profile_displacements)
    if (!(u > 0.0 && u <= spec.max_displacement))
      throw pull.error("profile_displacements",
                       "each profile displacement lies in (0, max_displacement], not " + limits::text(u));
  spec.pull_damping = pull.real_opt("local_damping", Range::half_open(0.0, 1.0),
                                    "Cundall's local damping α during the pull, in [0, 1)");
  spec.head_guided = pull.boolean_or("free_across", spec.head_guided,
                                     "the head guided: prescribed along the pull, free across it (false: clamped)");
  if (const auto eq = pull.table_opt("equilibrium")) {
    spec.equilibrium.unbalanced_force = eq->real_or("unbalanced_force", spec.equilibrium.unbalanced_force,
                                                    Range::positive(), "the unbalanced-force ratio before the pull");
    spec.equilibrium.max_steps = eq->integer_or("max_steps", spec.equilibrium.max_steps, 0, limits::steps,
                                                "the most steps of the equilibrium before the pull");
  }

  if (const auto q = root.table_opt("surcharge"))
    spec.surcharge = read_servo(*q, "stress", ServoDefaults{0.3, 0.0, 0.1}, "the surcharge plate on the cover");

  const DeckTable box = root.table("box", "");
  const std::string wall_name = box.string("wall_material", "the box's wall material");
  const int wall_material = run.table.find(wall_name);
  if (wall_material < 0)
    throw box.error("wall_material", "unknown material '" + wall_name + "' (define it in a [[materials]] table)");
  if (run.table.density(wall_material) != 0.0)
    throw box.error("wall_material", "a wall needs a wall material (wall = true)");
  const DeckTable soil = root.table("soil", "the soil of the foundation and the backfill");
  const double layer = soil.real("layer_thickness", Range::positive(), "the thickness of a deposition layer in m");
  const std::optional<SoilState> state = read_soil_state(root, soil.string("material", "the soil's material"));
  if (g.has_trench()) {  // φ for K0: the one the soil's calibration gave at its state, or the deck's
    const DeckTable a = root.table("anchorage", "");
    if (state && state->friction_angle) {
      if (a.has("soil_friction_deg"))
        throw a.error("soil_friction_deg", "defined by the soil's state at " + state->where + " (friction_angle_deg)");
      spec.soil_friction = state->friction_angle;
    } else {
      spec.soil_friction = a.real_unit("soil_friction", "deg", degree, Range::half_open(0.0, std::numbers::pi / 2.0),
                                       "the soil's Mohr–Coulomb φ (K0 = 1 − sin φ in the capacity estimate)");
    }
  }
  const std::int64_t seed =
      soil.table("clusters", "the soil's clusters").integer_or("seed", 1, 0, INT64_MAX - 2, "the foundation's seed");
  if (const auto prep = soil.table_opt("preparation"))
    for (const char* key : {"method", "layers", "fill_height", "trim_above"})
      if (prep->has(key)) throw prep->error(key, "set by the pull-out geometry (deposition levelled at its surfaces)");
  const DeckTable sheet = root.table("sheet", "the geosynthetic sheet");
  for (const char* key : {"points", "pull", "laid_after", "held_while_preparing", "fixed_nodes", "name"})
    if (sheet.has(key)) throw sheet.error(key, "set by the pull-out geometry");
  const double thickness = sheet.real("thickness", Range::positive(), "the sheet's thickness in m");
  spec.sheet_offset = thickness;  // the line t/2 above its face, the face t/2 above the levelled soil

  // ---- walls: the box, then the trench's formwork ----
  const double s = g.surface(), W = g.box_length(), top = g.cover_top();
  run.walls.push_back(wall_line(pullout_floor, wall_material, {0.0, 0.0}, {0.0, 1.0}, W));
  run.walls.push_back(wall_line("front", wall_material, {0.0, 0.0}, {1.0, 0.0}, top));
  run.walls.push_back(wall_line("back", wall_material, {W, 0.0}, {-1.0, 0.0}, top));
  // Deposits fill a layer above their level, then are levelled off at it (so that a
  // deposit somewhat looser than the porosity estimate still reaches it); grains are
  // inserted up to four layers above that.
  const double foundation_fill = s + layer, foundation_top = foundation_fill + 4.0 * layer;
  const double backfill_fill = top + layer, backfill_top = backfill_fill + 4.0 * layer;
  if (spec.surcharge)  // fixed above every inserted grain until the samples are prepared
    run.walls.push_back(wall_line(pullout_surcharge, wall_material, {0.0, backfill_top + layer}, {0.0, -1.0}, W));
  int k = 0;
  for (const auto& [a, b] : core::trench_faces(g))
    run.walls.push_back(face_formwork("formwork.trench" + std::to_string(k++), wall_material, a, b));

  // ---- the samples: the foundation, then the trench's backfill and the cover over the laid sheet ----
  // A height within a millionth of a layer of a whole number of layers is that many
  // (a 0.4 m cover between levels 0.7 and 1.1 m is 0.40000000000000013 m: 4 layers of 0.1 m).
  const auto layers = [&](double height) {
    const double count = std::ceil(height / layer - 1e-6);
    if (!(count <= limits::layers))
      throw soil.error("layer_thickness", "a deposit of " + limits::text(height) + " m would take " +
                                              limits::text(count) + " layers, more than " +
                                              limits::text(limits::layers));
    return std::max(1, static_cast<int>(count));
  };
  const double trench_bottom = g.has_trench() ? s - g.trench_depth : s;
  const auto generated = [&](const char* name, core::Polygon region, std::int64_t sample_seed, int sample_layers,
                             double fill_height, double trim_above) {
    GeneratedSample gen;
    gen.name = name;
    gen.path = "sample[" + std::to_string(run.samples.size()) + "]";
    gen.where = std::string(origin) + ": key '" + gen.path + ".region'";
    gen.region = written(region);
    gen.seed = static_cast<std::uint64_t>(sample_seed);
    gen.layers = sample_layers;
    gen.layer_thickness = layer;
    gen.fill_height = written(fill_height);
    gen.trim_above = written(trim_above);
    run.samples.push_back(read_sample(root, soil, run.samples.size(), run.table, run.params.gravity, &gen));
  };
  // The foundation deposited in the whole box and levelled; then its trench is dug, its
  // faces held by formwork until the backfill is in (deposited around formwork, the soil
  // under a trench's bottom or sloping faces would have them for a ceiling, and keep a
  // void there that the backfill falls into when the formwork goes).
  generated(pullout_foundation, core::box_region(g, foundation_top), seed, layers(foundation_fill), foundation_fill, s);
  if (g.has_trench())
    run.samples.back().excavation = io::SampleSpec::Excavation{written(core::trench_cut(g, foundation_top)),
                                                               written(core::foundation_region(g, foundation_top))};
  // A trench is backfilled up to s and levelled there, then covered: two deposits, each
  // prepared to the soil's state on its own between the walls that hold it.
  if (g.has_trench()) {
    generated(pullout_trench_backfill, core::trench_backfill_region(g, foundation_top, 2.0 * thickness), seed + 2,
              layers(foundation_fill - trench_bottom), foundation_fill, s);
    run.samples.back().sheet_ground = written(core::trench_cut(g, foundation_top));
  }
  generated(pullout_backfill, core::cover_region(g, backfill_top, 2.0 * thickness), seed + 1, layers(backfill_fill - s),
            backfill_fill, top);

  // ---- the sheet: laid on the levelled foundation, its head pulled out through the front wall ----
  GeneratedSheet laid;
  laid.name = pullout_sheet;
  laid.points = written(core::sheet_path(g, spec.sheet_offset));
  double sheet_length = 0.0;
  for (std::size_t k = 1; k < laid.points.size(); ++k) sheet_length += (laid.points[k] - laid.points[k - 1]).norm();
  if (spec.max_displacement > sheet_length)
    throw pull.error("max_displacement", "the head is pulled at most the sheet's length, " +
                                             limits::text(sheet_length) + " m (it would be out of the box)");
  laid.laid_after = pullout_foundation;
  laid.pull.node = 0;
  laid.pull.free_across = spec.head_guided;
  laid.pull.velocity =
      written(core::Vec2(spec.speed * core::Vec2(-std::cos(spec.head_angle), std::sin(spec.head_angle))));
  run.sheets.push_back(read_sheet(sheet, run.sheets.size(), run.table, &laid));

  if (g.has_trench()) {
    const std::vector<core::Vec2> trench = core::trench_outline(g);
    spec.zone_lower = core::Vec2(trench.front().x(), trench_bottom);
    spec.zone_upper = core::Vec2(trench.back().x(), s);
  } else {
    spec.zone_lower = core::Vec2(0.0, s);
    spec.zone_upper = core::Vec2(g.runout_length, top);
  }
  return spec;
}

}  // namespace geospar::io
