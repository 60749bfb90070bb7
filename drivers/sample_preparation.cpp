// The preparation procedures of soil samples and the measures that report them.
#include "drivers/sample_preparation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "core/storage/units.hpp"
#include "drivers/preparation_friction.hpp"
#include "drivers/run_loop.hpp"
#include "io/deck/deck_limits.hpp"

namespace geospar::drivers {

namespace {

constexpr double standard_gravity = 9.81;  // m/s², for a unit weight when the deck has no gravity

bool in_sample(const io::SampleSpec& sample, std::int64_t gid) {
  return gid >= sample.gid_first && gid < sample.gid_last;
}

// Area of body k (union of its discs) from its mass and its material's density, m².
double body_area(const core::SystemState& s, std::size_t k) {
  const auto d = static_cast<std::size_t>(s.bodies.disc_begin[k]);
  return s.bodies.mass[k] / s.table.density(s.discs.material[d]);
}

// Whether every servo wall's stress is within the tolerance of its target (the wall
// resultants are those of the last diagnostics: global, the same on every rank).
bool servos_on_target(const core::SystemState& s, double tolerance) {
  for (const core::Wall& w : s.walls)
    if (w.motion == core::WallMotion::servo &&
        !(std::abs(w.normal_stress() - w.servo.target_stress) <= tolerance * w.servo.target_stress))
      return false;
  return true;
}

// Holds every servo wall still for its lifetime, then gives it back its servo. A servo
// wall without contact advances at its max_speed (DESIGN §2.5): while an earlier sample
// is prepared it would sweep through the regions of the samples still to come, whose
// clusters are already placed, small, before any of them grows.
class HeldServoWalls {
 public:
  explicit HeldServoWalls(core::Engine& engine) : engine_(engine) {
    engine_.edit_walls([this](core::WallStore& walls) {
      for (std::size_t w = 0; w < walls.size(); ++w)
        if (walls[w].motion == core::WallMotion::servo) {
          held_.push_back(walls[w].gid);
          walls[w].motion = core::WallMotion::fixed;
          walls[w].velocity = core::Vec2::Zero();
        }
    });
  }
  ~HeldServoWalls() {
    engine_.edit_walls([this](core::WallStore& walls) {
      for (core::Wall& w : walls)
        if (std::find(held_.begin(), held_.end(), w.gid) != held_.end()) w.motion = core::WallMotion::servo;
    });
  }
  HeldServoWalls(const HeldServoWalls&) = delete;
  HeldServoWalls& operator=(const HeldServoWalls&) = delete;

 private:
  core::Engine& engine_;
  std::vector<std::int64_t> held_;  // wall gids (formwork may go while they are held)
};

}  // namespace

double solid_area(core::Engine& engine, const io::SampleSpec& sample, double level) {
  const core::SystemState& s = engine.state();
  core::ExactSum area;
  for (std::size_t k = 0; k < s.owned_bodies; ++k)
    if (in_sample(sample, s.bodies.gid[k]) && s.bodies.x[k].y() <= level) area.add(body_area(s, k));
  return engine.global_sum(area);
}

Settled settle(core::Engine& engine, const io::SettleCriterion& c, std::int64_t min_steps,
               const std::function<bool()>& also) {
  Settled r;
  Stage stage;
  stage.max_steps = c.max_steps;
  stage.min_steps = min_steps;
  stage.check_every = c.check_every;
  stage.until = [&] {
    r.unbalanced_force = engine.diagnostics().unbalanced_force;
    return r.unbalanced_force < c.unbalanced_force && servos_on_target(engine.state(), c.stress_tolerance) &&
           (!also || also());
  };
  const StageResult done = run_stage(engine, stage);
  r.steps = done.steps;
  r.settled = done.met;
  return r;
}

namespace {

// The lowest point of the deposit's free surface: the minimum over columns of width
// `column` of the highest disc point in each (columns with no disc are skipped, and so
// are those over an excavation's trench: its surface is the level round the trench).
double lowest_surface(core::Engine& engine, const io::SampleSpec& sample, double column) {
  const core::SystemState& s = engine.state();
  core::Vec2 lo, hi;
  core::polygon_bounds(sample.fill.region, lo, hi);
  const auto columns = static_cast<std::size_t>(std::ceil((hi.x() - lo.x()) / column));
  std::vector<double> top(std::max<std::size_t>(columns, 1), -std::numeric_limits<double>::infinity());
  std::vector<bool> over_trench(top.size(), false);
  if (sample.excavation) {
    core::Vec2 trench_lo, trench_hi;
    core::polygon_bounds(sample.excavation->trench, trench_lo, trench_hi);
    for (std::size_t c = 0; c < top.size(); ++c) {
      const double x0 = lo.x() + static_cast<double>(c) * column;
      over_trench[c] = x0 < trench_hi.x() && x0 + column > trench_lo.x();
    }
  }
  for (std::size_t d = 0; d < s.owned_discs(); ++d) {
    if (!in_sample(sample, s.bodies.gid[static_cast<std::size_t>(s.discs.body[d])])) continue;
    const double c = std::clamp((s.discs.x[d].x() - lo.x()) / column, 0.0, static_cast<double>(top.size() - 1));
    double& t = top[static_cast<std::size_t>(c)];
    t = std::max(t, s.discs.x[d].y() + s.discs.radius[d]);
  }
  engine.global_max(top);
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < top.size(); ++c)
    if (top[c] > -std::numeric_limits<double>::infinity() && !over_trench[c]) lowest = std::min(lowest, top[c]);
  return lowest;
}

// ---- procedures ----

std::int64_t grow(core::Engine& engine, io::SampleSpec& sample) {
  // The factor F on every length that brings the placed solid area A to (1 − n)·region:
  // A·F² = (1 − n)·A_region; f = F^(1/N) per step, the last step taking the remainder.
  const double area = solid_area(engine, sample);
  const double total = std::sqrt((1.0 - sample.porosity) * core::polygon_area(sample.fill.region) / area);
  const double per_step = std::pow(total, 1.0 / static_cast<double>(sample.growth_steps));
  double grown = 1.0;
  Stage stage;
  stage.max_steps = sample.growth_steps;
  stage.before_step = [&](std::int64_t done) {
    const double f = done + 1 < sample.growth_steps ? per_step : total / grown;
    engine.scale_bodies(f, sample.gid_first, sample.gid_last);
    grown *= f;
  };
  run_stage(engine, stage);
  return sample.growth_steps;
}

// Steps a grain needs to fall from `height` onto the deposit under gravity, × 1.5:
// the unbalanced-force ratio alone can be small while a few grains are in the air
// above a deep deposit with large contact forces.
std::int64_t fall_steps(const core::SystemState& s, double height) {
  const double g = s.params.gravity.norm();
  if (!(g > 0.0) || !(height > 0.0)) return 0;
  const double steps = std::ceil(1.5 * std::sqrt(2.0 * height / g) / s.params.dt);
  return static_cast<std::int64_t>(std::min(steps, static_cast<double>(io::limits::steps)));  // ≥ any max_steps
}

std::int64_t deposit(core::Engine& engine, io::SampleSpec& sample) {
  // Layer 0 was placed with the deck (unless the sample waited for others); each further
  // layer goes into a band starting a quarter of the small radius above the deposit's
  // top, once the deposit has settled.
  core::Vec2 lo, hi;
  core::polygon_bounds(sample.fill.region, lo, hi);
  std::int64_t steps = 0, placed = 0;
  int first = 0;
  if (sample.first_layer_placed) {
    const double layer0_top = engine.top_of_bodies(sample.gid_first, sample.gid_last);
    steps = settle(engine, sample.settle, fall_steps(engine.state(), layer0_top - lo.y())).steps;
    placed = io::layer_count(sample, 0);
    first = 1;
  }
  for (int layer = first; layer < sample.layers; ++layer) {
    // No deposit of its own yet: from the region's bottom.
    const double top = layer == 0 ? lo.y() : engine.top_of_bodies(sample.gid_first, sample.gid_last);
    const double bottom =
        layer == 0 ? -std::numeric_limits<double>::infinity() : top + 0.25 * sample.fill.mix.radius * sample.fill.scale;
    core::SystemState incoming;
    incoming.table = engine.state().table;
    const std::int64_t wanted = io::layer_count(sample, layer);
    const io::LayerFill filled =
        io::fill_layer(sample, layer, bottom, placed, incoming.table, incoming.bodies, incoming.discs);
    const std::int64_t got = filled.placed;
    if (got < wanted) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "%s: deposition layer %d: only %lld of %lld clusters found room above the deposit (top at %.4g m): "
                    "extend the region upward, or lower the count or the fill_height",
                    sample.path.c_str(), layer, static_cast<long long>(got), static_cast<long long>(wanted), top);
      throw std::invalid_argument(msg);
    }
    engine.add_bodies(incoming);
    placed += wanted;
    steps += settle(engine, sample.settle, fall_steps(engine.state(), filled.band_top - top)).steps;
  }
  return steps;
}

std::int64_t no_densification(core::Engine&, io::SampleSpec&) { return 0; }

// ---- measuring windows of the porosity (area, and the solid area of the bodies in it) ----

struct Window {
  double area = 0.0;                                            // m²
  double solid = 0.0;                                           // m²
  core::Vec2 lo = core::Vec2::Zero(), hi = core::Vec2::Zero();  // disc_bounds: the box
};

Window whole_region(core::Engine& engine, const io::SampleSpec& sample) {
  return {core::polygon_area(sample.fill.region), solid_area(engine, sample)};
}

// Below the lowest point of the free surface minus two large-cluster diameters; a
// levelled deposit (trim_above): all of it in the region below its level.
Window below_surface(core::Engine& engine, const io::SampleSpec& sample) {
  if (sample.trim_above)
    return {core::polygon_area_below(sample.fill.region, *sample.trim_above), solid_area(engine, sample)};
  const core::ClusterShape large = core::cluster_shape(sample.fill.mix, true, sample.fill.scale);
  const double level = lowest_surface(engine, sample, 4.0 * large.r1) - 4.0 * large.r1;
  return {core::polygon_area_below(sample.fill.region, level), solid_area(engine, sample, level)};
}

// The bounding box of the sample's discs (the box its walls closed to).
Window disc_bounds(core::Engine& engine, const io::SampleSpec& sample) {
  const core::SystemState& s = engine.state();
  core::Vec2 lo = core::Vec2::Constant(std::numeric_limits<double>::infinity());
  core::Vec2 hi = -lo;
  for (std::size_t d = 0; d < s.owned_discs(); ++d) {
    if (!in_sample(sample, s.bodies.gid[static_cast<std::size_t>(s.discs.body[d])])) continue;
    lo = lo.cwiseMin(s.discs.x[d] - core::Vec2::Constant(s.discs.radius[d]));
    hi = hi.cwiseMax(s.discs.x[d] + core::Vec2::Constant(s.discs.radius[d]));
  }
  lo = core::Vec2(engine.global_min(lo.x()), engine.global_min(lo.y()));
  hi = core::Vec2(engine.global_max(hi.x()), engine.global_max(hi.y()));
  return {(hi.x() - lo.x()) * (hi.y() - lo.y()), solid_area(engine, sample), lo, hi};
}

}  // namespace

BulkPorosity bulk_porosity(core::Engine& engine, const io::SampleSpec& sample, double y_lo, double y_hi) {
  const core::SystemState& s = engine.state();
  // The measuring window: the box the walls closed to (compaction), else the region
  // below the levelled surface, or below the lowest point of the free surface.
  core::Polygon window = sample.fill.region;
  double top = std::numeric_limits<double>::infinity();
  const core::ClusterShape large = core::cluster_shape(sample.fill.mix, true, sample.fill.scale);
  if (sample.method == io::PreparationMethod::compaction) {
    const Window box = disc_bounds(engine, sample);
    window.vertices = {box.lo, {box.hi.x(), box.lo.y()}, box.hi, {box.lo.x(), box.hi.y()}};
  } else if (sample.method == io::PreparationMethod::deposition) {
    top = lowest_surface(engine, sample, 4.0 * large.r1);  // of a levelled deposit: at most its level
  }
  const double margin = 2.0 * large.r1;
  const double h = 0.25 * sample.fill.mix.radius * sample.fill.scale;
  y_lo = y_lo + margin;
  y_hi = std::min(y_hi, top) - margin;
  core::Vec2 lo, hi;
  core::polygon_bounds(window, lo, hi);
  lo.y() = std::max(lo.y(), y_lo);
  hi.y() = std::min(hi.y(), y_hi);
  BulkPorosity bulk;
  if (!(hi.x() > lo.x() && hi.y() > lo.y())) return bulk;
  const auto nx = static_cast<std::size_t>(std::ceil((hi.x() - lo.x()) / h));
  const auto ny = static_cast<std::size_t>(std::ceil((hi.y() - lo.y()) / h));
  const auto point = [&](std::size_t i, std::size_t j) {
    return core::Vec2(lo.x() + (static_cast<double>(i) + 0.5) * h, lo.y() + (static_cast<double>(j) + 0.5) * h);
  };
  const auto first = [&](double v, double origin, std::size_t n) {  // the grid row or column holding v, in [0, n]
    return static_cast<std::size_t>(std::clamp(std::floor((v - origin) / h), 0.0, static_cast<double>(n)));
  };
  std::vector<double> covered(nx * ny, 0.0);  // 1 where a disc (of any sample) covers the point
  for (std::size_t d = 0; d < s.owned_discs(); ++d) {
    const core::Vec2& c = s.discs.x[d];
    const double r = s.discs.radius[d];
    for (std::size_t j = first(c.y() - r, lo.y(), ny); j < first(c.y() + r, lo.y(), ny) + 1 && j < ny; ++j)
      for (std::size_t i = first(c.x() - r, lo.x(), nx); i < first(c.x() + r, lo.x(), nx) + 1 && i < nx; ++i)
        if ((point(i, j) - c).squaredNorm() < r * r) covered[j * nx + i] = 1.0;
  }
  engine.global_max(covered);
  std::int64_t inside = 0, solid = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const core::Vec2 p = point(i, j);
      if (p.y() > y_hi || !core::polygon_contains(window, p) || core::distance_to_boundary(window, p) < margin)
        continue;
      ++inside;
      solid += covered[j * nx + i] > 0.0 ? 1 : 0;
    }
  if (inside == 0) return bulk;
  bulk.area = static_cast<double>(inside) * h * h;
  bulk.porosity = 1.0 - static_cast<double>(solid) / static_cast<double>(inside);
  return bulk;
}

namespace {

struct Procedure {
  io::PreparationMethod method;
  std::int64_t (*densify)(core::Engine&, io::SampleSpec&);  // returns the steps it took
  Window (*window)(core::Engine&, const io::SampleSpec&);   // where its porosity is measured
};

constexpr std::array<Procedure, 4> procedures = {{{io::PreparationMethod::radius_growth, grow, whole_region},
                                                  {io::PreparationMethod::deposition, deposit, below_surface},
                                                  {io::PreparationMethod::compaction, no_densification, disc_bounds},
                                                  {io::PreparationMethod::none, no_densification, whole_region}}};

const Procedure& procedure(io::PreparationMethod method) {
  for (const Procedure& p : procedures)
    if (p.method == method) return p;
  throw std::logic_error("preparation method without a procedure: " + io::method_keyword(method));
}

}  // namespace

void warn_porosity(const std::string& deposit, double porosity, double target) {
  if (std::abs(porosity - target) <= io::porosity_tolerance) return;
  std::printf("geospar: warning: %s has bulk porosity %.4f, %+.4f from its soil's %.4f (tolerance ±%.3f)\n",
              deposit.c_str(), porosity, porosity - target, target, io::porosity_tolerance);
}

core::ContactTable with_friction(const core::ContactTable& table, int material, double tan_friction) {
  core::ContactTable changed = table;
  for (int other = 0; other < table.count(); ++other) {
    // Grain–grain pairs only: walls keep their own friction (frictionless biaxial walls stay so).
    if (!table.has_pair(material, other) || table.density(other) == 0.0) continue;
    core::ContactParams p = table(material, other);
    p.tan_friction = tan_friction;
    changed.set_pair(material, other, p);
  }
  return changed;
}

core::ContactTable preparing_table(const core::ContactTable& table, int material, double tan_friction, int& preparing) {
  core::ContactTable t = table;
  preparing = t.add_material(table.name(material) + ".preparing", table.density(material));
  for (int other = 0; other < table.count(); ++other)
    if (table.has_pair(material, other)) t.set_pair(preparing, other, table(material, other));
  t.set_pair(preparing, preparing, table(material, material));
  return with_friction(t, preparing, tan_friction);
}

double measure_porosity(core::Engine& engine, const io::SampleSpec& sample, double* window_area) {
  const Window w = procedure(sample.method).window(engine, sample);
  if (window_area) *window_area = w.area;
  return w.area > 0.0 ? 1.0 - w.solid / w.area : 1.0;
}

namespace {

// One preparation of `sample` from the engine's state now, at the preparation friction
// tan_friction (none: the contact table's): densify, settle, level off, settle again.
// A soil's sample (`own_material`) is prepared as a material of its own, so that what was
// prepared before it keeps its contact friction; other samples lower the friction of
// their material's pairs. The table and the sample's material are the deck's afterwards.
struct Prepared {
  std::int64_t clusters = 0;
  std::int64_t steps = 0;
  Settled settled;
};
Prepared densify_and_level(core::Engine& engine, io::SampleSpec& sample, std::optional<double> tan_friction,
                           bool own_material) {
  const int material = sample.fill.material;
  const core::ContactTable table = engine.state().table;
  if (own_material) {
    int preparing = -1;
    engine.set_contact_table(preparing_table(table, material, *tan_friction, preparing));
    engine.set_disc_material(preparing, sample.gid_first, sample.gid_last);
    sample.fill.material = preparing;
  } else if (tan_friction) {
    engine.set_contact_table(with_friction(table, material, *tan_friction));
  }
  Prepared p;
  p.clusters = sample.count;
  p.steps = procedure(sample.method).densify(engine, sample);
  p.settled = settle(engine, sample.settle);
  p.steps += p.settled.steps;
  // A soil's grains take their contact friction before the deposit is levelled: scraped
  // at the preparation friction, a deposit would flow into the gaps the removed grains
  // leave and settle below its level.
  if (own_material) {
    engine.set_disc_material(material, sample.gid_first, sample.gid_last);
    sample.fill.material = material;
    engine.set_contact_table(table);
  }
  if (sample.trim_above) {  // level off the deposit, then let it settle again
    const double level = *sample.trim_above;
    p.clusters -= engine.remove_bodies(sample.gid_first, sample.gid_last,
                                       [level](const core::Vec2& c, double r) { return c.y() + r > level; });
    p.settled = settle(engine, sample.settle);
    p.steps += p.settled.steps;
  }
  if (!own_material) engine.set_contact_table(table);
  return p;
}

// A soil's deposit or servo-compacted sample at the friction that gives its porosity
// (preparation_friction.hpp): prepared from the same start at each friction the search
// proposes, until its bulk porosity is within half the tolerance (the deposits made on a
// deposit later compact it a little; the other half is theirs) or sample.friction_trials
// preparations were made; the nearest is kept (its state restored when it was not the
// last: Engine::restore continues it bit for bit). `r` gets its friction and the number
// of preparations made; `talk` prints a line per preparation.
constexpr double search_tolerance = 0.5 * io::porosity_tolerance;
Prepared search_friction(core::Engine& engine, io::SampleSpec& sample, PreparationReport& r, bool talk) {
  const double target = *sample.target_porosity;
  const core::SystemState start = engine.state();
  const int material = sample.fill.material;
  const double cap = std::atan(engine.state().table(material, material).tan_friction);
  std::vector<FrictionTrial> trials;
  double friction = std::atan(*sample.tan_friction);
  Prepared p;
  std::optional<core::SystemState> nearest_state;  // of the nearest trial so far, when a later one is made
  Prepared nearest_prepared;
  while (true) {
    p = densify_and_level(engine, sample, std::tan(friction), true);
    const BulkPorosity bulk = bulk_porosity(engine, sample);
    trials.push_back({friction, bulk.porosity});
    if (talk)
      std::printf(
          "geospar prepare: sample=%s trial=%zu preparation_friction_deg=%.4g bulk_porosity=%.4f "
          "target_porosity=%.4f steps=%lld\n",
          sample.name.c_str(), trials.size(), friction / units::degree, bulk.porosity, target,
          static_cast<long long>(p.steps));
    // No bulk to measure (a deposit thinner than its edge bands): nothing to search on.
    if (bulk.area == 0.0 || std::abs(bulk.porosity - target) <= search_tolerance) break;
    std::optional<double> next;
    if (static_cast<int>(trials.size()) < sample.friction_trials) next = next_friction(trials, target, cap);
    const FrictionTrial& nearest = best_trial(trials, target);
    if (!next) {  // no trial left: the nearest kept
      if (&nearest != &trials.back()) {
        engine.restore(*nearest_state);
        p = nearest_prepared;
      }
      r.preparation_friction = nearest.friction;
      break;
    }
    if (&nearest == &trials.back()) {
      nearest_state = engine.state();
      nearest_prepared = p;
    }
    friction = *next;
    engine.restore(start);
  }
  if (!r.preparation_friction) r.preparation_friction = trials.back().friction;
  r.friction_trials = static_cast<int>(trials.size());
  return p;
}

// Digs the sample's trench (SampleSpec::excavation): takes away its discs that overlap
// the trench, so that a cluster straddling the face keeps its disc outside it (a face cut
// through whole clusters would keep their holes, up to a cluster long, behind the
// formwork); the sample lies in the excavated region from then on.
core::CutCount excavate(core::Engine& engine, io::SampleSpec& sample) {
  const core::Polygon& trench = sample.excavation->trench;
  const core::CutCount count =
      engine.cut_bodies(sample.gid_first, sample.gid_last, [&trench](const core::Vec2& c, double r) {
        return core::polygon_contains(trench, c) || core::distance_to_boundary(trench, c) < r;
      });
  sample.fill.region = sample.excavation->region;
  return count;
}

// The line of a prepared sample (rank 0), and a warning for a bulk porosity off the soil's.
void print_report(const PreparationReport& r, io::PreparationMethod method) {
  char state[192] = "";
  if (r.target_porosity)
    std::snprintf(state, sizeof state, " bulk_porosity=%.4f target_porosity=%.4f preparation_friction_deg=%.4g %s=%d",
                  *r.bulk_porosity, *r.target_porosity, *r.preparation_friction / units::degree, trials_key(method),
                  r.friction_trials);
  if (r.excavated > 0 || r.cut > 0)
    std::snprintf(state + std::strlen(state), sizeof state - std::strlen(state), " excavated=%lld cut=%lld",
                  static_cast<long long>(r.excavated), static_cast<long long>(r.cut));
  std::printf(
      "geospar prepare: sample=%s method=%s clusters=%lld porosity=%.4f%s unit_weight_kN_per_m3=%.3f "
      "density_kg_per_m3=%.1f steps=%lld unbalanced_force=%.3g settled=%s\n",
      r.name.c_str(), r.method.c_str(), static_cast<long long>(r.clusters), r.porosity, state, r.unit_weight * 1e-3,
      r.density, static_cast<long long>(r.steps), r.unbalanced_force, r.settled ? "yes" : "no");
  if (r.target_porosity) warn_porosity(r.name, *r.bulk_porosity, *r.target_porosity);
}

// A sample's preparation, its report; then what waited for it.
PreparationReport prepare_sample(core::Engine& engine, std::vector<io::SampleSpec>& samples, std::size_t index,
                                 bool talk) {
  io::SampleSpec& sample = samples[index];
  const core::SystemState& s = engine.state();
  const double g = s.params.gravity.norm() > 0.0 ? s.params.gravity.norm() : standard_gravity;
  // Servo walls load the last sample's preparation only (and the run after it).
  std::optional<HeldServoWalls> held;
  if (index + 1 < samples.size()) held.emplace(engine);
  PreparationReport r;
  r.name = sample.name;
  r.method = io::method_keyword(sample.method);
  const int material = sample.fill.material;
  const bool own_material = sample.tan_friction && sample.target_porosity;
  const Prepared prepared = own_material && sample.friction_trials > 1
                                ? search_friction(engine, sample, r, talk)
                                : densify_and_level(engine, sample, sample.tan_friction, own_material);
  if (sample.target_porosity && !r.preparation_friction)
    r.preparation_friction = std::atan(sample.tan_friction.value_or(s.table(material, material).tan_friction));
  r.clusters = prepared.clusters;
  r.steps = prepared.steps;
  const Settled& settled = prepared.settled;
  r.unbalanced_force = settled.unbalanced_force;
  r.settled = settled.settled;
  r.porosity = measure_porosity(engine, sample, &r.window_area);
  if (!(r.porosity < 1.0))  // the same on every rank: the sums are global
    throw std::invalid_argument(sample.path + ": no clusters in the window that measures the porosity (area " +
                                std::to_string(r.window_area) + " m²): the sample is too thin for its clusters");
  // ρs = γ / (g·(1 − n)) (DESIGN §2.1): masses follow, the geometry does not.
  r.density = s.table.density(material);
  if (sample.unit_weight) {
    const double density = *sample.unit_weight / (g * (1.0 - r.porosity));
    engine.set_density(material, density, sample.gid_first, sample.gid_last);
    r.density = density;
  }
  r.unit_weight = r.density * g * (1.0 - r.porosity);
  if (sample.target_porosity) {
    r.target_porosity = sample.target_porosity;
    r.bulk_porosity = bulk_porosity(engine, sample).porosity;
  }
  // Measured on the levelled deposit; then its trench is dug.
  if (sample.excavation) {
    const core::CutCount dug = excavate(engine, sample);
    r.excavated = dug.removed;
    r.cut = dug.cut;
    r.clusters -= r.excavated;
  }
  if (talk) print_report(r, sample.method);
  r.gid_first = sample.gid_first;
  r.gid_last = sample.gid_last;
  // What waited for this sample: the walls that hold its excavation's faces are placed,
  // its formwork goes, the sheets laid on it are laid.
  engine.place_walls(sample.name);
  engine.remove_formwork(sample.name);
  // A sheet laid on a soil's levelled deposit rests on it while the next is made: held
  // above the grains at the level, it would carry the next deposit and sag into the
  // rough levelled surface when freed, loosening what lies on it. Its nodes over the
  // deposit's excavation (a trench's lip) rest on no grains: they stay held until the
  // deposit that fills it is levelled (its sheet_ground the trench).
  engine.lay_sheets(sample.name);
  if (own_material && sample.trim_above)
    engine.release_laid_nodes_over(sample.sheet_ground ? *sample.sheet_ground
                                   : sample.excavation ? sample.excavation->region
                                                       : sample.fill.region,
                                   *sample.trim_above);
  return r;
}

// Every field of a report, in one order, for `visit(field)` (write_reports, read_reports).
template <class Report, class Visit>
void visit_report(Report& r, Visit&& visit) {
  visit(r.name);
  visit(r.method);
  visit(r.clusters);
  visit(r.porosity);
  visit(r.bulk_porosity);
  visit(r.target_porosity);
  visit(r.preparation_friction);
  visit(r.friction_trials);
  visit(r.excavated);
  visit(r.cut);
  visit(r.gid_first);
  visit(r.gid_last);
  visit(r.window_area);
  visit(r.density);
  visit(r.unit_weight);
  visit(r.steps);
  visit(r.unbalanced_force);
  visit(r.settled);
}

}  // namespace

const char* trials_key(io::PreparationMethod method) {
  return method == io::PreparationMethod::compaction ? "compactions" : "deposits";
}

std::vector<PreparationReport> prepare_samples(core::Engine& engine, std::vector<io::SampleSpec>& samples, bool talk,
                                               std::vector<PreparationReport> prepared,
                                               const SampleBoundary& after_sample) {
  if (prepared.size() > samples.size())
    throw std::invalid_argument("prepare_samples: more samples prepared than the deck has");
  for (std::size_t k = 0; k < prepared.size(); ++k)
    if (samples[k].excavation) samples[k].fill.region = samples[k].excavation->region;
  for (std::size_t k = prepared.size(); k < samples.size(); ++k) {
    prepared.push_back(prepare_sample(engine, samples, k, talk));
    if (after_sample && after_sample(prepared)) break;
  }
  return prepared;
}

void write_reports(core::ByteWriter& out, const std::vector<PreparationReport>& reports) {
  out.put(static_cast<std::uint64_t>(reports.size()));
  for (const PreparationReport& r : reports) visit_report(r, [&out](const auto& field) { out.put(field); });
}

std::vector<PreparationReport> read_reports(core::ByteReader& in) {
  const auto count = in.get<std::uint64_t>();
  if (count > in.left()) in.fail("more sample reports than bytes");
  std::vector<PreparationReport> reports(static_cast<std::size_t>(count));
  for (PreparationReport& r : reports) visit_report(r, [&in](auto& field) { in.get(field); });
  return reports;
}

}  // namespace geospar::drivers
