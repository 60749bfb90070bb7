// Reading the shared deck sections into materials, contacts, walls and bodies.
#include "io/deck/system_deck.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/storage/units.hpp"
#include "core/bodies/lattice_fill.hpp"
#include "core/contact/bond_models.hpp"
#include "io/deck/servo_deck.hpp"
#include "io/deck/sheet_deck.hpp"

namespace geospar::io {

namespace {

using units::kPa;
using units::degree;

void read_materials(const DeckTable& root, core::SystemState& s) {
  const auto materials = root.array_of_tables("materials");
  if (materials.empty()) throw root.error("materials", "missing required key (at least one [[materials]] table)");
  for (const DeckTable& m : materials) {
    const std::string name = m.string("name", "the material's name, used by [[contacts]], [[walls]] and [[lattice]]");
    const bool wall = m.boolean_or("wall", false, "true for a material without density (walls and sheets)");
    const double density = wall ? 0.0 : m.real("density", Range::positive(), "the solid density in kg/m³");
    if (s.table.find(name) >= 0) throw m.error("name", "material '" + name + "' is defined twice");
    s.table.add_material(name, density);
  }
}

int material_of(const DeckTable& t, const std::string& key, const core::SystemState& s, const std::string& what) {
  const std::string name = t.string(key, what);
  const int m = s.table.find(name);
  if (m < 0) throw t.error(key, "unknown material '" + name + "' (define it in a [[materials]] table)");
  return m;
}

void read_contacts(const DeckTable& root, core::SystemState& s) {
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
    p.kn = c.real_unit("kn", "kPa", kPa, Range::positive(), "the normal contact stiffness in Pa");
    p.ks = c.real_unit("ks", "kPa", kPa, Range::non_negative(), "the tangential contact stiffness in Pa");
    const double friction = c.real_unit("friction", "deg", degree, Range::half_open(0.0, std::numbers::pi / 2.0),
                                        "the contact friction angle in radians");
    p.tan_friction = std::tan(friction);
    p.gamma_n = c.real_or("damping_normal", 0.0, Range::non_negative(), "the normal viscous damping rate γn in 1/s");
    p.gamma_t =
        c.real_or("damping_tangential", 0.0, Range::non_negative(), "the tangential viscous damping rate γt in 1/s");
    p.cohesion_n = c.real_unit_opt("cohesion_normal", "kPa", kPa, Range::non_negative(),
                                   "the local normal cohesion Cn in Pa (bond tensile strength Cn·min(di, dj))")
                       .value_or(0.0);
    p.cohesion_s = c.real_unit_opt("cohesion_shear", "kPa", kPa, Range::non_negative(),
                                   "the local shear cohesion Cs in Pa (bond shear strength Cs·min(di, dj))")
                       .value_or(0.0);
    p.bond_holds = model;
    try {
      s.table.set_pair(ids[0], ids[1], p);
    } catch (const std::invalid_argument& e) {
      throw c.error("pair", e.what());
    }
  }
}

void read_walls(const DeckTable& root, core::SystemState& s, std::int64_t& next_gid) {
  const auto tables = root.array_of_tables("walls");
  for (const DeckTable& t : tables) {
    core::Wall w;
    w.gid = next_gid++;
    w.name = t.string_or("name", "wall" + std::to_string(w.gid), "the wall's name in outputs");
    const std::string shape = t.choice("shape", {"line", "segment"}, "line", "the wall's shape");
    w.material = material_of(t, "material", s, "the wall's material");
    if (s.table.density(w.material) != 0.0) throw t.error("material", "a wall needs a wall material (wall = true)");
    if (shape == "line") {
      w.shape = core::WallShape::line;
      w.a = t.vec2("point", "a point on the line [x, y] in m");
      const core::Vec2 n = t.vec2("normal", "the normal pointing towards the discs [nx, ny]");
      if (!(n.norm() > 0.0)) throw t.error("normal", "the normal must not be zero");
      w.normal = n.normalized();
    } else {
      w.shape = core::WallShape::segment;
      w.a = t.vec2("from", "the first end [x, y] in m");
      w.b = t.vec2("to", "the second end [x, y] in m");
      if (!((w.b - w.a).norm() > 0.0)) throw t.error("to", "a segment needs two distinct ends");
      const core::Vec2 d = (w.b - w.a).normalized();
      w.normal = core::Vec2(-d.y(), d.x());
    }
    const double default_length = shape == "segment" ? (w.b - w.a).norm() : 1.0;
    const bool spanned = t.has("length_between");  // resolved below, once every wall exists
    if (spanned && t.has("length")) throw t.error("length", "give either length or length_between");
    if (!spanned)
      w.length = t.real_or("length", default_length, Range::positive(),
                           "the length in m over which the wall's normal force gives its stress");
    const std::string motion = t.choice("motion", {"fixed", "kinematic", "servo"}, "fixed", "how the wall moves");
    if (motion == "kinematic") {
      w.motion = core::WallMotion::kinematic;
      w.velocity = t.vec2("velocity", "the prescribed velocity [vx, vy] in m/s");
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
    s.walls.push_back(w);
  }
  // length_between names walls defined anywhere in the deck: resolved once all exist.
  const std::size_t first = s.walls.size() - tables.size();
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const DeckTable& t = tables[i];
    if (!t.has("length_between")) continue;
    const auto names = t.strings("length_between", "the two walls whose distance is this wall's length");
    if (names.size() != 2) throw t.error("length_between", "expected two wall names [a, b]");
    std::int64_t gids[2];
    for (int k = 0; k < 2; ++k) {
      const auto it = std::find_if(s.walls.begin(), s.walls.end(),
                                   [&](const core::Wall& w) { return w.name == names[static_cast<std::size_t>(k)]; });
      if (it == s.walls.end())
        throw t.error("length_between", "unknown wall '" + names[static_cast<std::size_t>(k)] + "'");
      gids[k] = it->gid;
    }
    s.walls[first + i].length_from = gids[0];
    s.walls[first + i].length_to = gids[1];
  }
  core::update_spanned_lengths(s.walls);
}

void read_lattices(const DeckTable& root, core::SystemState& s, std::int64_t& next_gid) {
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
    f.jitter_x = t.real_or("jitter", 0.0, Range::non_negative(), "the random shift of centres in x, in m");
    f.seed = static_cast<std::uint64_t>(t.integer_or("seed", 1, 0, INT64_MAX, "the random seed"));
    next_gid += core::lattice_fill(f, next_gid, s.table, s.bodies, s.discs);
  }
}

}  // namespace

RunControl read_run_control(const DeckTable& root, bool steps_required) {
  const DeckTable run = root.table("run", "how long the run is and how often it writes");
  RunControl c;
  if (steps_required)
    c.steps = run.integer("steps", 0, INT64_MAX, "the number of steps run after the samples are prepared");
  c.dt = run.real_opt("dt", Range::positive(), "the time step in seconds (default: safety × critical)");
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

// Walls removed after a sample and sheets laid after one must name a sample of the deck.
void check_sample_names(const DeckTable& root, const core::SystemState& s, const std::vector<SampleSpec>& samples) {
  const auto known = [&](const std::string& name) {
    return std::any_of(samples.begin(), samples.end(), [&](const SampleSpec& p) { return p.name == name; });
  };
  for (const core::Wall& w : s.walls)
    if (w.formwork && !w.removed_after.empty() && !known(w.removed_after))
      throw root.error("walls", "wall '" + w.name + "': remove_after names no sample ('" + w.removed_after + "')");
  for (const core::SheetChain& c : s.sheets.chains)
    if (!c.laid && !known(c.laid_after))
      throw root.error("sheets", "sheet '" + c.name + "': laid_after names no sample ('" + c.laid_after + "')");
}

void read_system(const DeckTable& root, core::SystemState& s, std::vector<SampleSpec>& samples) {
  const DeckTable physics = root.table("physics", "gravity, damping and the Verlet skin");
  s.params.gravity = physics.vec2_or("gravity", core::Vec2(0.0, -9.81), "the gravity vector [gx, gy] in m/s²");
  s.params.local_damping = physics.real_or("local_damping", 0.0, Range::half_open(0.0, 1.0),
                                           "Cundall's local damping coefficient α in [0, 1)");
  s.params.skin = physics.real("skin", Range::positive(), "the Verlet skin in m");
  read_materials(root, s);
  read_contacts(root, s);
  std::int64_t next_gid = 1;  // walls first, then bodies: one gid space
  read_walls(root, s, next_gid);
  read_sheets(root, s);
  samples = read_samples(root, s, next_gid);
  read_lattices(root, s, next_gid);
  place_samples(root, samples, s, next_gid);
  check_sample_names(root, s, samples);
  if (s.bodies.size() == 0 && s.sheets.chains.empty())
    throw root.error("lattice",
                     "the deck creates no discs and no sheets (add a [[lattice]], [[sample]] or [[sheets]] table)");
  try {
    s.table.check_complete();
  } catch (const std::invalid_argument& e) {
    throw root.error("contacts", e.what());
  }
}

}  // namespace geospar::io
