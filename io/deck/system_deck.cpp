// Reading the shared deck sections into a RunSpec: materials, contacts, walls, sheets, samples, lattices.
#include "io/deck/system_deck.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "core/bodies/lattice_fill.hpp"
#include "core/contact/bond_models.hpp"
#include "core/storage/units.hpp"
#include "io/deck/deck_limits.hpp"
#include "io/deck/servo_deck.hpp"
#include "io/deck/sheet_deck.hpp"

namespace geospar::io {

namespace {

using units::degree;
using units::kPa;

void read_materials(const DeckTable& root, RunSpec& s) {
  const auto materials = root.array_of_tables("materials");
  if (materials.empty()) throw root.error("materials", "missing required key (at least one [[materials]] table)");
  for (const DeckTable& m : materials) {
    const std::string name = m.string("name", "the material's name, used by [[contacts]], [[walls]] and [[lattice]]");
    const bool wall = m.boolean_or("wall", false, "true for a material without density (walls and sheets)");
    const double density =
        wall ? 0.0 : m.real("density", Range::closed(1.0, limits::density), "the solid density in kg/m³");
    if (s.table.find(name) >= 0) throw m.error("name", "material '" + name + "' is defined twice");
    s.table.add_material(name, density);
  }
}

int material_of(const DeckTable& t, const std::string& key, const RunSpec& s, const std::string& what) {
  const std::string name = t.string(key, what);
  const int m = s.table.find(name);
  if (m < 0) throw t.error(key, "unknown material '" + name + "' (define it in a [[materials]] table)");
  return m;
}

void read_contacts(const DeckTable& root, RunSpec& s) {
  core::BondCriterion model = core::bond_holds_strength;
  if (const auto cohesion = root.table_opt("cohesion")) {
    std::vector<std::string> names;
    for (const core::BondModel& m : core::bond_models()) names.emplace_back(m.keyword);
    model = core::find_bond_model(cohesion->choice("model", names, "strength", "the breakage criterion of bonds"));
  }
  for (const DeckTable& c : root.array_of_tables("contacts")) {
    const auto pair = c.strings("pair", "the two material names [a, b]");
    if (pair.size() != 2) throw c.error("pair", "expected two material names [a, b]");
    int ids[2];
    for (int k = 0; k < 2; ++k) {
      ids[k] = s.table.find(pair[static_cast<std::size_t>(k)]);
      if (ids[k] < 0) throw c.error("pair", "unknown material '" + pair[static_cast<std::size_t>(k)] + "'");
    }
    core::ContactParams p;
    p.kn =
        c.real_unit("kn", "kPa", kPa, Range::positive_at_most(limits::stiffness), "the normal contact stiffness in Pa");
    p.ks =
        c.real_unit("ks", "kPa", kPa, Range::closed(0.0, limits::stiffness), "the tangential contact stiffness in Pa");
    const double friction = c.real_unit("friction", "deg", degree, Range::half_open(0.0, std::numbers::pi / 2.0),
                                        "the contact friction angle in radians");
    p.tan_friction = std::tan(friction);
    const bool rate_given = c.has("damping_normal");  // before real_or writes its fallback
    p.gamma_n = c.real_or("damping_normal", 0.0, Range::non_negative(), "the normal viscous damping rate γn in 1/s");
    p.gamma_t =
        c.real_or("damping_tangential", 0.0, Range::non_negative(), "the tangential viscous damping rate γt in 1/s");
    if (c.has("damping_ratio_normal")) {
      if (rate_given)
        throw c.error("damping_ratio_normal", "give damping_normal (a rate) or damping_ratio_normal, not both");
      p.damping_ratio_n = c.real("damping_ratio_normal", Range::half_open(0.0, 1.0),
                                 "the normal dashpot's damping ratio ζn in [0, 1) (γn = 2·ζn·√(kn/m_eff) per pair)");
    }
    p.cohesion_n = c.real_unit_opt("cohesion_normal", "kPa", kPa, Range::non_negative(),
                                   "the local normal cohesion Cn in Pa (bond tensile strength Cn·min(di, dj))")
                       .value_or(0.0);
    p.cohesion_s = c.real_unit_opt("cohesion_shear", "kPa", kPa, Range::non_negative(),
                                   "the local shear cohesion Cs in Pa (bond shear strength Cs·min(di, dj))")
                       .value_or(0.0);
    p.bond_holds = model;
    s.contact_pairs.emplace_back(ids[0], ids[1]);
    try {
      s.table.set_pair(ids[0], ids[1], p);
    } catch (const std::invalid_argument& e) {
      throw c.error("pair", e.what());
    }
  }
}

void read_walls(const DeckTable& root, RunSpec& s) {
  const auto tables = root.array_of_tables("walls");
  for (const DeckTable& t : tables) {
    WallSpec spec;
    const auto gid = static_cast<std::int64_t>(s.walls.size() + 1);  // the builder's: walls come first
    const std::string name = t.string_or("name", "wall" + std::to_string(gid), "the wall's name in outputs");
    const std::string shape = t.choice("shape", {"line", "segment"}, "line", "the wall's shape");
    const int material = material_of(t, "material", s, "the wall's material");
    if (s.table.density(material) != 0.0) throw t.error("material", "a wall needs a wall material (wall = true)");
    core::Wall& w = spec.wall;
    if (shape == "line") {
      const core::Vec2 a = t.vec2("point", "a point on the line [x, y] in m");
      const core::Vec2 n = t.vec2("normal", "the normal pointing towards the discs [nx, ny]");
      if (!(n.norm() > 0.0)) throw t.error("normal", "the normal must not be zero");
      w = core::line_wall(0, name, a, n, material);
    } else {
      const core::Vec2 a = t.vec2("from", "the first end [x, y] in m");
      const core::Vec2 b = t.vec2("to", "the second end [x, y] in m");
      if (!((b - a).norm() > 0.0)) throw t.error("to", "a segment needs two distinct ends");
      w = core::segment_wall(0, name, a, b, material);
    }
    const bool spanned = t.has("length_between");  // resolved below, once every wall exists
    if (spanned && t.has("length")) throw t.error("length", "give either length or length_between");
    if (!spanned)
      w.length = t.real_or("length", w.length, Range::positive_at_most(limits::wall_length),
                           "the length in m over which the wall's normal force gives its stress");
    const std::string motion = t.choice("motion", {"fixed", "kinematic", "servo"}, "fixed", "how the wall moves");
    if (motion == "kinematic") {
      w.motion = core::WallMotion::kinematic;
      w.velocity = t.vec2("velocity", "the prescribed velocity [vx, vy] in m/s");
      if (!(w.velocity.norm() <= limits::speed))
        throw t.error("velocity", "a wall moves at most " + limits::text(limits::speed) + " m/s");
    } else if (motion == "servo") {
      w.motion = core::WallMotion::servo;
      w.servo = read_servo(t.table("servo", "the servo control of the wall's normal stress"), "target_stress",
                           ServoDefaults{}, "the wall");
    }
    w.formwork = t.boolean_or("remove_after_preparation", false,
                              "true to take the wall away when sample preparation ends (formwork)");
    if (t.has("remove_after")) {
      w.removed_after = t.string("remove_after", "the sample after whose preparation the wall is taken away");
      w.formwork = true;
    }
    s.walls.push_back(spec);
  }
  // length_between names walls defined anywhere in the deck: checked once all exist.
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const DeckTable& t = tables[i];
    if (!t.has("length_between")) continue;
    const auto names = t.strings("length_between", "the two walls whose distance is this wall's length");
    if (names.size() != 2) throw t.error("length_between", "expected two wall names [a, b]");
    for (const std::string& name : names)
      if (std::none_of(s.walls.begin(), s.walls.end(), [&](const WallSpec& w) { return w.wall.name == name; }))
        throw t.error("length_between", "unknown wall '" + name + "'");
    s.walls[i].length_between = std::array<std::string, 2>{names[0], names[1]};
  }
}

void read_lattices(const DeckTable& root, RunSpec& s) {
  for (const DeckTable& t : root.array_of_tables("lattice")) {
    core::LatticeFill f;
    f.material = material_of(t, "material", s, "the discs' material");
    if (s.table.density(f.material) == 0.0) throw t.error("material", "discs need a material with a density");
    f.lower = t.vec2("lower", "the first lattice point [x, y] in m");
    f.upper = t.vec2("upper", "the corner no disc centre goes beyond [x, y] in m");
    f.spacing = t.real("spacing", Range::positive(), "the lattice spacing in m");
    f.radius_min = t.real("radius_min", Range::positive(), "the smallest disc radius in m");
    f.radius_max = t.real_or("radius_max", f.radius_min, Range::positive(), "the largest disc radius in m");
    if (f.radius_max < f.radius_min) throw t.error("radius_max", "must not be smaller than radius_min");
    if (2.0 * f.radius_max > f.spacing) throw t.error("spacing", "must be at least the largest diameter");
    f.jitter_x = t.real_or("jitter", 0.0, Range::closed(0.0, f.spacing),
                           "the random shift of centres in x in m, at most the spacing");
    const Eigen::Array2d points = ((f.upper - f.lower).array() / f.spacing).floor() + 1.0;
    if (points.x() > 0.0 && points.y() > 0.0 && points.prod() > limits::lattice_bodies)
      throw t.error("spacing", "the lattice would have " + limits::text(points.prod()) + " discs, more than " +
                                   limits::text(limits::lattice_bodies));
    f.seed = static_cast<std::uint64_t>(t.integer_or("seed", 1, 0, INT64_MAX, "the random seed"));
    s.lattices.push_back(f);
  }
}

// The first vertex of `points` on the far side of a line wall of `walls` (beyond a
// tolerance of 1e-9 m per metre from the origin), or nullopt when every vertex lies on
// the discs' side.
std::optional<std::string> outside_line_walls(const std::vector<core::Vec2>& points,
                                              const std::vector<WallSpec>& walls) {
  for (const WallSpec& spec : walls) {
    const core::Wall& w = spec.wall;
    if (w.shape != core::WallShape::line) continue;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double side = (points[k] - w.a).dot(w.normal);
      if (side < -1e-9 * std::max(1.0, points[k].norm()))
        return "vertex " + std::to_string(k) + " lies " + limits::text(-side) + " m behind the wall '" + w.name +
               "' (the discs' side is along its normal)";
    }
  }
  return std::nullopt;
}

}  // namespace

RunControl read_run_control(const DeckTable& root, bool steps_required) {
  const DeckTable run = root.table("run", "how long the run is and how often it writes");
  RunControl c;
  c.where = root.where("run");
  if (steps_required)
    c.steps = run.integer("steps", 0, limits::steps, "the number of steps run after the samples are prepared");
  c.dt = run.real_opt("dt", {limits::time_step, 1e308, false, false},
                      "the time step in seconds (default: safety × critical)");
  c.safety = run.real_or("safety", 0.3, {0.0, 1.0, true, false}, "the fraction of the critical time step in (0, 1]");
  c.snapshot_every = run.integer_or("snapshot_every", 0, 0, INT64_MAX, "steps between snapshots (0: first and last)");
  c.series_every = run.integer_or("series_every", 100, 1, INT64_MAX, "steps between time-series rows");
  if (const auto until = run.table_opt("until"))
    c.until_unbalanced_force =
        until->real_opt("unbalanced_force", Range::positive(), "the unbalanced-force ratio below which the run stops");
  return c;
}

parallel::DecompositionParams read_decomposition(const DeckTable& root) {
  parallel::DecompositionParams p;
  const auto table = root.table_opt("parallel");
  if (!table) return p;
  p.rebalance_threshold = table->real_or("rebalance_threshold", p.rebalance_threshold, {1.0, 1e308, true, false},
                                         "the max/mean load per rank above which cells are repartitioned, > 1");
  p.min_cell_side = table->real_or("min_cell_side", 0.0, Range::non_negative(),
                                   "the smallest decomposition cell side in m (at least 2·r_max + skin anyway)");
  return p;
}

RunSpec read_run_spec(const DeckTable& root, const std::string& kind) {
  RunSpec s;
  s.kind = root.choice("kind", {kind}, "", "the kind of run (\"" + kind + "\" for this command)");
  s.title = root.string_or("title", "", "a one-line description of the run");
  s.control = read_run_control(root, kind == "simulation");  // other kinds end by their own criterion
  const DeckTable physics = root.table("physics", "gravity, damping and the Verlet skin");
  s.params.gravity = physics.vec2_or("gravity", core::Vec2(0.0, -9.81), "the gravity vector [gx, gy] in m/s²");
  if (!(s.params.gravity.norm() <= limits::gravity))
    throw physics.error("gravity", "|gravity| is at most " + limits::text(limits::gravity) + " m/s²");
  s.params.local_damping = physics.real_or("local_damping", 0.0, Range::half_open(0.0, 1.0),
                                           "Cundall's local damping coefficient α in [0, 1)");
  s.params.skin = physics.real("skin", Range::positive(), "the Verlet skin in m");
  s.skin_where = physics.where("skin");
  read_materials(root, s);
  read_contacts(root, s);
  read_walls(root, s);
  s.sheets = read_sheets(root, s.table);
  s.samples = read_samples(root, s.table, s.params.gravity);
  read_lattices(root, s);
  s.decomposition = read_decomposition(root);
  return s;
}

void check_run_spec(const DeckTable& root, const RunSpec& s) {
  // Walls removed after a sample and sheets laid after one must name a sample of the deck.
  const auto known = [&](const std::string& name) {
    return std::any_of(s.samples.begin(), s.samples.end(), [&](const SampleSpec& p) { return p.name == name; });
  };
  for (const std::vector<WallSpec>* walls : {&s.walls, &s.box_walls})
    for (const WallSpec& spec : *walls) {
      const core::Wall& w = spec.wall;
      if (w.formwork && !w.removed_after.empty() && !known(w.removed_after))
        throw root.error("walls", "wall '" + w.name + "': remove_after names no sample ('" + w.removed_after + "')");
    }
  // Grains start inside the box the line walls make.
  for (std::size_t i = 0; i < s.samples.size(); ++i)
    if (const auto problem = outside_line_walls(s.samples[i].fill.region.vertices, s.walls))
      throw DeckError(s.samples[i].where + ": the region is outside the box: " + *problem);
  const auto lattices = root.array_of_tables("lattice");
  for (std::size_t i = 0; i < s.lattices.size(); ++i) {
    const core::LatticeFill& f = s.lattices[i];
    const std::vector<core::Vec2> corners{f.lower, {f.upper.x(), f.lower.y()}, f.upper, {f.lower.x(), f.upper.y()}};
    if (const auto problem = outside_line_walls(corners, s.walls))
      throw lattices[i].error("lower", "the lattice is outside the box: " + *problem);
  }
  // Sheets lie in the soil: within the box of the grains' regions widened by its size on
  // every side (a sheet may reach out of the soil, through a wall, to its pulled head).
  constexpr double inf = std::numeric_limits<double>::infinity();
  core::Vec2 soil_lo = core::Vec2::Constant(inf), soil_hi = core::Vec2::Constant(-inf);
  for (const SampleSpec& sample : s.samples) {
    core::Vec2 lo, hi;
    core::polygon_bounds(sample.fill.region, lo, hi);
    soil_lo = soil_lo.cwiseMin(lo);
    soil_hi = soil_hi.cwiseMax(hi);
  }
  for (const core::LatticeFill& f : s.lattices) {
    soil_lo = soil_lo.cwiseMin(f.lower);
    soil_hi = soil_hi.cwiseMax(f.upper);
  }
  const core::Vec2 margin = soil_hi - soil_lo;
  const auto sheet_tables = root.array_of_tables("sheets");
  for (std::size_t i = 0; i < s.sheets.size() && (margin.array() >= 0.0).all(); ++i)
    for (std::size_t k = 0; k < s.sheets[i].points.size(); ++k) {
      const core::Vec2& p = s.sheets[i].points[k];
      if (((p - soil_lo).array() >= -margin.array()).all() && ((soil_hi - p).array() >= -margin.array()).all())
        continue;
      const std::string where = i < sheet_tables.size() ? sheet_tables[i].where("points") : root.where("sheet");
      throw DeckError(where + ": point " + std::to_string(k) + " (" + limits::text(p.x()) + ", " + limits::text(p.y()) +
                      ") of sheet '" + s.sheets[i].sheet.name +
                      "' lies outside the soil: farther from the grains' regions than their size");
    }
  for (const SheetLayout& c : s.sheets)
    if (c.laid_after && !known(*c.laid_after))
      throw root.error("sheets", "sheet '" + c.sheet.name + "': laid_after names no sample ('" + *c.laid_after + "')");
  const auto lattice_bodies = [&] {  // only asked when nothing else makes bodies or sheets
    core::BodyStore bodies;
    core::DiscStore discs;
    for (const core::LatticeFill& f : s.lattices) core::lattice_fill(f, 1, s.table, bodies, discs);
    return bodies.size();
  };
  if (s.samples.empty() && s.sheets.empty() && lattice_bodies() == 0)
    throw root.error("lattice",
                     "the deck creates no discs and no sheets (add a [[lattice]], [[sample]] or [[sheets]] table)");
  try {
    s.table.check_complete();
  } catch (const std::invalid_argument& e) {
    throw root.error("contacts", e.what());
  }
}

}  // namespace geospar::io
