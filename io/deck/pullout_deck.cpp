// The pull-out deck's expansion into walls, samples and a sheet (pullout_deck.hpp).
#include "io/deck/pullout_deck.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "core/storage/units.hpp"
#include "io/deck/servo_deck.hpp"
#include "io/output/exact_number.hpp"

namespace geospar::io {

namespace {

using units::degree;
constexpr const char* origin = "the pull-out geometry ([anchorage], [trench], [box], [soil], [sheet], [surcharge])";

std::string point(const core::Vec2& p) {
  char text[80];
  std::snprintf(text, sizeof text, "[%.17g, %.17g]", p.x(), p.y());
  return text;
}

std::string points(const std::vector<core::Vec2>& ps) {
  std::string text = "[";
  for (std::size_t k = 0; k < ps.size(); ++k) {
    if (k > 0) text.append(", ");
    text.append(point(ps[k]));
  }
  text.append("]");
  return text;
}

// A TOML basic string of a name the deck gave (letters, digits, -, _, . and spaces).
std::string quoted(const DeckTable& t, const std::string& key, const std::string& name) {
  for (const char c : name)
    if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) throw t.error(key, "a name without quotes");
  return "\"" + name + "\"";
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

std::string wall_line(const std::string& name, const std::string& material, const core::Vec2& p,
                      const core::Vec2& normal, double length) {
  return "name = \"" + name + "\"\nmaterial = " + material + "\npoint = " + point(p) + "\nnormal = " + point(normal) +
         "\nlength = " + exact_number(length) + "\n";
}

std::string formwork(const std::string& name, const std::string& material, const core::Vec2& a, const core::Vec2& b,
                     const std::string& removed_after) {
  std::string text = "name = \"" + name + "\"\nmaterial = " + material + "\nshape = \"segment\"\nfrom = " + point(a) +
                     "\nto = " + point(b) + "\n";
  return text +
         (removed_after.empty() ? "remove_after_preparation = true\n" : "remove_after = \"" + removed_after + "\"\n");
}

// One deposited, levelled sample: its region, seed and the deposition's layers.
std::string sample(const std::string& name, const core::Polygon& region, std::int64_t seed, int layers,
                   double fill_height, double trim_above) {
  return "name = \"" + name + "\"\nregion = " + points(region.vertices) +
         "\nedge_walls = false\n[clusters]\nseed = " + std::to_string(seed) +
         "\n[preparation]\nmethod = \"deposition\"\nlayers = " + std::to_string(layers) +
         "\nfill_height = " + exact_number(fill_height) + "\ntrim_above = " + exact_number(trim_above) + "\n";
}

}  // namespace

PulloutSpec expand_pullout(Deck& deck) {
  DeckTable root = deck.root();
  for (const char* own : {"walls", "sample", "sheets", "lattice"})
    if (root.has(own))
      throw root.error(own,
                       "a pull-out deck makes its box, soil and sheet from [anchorage], [trench], [box], "
                       "[soil] and [sheet]: no [[" +
                           std::string(own) + "]]");
  PulloutSpec spec;
  core::AnchorageGeometry& g = spec.geometry;
  g = read_geometry(root);
  if (g.has_trench()) {
    const DeckTable a = root.table("anchorage", "");
    spec.soil_friction = a.real_unit("soil_friction", "deg", degree, Range::half_open(0.0, std::numbers::pi / 2.0),
                                     "the soil's Mohr–Coulomb φ (K0 = 1 − sin φ in the capacity estimate)");
  }

  const DeckTable pull = root.table("pull", "the pull of the sheet's head");
  spec.speed = pull.real("speed", Range::positive(), "the head's speed in m/s");
  spec.head_angle = pull.real_unit_opt("angle", "deg", degree, {-90.0 * degree, 90.0 * degree, true, true},
                                       "the pull's angle β above the horizontal")
                        .value_or(0.0);
  spec.max_displacement =
      pull.real("max_displacement", Range::positive(), "the head displacement in m the test ends at");
  if (pull.has("profile_displacements"))
    spec.profile_displacements =
        pull.reals("profile_displacements", "head displacements in m at which the tension along the sheet is saved");
  spec.pull_damping = pull.real_opt("local_damping", Range::half_open(0.0, 1.0),
                                    "Cundall's local damping α during the pull, in [0, 1)");
  if (const auto eq = pull.table_opt("equilibrium")) {
    spec.equilibrium.unbalanced_force = eq->real_or("unbalanced_force", spec.equilibrium.unbalanced_force,
                                                    Range::positive(), "the unbalanced-force ratio before the pull");
    spec.equilibrium.max_steps = eq->integer_or("max_steps", spec.equilibrium.max_steps, 0, INT64_MAX,
                                                "the most steps of the equilibrium before the pull");
  }

  if (const auto q = root.table_opt("surcharge"))
    spec.surcharge = read_servo(*q, "stress", ServoDefaults{0.3, 0.0, 0.1}, "the surcharge plate on the cover");

  const DeckTable box = root.table("box", "");
  const std::string wall_material =
      quoted(box, "wall_material", box.string("wall_material", "the box's wall material"));
  const DeckTable soil = root.table("soil", "the soil of the foundation and the backfill");
  const double layer = soil.real("layer_thickness", Range::positive(), "the thickness of a deposition layer in m");
  const std::int64_t seed =
      soil.table("clusters", "the soil's clusters").integer_or("seed", 1, 0, INT64_MAX - 1, "the foundation's seed");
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
  deck.append_table("walls", wall_line("floor", wall_material, {0.0, 0.0}, {0.0, 1.0}, W), origin);
  deck.append_table("walls", wall_line("front", wall_material, {0.0, 0.0}, {1.0, 0.0}, top), origin);
  deck.append_table("walls", wall_line("back", wall_material, {W, 0.0}, {-1.0, 0.0}, top), origin);
  // Deposits fill a layer above their level, then are levelled off at it (so that a
  // deposit somewhat looser than the porosity estimate still reaches it); grains are
  // inserted up to four layers above that.
  const double foundation_fill = s + layer, foundation_top = foundation_fill + 4.0 * layer;
  const double backfill_fill = top + layer, backfill_top = backfill_fill + 4.0 * layer;
  if (spec.surcharge)  // fixed above every inserted grain until the samples are prepared
    deck.append_table("walls", wall_line(pullout_surcharge, wall_material, {0.0, backfill_top + layer}, {0.0, -1.0}, W),
                      origin);
  int k = 0;
  for (const auto& [a, b] : core::trench_formwork(g, false, foundation_top))
    deck.append_table(
        "walls", formwork("formwork.upper" + std::to_string(k++), wall_material, a, b, pullout_foundation), origin);
  k = 0;
  for (const auto& [a, b] : core::trench_formwork(g, true, foundation_top))
    deck.append_table("walls", formwork("formwork.trench" + std::to_string(k++), wall_material, a, b, ""), origin);

  // ---- the samples: the foundation, then the backfill over the laid sheet ----
  const auto layers = [layer](double height) { return std::max(1, static_cast<int>(std::ceil(height / layer))); };
  const double trench_bottom = g.has_trench() ? s - g.trench_depth : s;
  deck.append_table("sample",
                    sample(pullout_foundation, core::foundation_region(g, foundation_top), seed,
                           layers(foundation_fill), foundation_fill, s),
                    origin, "soil");
  deck.append_table("sample",
                    sample(pullout_backfill, core::backfill_region(g, backfill_top, 2.0 * thickness), seed + 1,
                           layers(backfill_fill - trench_bottom), backfill_fill, top),
                    origin, "soil");

  // ---- the sheet: laid on the levelled foundation, its head pulled out through the front wall ----
  const core::Vec2 velocity = spec.speed * core::Vec2(-std::cos(spec.head_angle), std::sin(spec.head_angle));
  deck.append_table("sheets",
                    "name = \"" + std::string(pullout_sheet) +
                        "\"\npoints = " + points(core::sheet_path(g, spec.sheet_offset)) +
                        "\nthickness = " + exact_number(thickness) + "\nlaid_after = \"" + pullout_foundation +
                        "\"\n[pull]\nnode = 0\nvelocity = " + point(velocity) + "\nstart_after = 0.0\n",
                    origin, "sheet");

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
