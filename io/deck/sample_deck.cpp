// Reading [[sample]] tables, their edge walls, and placing their first clusters.
#include "io/deck/sample_deck.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/storage/units.hpp"
#include "io/deck/deck_limits.hpp"

namespace geospar::io {

namespace {

using units::degree;

// Mean area of one cluster of the mix at scale 1 (over a long run of the size pattern), m².
double mean_cluster_area(const core::ClusterMix& mix) {
  constexpr std::int64_t run = 100000;
  return core::expected_solid_area(mix, 0, run) / static_cast<double>(run);
}

core::ClusterMix read_mix(const DeckTable& c) {
  core::ClusterMix m;
  m.radius = c.real("radius", Range::positive(), "the radius of the larger disc of a small cluster in m");
  m.disc_ratio = c.real_or("disc_ratio", m.disc_ratio, {0.0, 1.0, true, false},
                           "the smaller / larger disc radius of a cluster, in (0, 1]");
  m.overlap = c.real_or("overlap", m.overlap, Range::half_open(0.0, 1.0),
                        "the relative overlap of a cluster's discs: centre distance (1 − overlap)·(r1 + r2)");
  m.size_ratio = c.real_or("size_ratio", m.size_ratio, {1.0, 1e308, false, false},
                           "the size of a large cluster over a small one, ≥ 1");
  m.number_ratio =
      c.real_or("number_ratio", m.number_ratio, Range::non_negative(), "the number of small clusters per large one");
  m.spread =
      c.real_or("spread", m.spread, Range::half_open(0.0, 1.0), "the relative size spread of each cluster, in [0, 1)");
  return m;
}

}  // namespace

std::string method_keyword(PreparationMethod method) {
  for (const PreparationMethodName& m : preparation_methods)
    if (m.method == method) return std::string(m.keyword);
  throw std::logic_error("preparation method without a keyword");
}

PreparationMethod preparation_method(const std::string& keyword) {
  for (const PreparationMethodName& m : preparation_methods)
    if (m.keyword == keyword) return m.method;
  throw std::invalid_argument("unknown preparation method '" + keyword + "'");
}

SampleSpec read_sample(const DeckTable& root, const DeckTable& t, std::size_t index, const core::ContactTable& table,
                       const core::Vec2& gravity, const GeneratedSample* generated) {
  SampleSpec sample;
  sample.path = generated ? generated->path : t.path();
  sample.name = generated ? generated->name
                          : t.string_or("name", "sample" + std::to_string(index), "the sample's name in outputs");
  const std::string material = t.string("material", "the material of the sample's discs");
  sample.fill.material = table.find(material);
  if (sample.fill.material < 0) throw t.error("material", "unknown material '" + material + "'");
  if (table.density(sample.fill.material) == 0.0) throw t.error("material", "discs need a material with a density");
  if (generated) {
    sample.fill.region = generated->region;
    sample.where = generated->where;
  } else {
    for (const Eigen::Vector2d& p : t.points("region", "the polygon the sample fills, vertices [[x, y], …] in m"))
      sample.fill.region.vertices.push_back(p);
    if (const std::string problem = core::polygon_problem(sample.fill.region); !problem.empty())
      throw t.error("region", problem);
    sample.where = t.where("region");
  }

  const DeckTable c = t.table("clusters", "the sample's clusters (the paper's two-disc grains)");
  sample.fill.mix = read_mix(c);
  sample.fill.seed = generated ? generated->seed
                               : static_cast<std::uint64_t>(c.integer_or("seed", 1, 0, INT64_MAX, "the random seed"));

  const DeckTable p = generated ? t.table_or_empty("preparation") : t.table("preparation", "how the sample is made");
  std::vector<std::string> methods;
  for (const PreparationMethodName& m : preparation_methods) methods.emplace_back(m.keyword);
  sample.method = generated ? PreparationMethod::deposition
                            : preparation_method(p.choice("method", methods, "", "how the sample is densified"));
  const bool deposition = sample.method == PreparationMethod::deposition;
  const bool grown = sample.method == PreparationMethod::radius_growth;
  if (deposition && !(gravity.norm() > 0.0))
    throw p.error("method", "deposition needs gravity (physics.gravity is zero)");
  sample.insertion_solid_fraction =
      p.real_or("insertion_solid_fraction", sample.insertion_solid_fraction, {0.05, 0.5, false, false},
                "the solid fraction of the random insertion, in [0.05, 0.5]");
  if (const std::optional<SoilState> soil = read_soil_state(root, material)) {
    // One origin per value: the soil's state, not the sample's keys.
    for (const char* key : {"porosity", "friction_deg", "unit_weight_kN_m3"})
      if (p.has(key)) throw p.error(key, "defined by the soil's state at " + soil->where);
    sample.porosity = soil->porosity;
    sample.target_porosity = soil->porosity;
    sample.tan_friction = deposition ? soil->tan_deposition_friction : soil->tan_compaction_friction;
    if (deposition && generated)
      for (const FoundDepositFriction& found : soil->found_deposits)
        if (found.sample == sample.name && found.cluster_radius == sample.fill.mix.radius &&
            found.layer_thickness == generated->layer_thickness)
          sample.tan_friction = found.tan_friction;
    if (deposition && sample.tan_friction) sample.friction_trials = soil->deposition_trials;
    if (sample.method == PreparationMethod::compaction && sample.tan_friction)
      sample.friction_trials = soil->compaction_trials;
    sample.unit_weight = soil->unit_weight;
  } else {
    sample.porosity =
        p.real_or("porosity", 0.2, {0.05, 0.95, false, false},
                  grown ? "the porosity the radius growth reaches" : "the expected porosity (it sizes the count)");
    if (const auto friction = p.real_unit_opt("friction", "deg", degree, Range::half_open(0.0, std::numbers::pi / 2.0),
                                              "the contact friction angle during preparation"))
      sample.tan_friction = std::tan(*friction);
    sample.unit_weight = p.real_unit_opt("unit_weight", "kN_m3", 1.0e3, Range::closed(1.0, limits::unit_weight),
                                         "the unit weight γ the solid density is set to give, in N/m³");
  }
  sample.trim_above = generated
                          ? std::optional<double>(generated->trim_above)
                          : p.real_opt("trim_above", Range{}, "the level in m above which the deposit is levelled off");
  sample.growth_steps = p.integer_or("growth_steps", 20000, 1, limits::steps, "the steps of the radius growth");
  sample.layers =
      generated ? generated->layers
                : static_cast<int>(p.integer_or("layers", 5, 1, limits::layers, "the number of deposition layers"));
  core::Vec2 lo, hi;
  core::polygon_bounds(sample.fill.region, lo, hi);
  if (generated)
    sample.fill_height = generated->fill_height;
  else
    sample.fill_height = deposition ? p.real_or("fill_height", hi.y(), Range::closed(lo.y(), hi.y()),
                                                "the level in m the deposited sample fills the region to")
                                    : hi.y();
  if (const auto settle = p.table_opt("settle")) {
    sample.settle.unbalanced_force =
        settle->real_or("unbalanced_force", sample.settle.unbalanced_force, Range::positive(),
                        "the unbalanced-force ratio that ends settling");
    sample.settle.stress_tolerance =
        settle->real_or("stress_tolerance", sample.settle.stress_tolerance, Range::positive(),
                        "the relative distance of servo walls' stresses to their targets that ends settling");
    sample.settle.max_steps =
        settle->integer_or("max_steps", sample.settle.max_steps, 0, limits::steps, "the most steps of settling");
    sample.settle.check_every = settle->integer_or("check_every", sample.settle.check_every, 1, INT64_MAX,
                                                   "steps between two checks of the unbalanced force");
  }

  // Count: given, or what fills the region (below fill_height) at the porosity; for
  // compaction, what fills the region at the insertion solid fraction.
  const double fill_area = core::polygon_area_below(sample.fill.region, sample.fill_height);
  const double solid = sample.method == PreparationMethod::compaction || sample.method == PreparationMethod::none
                           ? sample.insertion_solid_fraction
                           : 1.0 - sample.porosity;
  const double derived = std::round(solid * fill_area / mean_cluster_area(sample.fill.mix));
  const auto max_count = static_cast<std::int64_t>(limits::sample_clusters);
  const char* count_what = "the number of clusters (default: what fills the region at the porosity)";
  const std::optional<std::int64_t> given = c.integer_opt("count", 1, max_count, count_what);
  if (!given && !(derived >= 1.0 && derived <= limits::sample_clusters))
    throw DeckError(sample.where + ": the region holds " + limits::text(derived) + " clusters of radius " +
                    limits::text(sample.fill.mix.radius) + " m at this porosity, not 1 to " +
                    limits::text(limits::sample_clusters) + ": the region, clusters.radius or the count is a mistake");
  sample.count = given.value_or(static_cast<std::int64_t>(derived));
  if (!given && !generated) c.integer_or("count", sample.count, 1, max_count, count_what);  // the default, resolved
  if (generated) return sample;

  const bool walls_by_default = sample.method != PreparationMethod::compaction;
  if (t.boolean_or("edge_walls", walls_by_default, "segment walls along the region's edges")) {
    const std::string name = t.string("wall_material", "the material of the walls along the region's edges");
    const int wall_material = table.find(name);
    if (wall_material < 0) throw t.error("wall_material", "unknown material '" + name + "'");
    if (table.density(wall_material) != 0.0) throw t.error("wall_material", "needs a wall material (wall = true)");
    sample.edge_wall_material = wall_material;
  }
  return sample;
}

std::vector<SampleSpec> read_samples(const DeckTable& root, const core::ContactTable& table,
                                     const core::Vec2& gravity) {
  std::vector<SampleSpec> samples;
  const auto tables = root.array_of_tables("sample");
  for (std::size_t i = 0; i < tables.size(); ++i) samples.push_back(read_sample(root, tables[i], i, table, gravity));
  // Servo walls are held while any sample but the last is prepared (they would sweep
  // through the later samples' regions), so only the last can be compacted by them.
  for (std::size_t i = 0; i + 1 < samples.size(); ++i)
    if (samples[i].method == PreparationMethod::compaction) {
      const DeckTable preparation = tables[i].table("preparation", "how the sample is made");
      throw preparation.error("method",
                              "compaction by the servo walls must be the last [[sample]]: they are held "
                              "still while the samples before it are prepared");
    }
  return samples;
}

void add_edge_walls(const std::vector<SampleSpec>& samples, core::WallStore& walls, std::int64_t& next_gid) {
  for (const SampleSpec& sample : samples) {
    if (!sample.edge_wall_material) continue;
    const auto& v = sample.fill.region.vertices;
    for (std::size_t e = 0; e < v.size(); ++e) {
      core::Wall w = core::segment_wall(next_gid++, sample.name + ".edge" + std::to_string(e), v[e],
                                        v[(e + 1) % v.size()], *sample.edge_wall_material);
      // Normal towards the inside: left of the edge for a counter-clockwise polygon.
      const core::Vec2 middle = 0.5 * (w.a + w.b);
      if (!core::polygon_contains(sample.fill.region, middle + 1e-6 * w.length * w.normal)) w.normal = -w.normal;
      walls.push_back(w);
    }
  }
}

}  // namespace geospar::io
