// geospar pullout DECK (deck kind "pullout"; the paper's §3): the anchorage geometry
// expanded into box, soil and sheet (io/deck/pullout_deck.hpp) → foundation deposited in
// layers and levelled → trench dug, its faces held by formwork → sheet laid → the
// trench's backfill deposited and levelled at s → the cover deposited and levelled →
// formwork out, sheet released, equilibrium (the floor carrying the soil's weight) →
// cohesion → head pulled at constant speed until the peak of T is passed (or to the
// displacement cap). Reports the tension–displacement curve, T_peak (the largest moving
// mean of T over a window of head displacement) beside the raw T_max, what ended the
// pull, the frictional limit-equilibrium estimate (core/anchorage/anchorage_capacity.hpp),
// and the mechanisms at T_peak (core/anchorage/anchorage_mechanisms.hpp) with that estimate
// restated from them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/anchorage/anchorage_capacity.hpp"
#include "core/diagnostics/peak_passed.hpp"
#include "core/diagnostics/peak_window_means.hpp"
#include "core/sheets/element_forces.hpp"
#include "drivers/commands.hpp"
#include "drivers/pullout_mechanisms.hpp"
#include "drivers/run_loop.hpp"
#include "drivers/run_support.hpp"
#include "io/deck/pullout_deck.hpp"
#include "io/output/exact_number.hpp"
#include "io/output/output_file.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/mpi/errors.hpp"

namespace geospar::drivers {

namespace {

// The pull's keys that only the equilibrium, the pull and its outputs read (after_preparation
// and the loop), left out of its preparation's key (prepared_store.hpp): a pull-out that
// differs from a stored one only in them restores its samples. The head's speed, angle
// and guide are not among them: the sheet in the prepared state has them.
const std::vector<std::string> pull_keys_after_preparation = {
    "pull.max_displacement", "pull.profile_displacements", "pull.local_damping", "pull.equilibrium", "pull.peak_window",
    "pull.peak_drop",        "pull.peak_drop_distance"};

const PreparationReport& report_of(const PreparedRun& run, const char* name) {
  for (const PreparationReport& r : run.prepared)
    if (r.name == name) return r;
  throw std::logic_error(std::string("pull-out: no sample '") + name + "'");
}

// Lowers the surcharge plate onto the highest grain of the cover and sets it to hold q
// by its servo from then on. Collective (the height is a global maximum).
void lower_surcharge_plate(PreparedRun& run, const core::ServoParams& servo) {
  core::Engine& engine = *run.engine;
  const core::SystemState& s = engine.state();
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.owned_discs(); ++i) top = std::max(top, s.discs.x[i].y() + s.discs.radius[i]);
  top = engine.global_max(top);
  bool found = false;
  engine.edit_walls([&](core::WallStore& walls) {
    for (core::Wall& w : walls)
      if (w.name == io::pullout_surcharge && !found) {
        w.a = core::Vec2(w.a.x(), top);
        w.motion = core::WallMotion::servo;
        w.servo = servo;
        found = true;
      }
  });
  if (!found) throw std::logic_error("pull-out: no surcharge wall");
}

// The vertical balance of the soil at equilibrium: the floor's load against the soil's
// weight Σ m·|g| and the surcharge plate's. The box's side walls are frictionless, so
// the difference is carried by the sheet (through its held nodes) and the grains'
// residual inertia. Collective.
struct VerticalBalance {
  double weight = 0.0;     // N/m
  double surcharge = 0.0;  // the plate's downward force, N/m
  double floor = 0.0;      // the floor's upward force, N/m
  double floor_share() const { return floor / (weight + surcharge); }
};

constexpr double floor_share_tolerance = 0.01;  // of the floor share at equilibrium

VerticalBalance vertical_balance(const core::Engine& engine) {
  const core::SystemState& s = engine.state();
  core::ExactSum mass;
  for (std::size_t k = 0; k < s.owned_bodies; ++k) mass.add(s.bodies.mass[k]);
  VerticalBalance b;
  b.weight = engine.global_sum(mass) * -s.params.gravity.y();
  for (const core::Wall& w : s.walls) {
    if (w.name == io::pullout_floor) b.floor = -w.force.y();
    if (w.name == io::pullout_surcharge && w.motion == core::WallMotion::servo) b.surcharge = w.force.y();
  }
  return b;
}

// The soil's state where it is pulled through: the bulk porosity (bulk_porosity) of each
// deposit at equilibrium — the foundation (round its trench), the trench's backfill (an L
// or a V) and the cover. Empty without a soil state ([soils.<material>]); a deposit
// without bulk is left out. Collective.
struct ZonePorosity {
  std::string zone;  // the sample's name, "cover" for the backfill over the sheet
  double porosity;
  double target;  // the soil's
};

std::vector<ZonePorosity> soil_zones(PreparedRun& run) {
  std::vector<ZonePorosity> zones;
  if (!run.samples.front().target_porosity) return zones;
  for (const io::SampleSpec& sample : run.samples) {
    const BulkPorosity b = bulk_porosity(*run.engine, sample);
    if (b.area > 0.0)
      zones.push_back({sample.name == io::pullout_backfill ? "cover" : sample.name, b.porosity,
                       *run.samples.front().target_porosity});
  }
  return zones;
}

// What the pull and its report keep of the preparation, in a checkpoint's driver stream
// (after write_run_values) and read back on a restart. read_preparation throws
// io::CheckpointError for a stream that does not read back.
void write_preparation(core::ByteWriter& out, std::int64_t equilibrium_steps, bool equilibrium_reached,
                       const VerticalBalance& balance, const std::vector<ZonePorosity>& zones,
                       double preparation_damping, double unit_weight, double tan_delta) {
  out.put(equilibrium_steps);
  out.put(static_cast<std::uint8_t>(equilibrium_reached));
  out.put(balance.weight);
  out.put(balance.surcharge);
  out.put(balance.floor);
  out.put(static_cast<std::uint64_t>(zones.size()));
  for (const ZonePorosity& z : zones) {
    out.put(z.zone);
    out.put(z.porosity);
    out.put(z.target);
  }
  out.put(preparation_damping);
  out.put(unit_weight);
  out.put(tan_delta);
}

void read_preparation(core::ByteReader& in, std::int64_t& equilibrium_steps, bool& equilibrium_reached,
                      VerticalBalance& balance, std::vector<ZonePorosity>& zones, double& preparation_damping,
                      double& unit_weight, double& tan_delta) {
  try {
    in.get(equilibrium_steps);
    equilibrium_reached = in.get<std::uint8_t>() != 0;
    in.get(balance.weight);
    in.get(balance.surcharge);
    in.get(balance.floor);
    const auto count = in.get<std::uint64_t>();
    if (count > in.left()) in.fail("more zones than bytes");
    zones.resize(static_cast<std::size_t>(count));
    for (ZonePorosity& z : zones) {
      in.get(z.zone);
      in.get(z.porosity);
      in.get(z.target);
    }
    in.get(preparation_damping);
    in.get(unit_weight);
    in.get(tan_delta);
  } catch (const core::ArchiveError& e) {
    throw io::CheckpointError(e.what());
  }
}

// The pull's answer, read from its moving mean: T_peak (the raw T_max when the pull ended
// before one window of head displacement) beside T_max, and what ended the pull.
struct PullPeak {
  double t_peak = 0.0, u_at_t_peak = 0.0;  // N/m; m, the middle of T_peak's window
  double t_max = 0.0, u_at_t_max = 0.0;    // N/m, m: the largest T of a row
  bool full_window = false;                // T_peak a mean over a whole window
  bool peak_passed = false;                // the criterion ended the pull (else the cap)
  double pulled = 0.0;                     // m: the head's displacement along the pull at the end
};

PullPeak pull_peak(const core::PeakPassed& criterion) {
  const core::MovingMeanPeak& p = criterion.peak();
  PullPeak r;
  r.full_window = p.has_peak();
  r.t_peak = r.full_window ? p.peak() : p.raw_peak();
  r.u_at_t_peak = r.full_window ? p.peak_x() : p.raw_peak_x();
  r.t_max = p.raw_peak();
  r.u_at_t_max = p.raw_peak_x();
  r.peak_passed = criterion.passed();
  r.pulled = p.last_x();
  return r;
}

}  // namespace

int pullout(const RunOptions& options, const parallel::Communicator& mpi, PulloutResult* result) {
  std::optional<io::Deck> deck;
  if (const int status = collective_status(options, mpi, [&] { return deck.emplace(open_deck(options)), 0; });
      status != 0)
    return status;
  return pullout(options, mpi, *deck, result);
}

int pullout(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& deck, PulloutResult* result) {
  io::PulloutSpec spec;
  std::int64_t equilibrium_steps = 0;
  bool equilibrium_reached = false;
  double preparation_damping = 0.0;  // [physics] local_damping: deposits, backfill, equilibrium
  VerticalBalance balance;
  std::vector<ZonePorosity> zones;
  RunHooks hooks;
  hooks.check_deck = io::refuse_own_tables;
  hooks.read_deck = [&spec](const io::DeckTable& root, io::RunSpec& run) { spec = io::expand_pullout(root, run); };
  // The formwork is out: the sheet takes its place under the soil, its head guided (clamped with
  // pull.free_across = false) until the pull.
  hooks.after_preparation = [&](PreparedRun& run) {
    run.engine->release_held_nodes();
    if (spec.surcharge) lower_surcharge_plate(run, *spec.surcharge);
    // At rest: the unbalanced-force ratio is small while the soil still settles slowly,
    // so equilibrium also asks the floor to carry the soil's weight and the surcharge.
    const Settled settled = settle(*run.engine, spec.equilibrium, 0, [&run] {
      return std::abs(vertical_balance(*run.engine).floor_share() - 1.0) <= floor_share_tolerance;
    });
    equilibrium_steps = settled.steps;
    equilibrium_reached = settled.settled;
    balance = vertical_balance(*run.engine);
    zones = soil_zones(run);
    preparation_damping = run.engine->state().params.local_damping;
    if (spec.pull_damping) run.engine->set_local_damping(*spec.pull_damping);
  };
  io::RunSpec run_spec;
  std::string resolved, preparation_deck;
  if (const int status = collective_status(options, mpi,
                                           [&] {
                                             run_spec = read_run_spec(deck, "pullout", hooks);
                                             resolved = deck.resolved_toml();
                                             preparation_deck =
                                                 preparation_deck_text(deck, pull_keys_after_preparation);
                                             return 0;
                                           });
      status != 0)
    return status;
  PreparedRun run;
  if (const int status = prepare_run(options, mpi, run_spec, resolved, preparation_deck, hooks, run);
      status != 0 || options.check)
    return status;
  core::Engine& engine = *run.engine;
  const core::SystemState& system = engine.state();
  const bool talk = mpi.rank() == 0 && !options.quiet;

  // ---- the analytic estimate, from the backfill's unit weight and the interface friction ----
  double unit_weight = 0.0, tan_delta = 0.0;
  if (run.resume) {
    if (const int status = collective_status(options, mpi,
                                             [&] {
                                               read_preparation(*run.resume, equilibrium_steps, equilibrium_reached,
                                                                balance, zones, preparation_damping, unit_weight,
                                                                tan_delta);
                                               return 0;
                                             });
        status != 0)
      return status;
  } else {
    unit_weight = report_of(run, io::pullout_backfill).unit_weight;
    const int soil = run.samples.back().fill.material;
    tan_delta = system.table(soil, system.sheets.chains.front().material).tan_friction;
  }
  core::ByteWriter prefix;
  write_run_values(prefix, run);
  write_preparation(prefix, equilibrium_steps, equilibrium_reached, balance, zones, preparation_damping, unit_weight,
                    tan_delta);
  const double surcharge = spec.surcharge ? spec.surcharge->target_stress : 0.0;
  const core::SoilStresses stresses{unit_weight, surcharge, spec.soil_friction.value_or(0.0)};
  const core::AnchorageCapacity analytic =
      core::anchorage_capacity(spec.geometry, stresses, tan_delta, spec.head_angle);

  const double dt = system.params.dt;
  const auto pull_steps = static_cast<std::int64_t>(std::ceil(spec.max_displacement / (spec.speed * dt)));
  const std::int64_t last_step = run.prepare_steps + (options.steps ? *options.steps : pull_steps);
  print_banner(run, mpi, talk);
  if (talk)
    std::printf(
        "geospar pullout: %s anchorage, L = %.3g m, H = %.3g m, D = %.3g m, B = %.3g m; equilibrium %s "
        "after %lld steps; surcharge %.4g kPa; pull at %.4g m/s until the peak is passed (the moving mean over "
        "%.4g m %.3g %% below T_peak over %.4g m), at most to %.4g m (%lld steps), local damping %g\n",
        core::anchorage_keyword(spec.geometry.shape).c_str(), spec.geometry.runout_length, spec.geometry.cover_height,
        spec.geometry.has_trench() ? spec.geometry.trench_depth : 0.0,
        spec.geometry.has_trench() ? spec.geometry.trench_width : 0.0, equilibrium_reached ? "reached" : "NOT reached",
        static_cast<long long>(equilibrium_steps), surcharge * 1e-3, spec.speed, spec.peak.window,
        100.0 * spec.peak.margin, spec.peak.distance, spec.max_displacement, static_cast<long long>(pull_steps),
        system.params.local_damping);
  if (talk)
    std::printf(
        "geospar pullout: at equilibrium the floor carries %.4g kN/m of the soil's weight %.4g kN/m and the "
        "surcharge's %.4g kN/m: floor_share=%.4f (the rest: the sheet's held nodes and the grains' inertia)\n",
        balance.floor * 1e-3, balance.weight * 1e-3, balance.surcharge * 1e-3, balance.floor_share());

  if (talk && !zones.empty()) {
    const double target = zones.front().target;
    std::printf("geospar pullout: the soil at equilibrium, bulk porosity (the soil's %.4f):", target);
    for (const ZonePorosity& z : zones) std::printf(" %s=%.4f", z.zone.c_str(), z.porosity);
    std::printf("\n");
    for (const ZonePorosity& z : zones) warn_porosity(z.zone, z.porosity, target);
  }

  // ---- output ----
  io::RunMetadata meta = run_metadata(options, mpi, run, "pullout");
  std::string profiles;
  for (const double u : spec.profile_displacements) {
    if (!profiles.empty()) profiles.append(",");
    profiles.append(io::exact_number(u));
  }
  meta.extra.insert(meta.extra.end(),
                    {{"pullout.shape", core::anchorage_keyword(spec.geometry.shape)},
                     {"pullout.analytic_N_per_m", io::exact_number(analytic.total)},
                     {"pullout.analytic_runout_N_per_m", io::exact_number(analytic.runout)},
                     {"pullout.analytic_legs_N_per_m", io::exact_number(analytic.legs)},
                     {"pullout.analytic_with_bend_gain_N_per_m", io::exact_number(analytic.with_bend_gain)},
                     {"pullout.analytic_source", "frictional limit equilibrium (no gain at the bends)"},
                     {"pullout.unit_weight_N_per_m3", io::exact_number(unit_weight)},
                     {"pullout.surcharge_Pa", io::exact_number(surcharge)},
                     {"pullout.tan_delta", io::exact_number(tan_delta)},
                     {"pullout.head_angle_rad", io::exact_number(spec.head_angle)},
                     {"pullout.profile_displacements", profiles},
                     {"pullout.column_width", io::exact_number(spec.geometry.box_length() / 24.0)},
                     {"pullout.zone_x0", io::exact_number(spec.zone_lower.x())},
                     {"pullout.zone_y0", io::exact_number(spec.zone_lower.y())},
                     {"pullout.zone_x1", io::exact_number(spec.zone_upper.x())},
                     {"pullout.zone_y1", io::exact_number(spec.zone_upper.y())},
                     {"pullout.equilibrium_steps", std::to_string(equilibrium_steps)},
                     {"pullout.preparation_local_damping", io::exact_number(preparation_damping)}});
  for (const ZonePorosity& z : zones)
    meta.extra.emplace_back("pullout.bulk_porosity." + z.zone, io::exact_number(z.porosity));
  const std::unique_ptr<io::OutputFile> output = open_output(options, mpi, run, meta);
  if (!output) return 2;
  io::OutputFile& out = *output;

  // ---- the pull: T's moving mean against the head's displacement along the pull at every row, until its peak is
  // passed. Along the pull the head's motion is prescribed, so that displacement never decreases; its distance u
  // from where it started (the profiles' and the soil displacement ratio's measure) also holds its motion across. ----
  std::optional<core::Vec2> head0;  // the head's position at the first row, where u = 0
  const core::Vec2 pull_direction(-std::cos(spec.head_angle), std::sin(spec.head_angle));
  core::PeakPassed peak(spec.peak);  // over the displacement along the pull
  // The mechanisms of every row, averaged over T_peak's window: like T_peak itself a mean
  // over the same rows, so that they are read through the stick-slip alike and their sum
  // compares with it term by term (a mean is linear; one row near the window's middle
  // would be one tooth of the sawtooth).
  const core::MechanismSites sites = mechanism_sites(spec, system);
  core::PeakWindowMeans mechanisms(spec.peak.window, std::size(core::mechanism_fields));
  double u = 0.0;
  std::size_t next_profile = 0;
  LoopSettings loop;
  loop.last_step = last_step;
  loop.series_every = run.control.series_every;
  loop.snapshot_every = run.control.snapshot_every;
  loop.progress_label = "T (N/m)";
  loop.talk = talk;
  loop.measure_performance = !options.quiet || options.performance;
  LoopHooks loop_hooks;
  loop_hooks.on_row = [&](const core::Diagnostics& row) {
    const core::SheetReadout& head = row.sheets.front();
    const core::Vec2 head_position(head.head_x, head.head_y);
    if (!head0) head0 = head_position;
    u = (head_position - *head0).norm();
    RowAction action;
    const double along = (head_position - *head0).dot(pull_direction);
    action.stop = peak.add(along, head.pull_tension);
    mechanisms.add(along, core::mechanism_values(row_mechanisms(engine, sites)), peak.peak());
    // A snapshot at each profile displacement (the soil's displacement field, paper Fig. 8).
    action.snapshot = next_profile < spec.profile_displacements.size() && u >= spec.profile_displacements[next_profile];
    if (action.snapshot && engine.step_index() > run.prepare_steps) ++next_profile;
    return action;
  };
  loop_hooks.progress_value = [](const core::Diagnostics& row) { return row.sheets.front().pull_tension; };
  loop_hooks.save_state = [&](core::ByteWriter& state) {
    state.put(head0);
    peak.save(state);
    mechanisms.save(state);
    state.put(u);
    state.put(static_cast<std::uint64_t>(next_profile));
  };
  loop_hooks.load_state = [&](core::ByteReader& state) {
    state.get(head0);
    peak.restore(state);
    mechanisms.restore(state);
    state.get(u);
    next_profile = static_cast<std::size_t>(state.get<std::uint64_t>());
  };
  const auto at_peak = [&] { return core::mechanisms_from_values(mechanisms.at_peak()); };
  const auto readouts = [&] {
    return core::read_mechanisms(at_peak(), spec.geometry, stresses, tan_delta, spec.head_angle);
  };
  loop_hooks.results = [&]() -> std::vector<std::pair<std::string, std::string>> {
    const PullPeak p = pull_peak(peak);
    std::vector<std::pair<std::string, std::string>> results = {
        {"pullout.T_peak_N_per_m", io::exact_number(p.t_peak)},
        {"pullout.head_displacement_at_T_peak_m", io::exact_number(p.u_at_t_peak)},
        {"pullout.T_peak_full_window", p.full_window ? "true" : "false"},
        {"pullout.T_max_N_per_m", io::exact_number(p.t_max)},
        {"pullout.head_displacement_at_T_max_m", io::exact_number(p.u_at_t_max)},
        {"pullout.peak_window_m", io::exact_number(spec.peak.window)},
        {"pullout.peak_drop", io::exact_number(spec.peak.margin)},
        {"pullout.peak_drop_distance_m", io::exact_number(spec.peak.distance)},
        {"pullout.pull_end", pull_end_word(p.peak_passed)},
        {"pullout.pulled_m", io::exact_number(p.pulled)}};
    for (auto& attribute : mechanism_attributes(at_peak(), readouts(), p.t_peak))
      results.push_back(std::move(attribute));
    return results;
  };
  loop.checkpoints = loop_checkpoints(options, run, "pullout", std::move(prefix));
  const LoopSummary summary = run_loop(engine, out, loop, loop_hooks);
  if (summary.interrupted) return report_checkpointed("geospar pullout", engine, mpi, out.path());
  if (mpi.rank() == 0 && summary.performance) print_performance("geospar pullout pull", *summary.performance);

  const PullPeak answer = pull_peak(peak);
  const core::Mechanisms mechanisms_at_peak = at_peak();
  const core::MechanismReadouts mechanism_readouts = readouts();
  if (result)
    *result = {answer.t_peak,
               answer.u_at_t_peak,
               answer.t_max,
               answer.u_at_t_max,
               answer.peak_passed,
               answer.pulled,
               u,
               analytic.total,
               analytic.runout,
               analytic.legs,
               analytic.with_bend_gain,
               system.step_index(),
               mechanisms_at_peak.upper_resistance,
               mechanisms_at_peak.lower_resistance,
               mechanism_readouts.lip_ratio,
               mechanism_readouts.leg_pressure[0],
               mechanism_readouts.leg_pressure[1],
               mechanisms_at_peak.front_wall_on_cover,
               mechanism_readouts.components_sum,
               mechanism_readouts.restated.total};
  // ---- report: the last line is the result ----
  if (mpi.rank() == 0 && options.report) {
    std::printf(
        "geospar pullout: steps=%lld head_displacement_m=%.5g analytic_runout_kN_per_m=%.4f "
        "analytic_legs_kN_per_m=%.4f analytic_with_bend_gain_kN_per_m=%.4f tan_delta=%.4f surcharge_kPa=%.4g "
        "floor_share=%.4f snapshots=%lld wall_s=%.1f output=%s xdmf=%s csv=%s\n",
        static_cast<long long>(system.step_index()), u, analytic.runout * 1e-3, analytic.legs * 1e-3,
        analytic.with_bend_gain * 1e-3, tan_delta, surcharge * 1e-3, balance.floor_share(),
        static_cast<long long>(summary.snapshots), summary.elapsed_s, out.path().c_str(), out.xdmf_path().c_str(),
        out.csv_path().c_str());
    if (answer.peak_passed)
      std::printf(
          "geospar pullout: peak passed at u = %.5g m: the moving mean of T over %.4g m stayed %.3g %% below "
          "T_peak from u = %.5g m on\n",
          peak.passed_at(), spec.peak.window, 100.0 * spec.peak.margin, peak.fell_at());
    else
      std::printf("geospar pullout: cap reached before the peak was passed, at u = %.5g m (%s)\n", answer.pulled,
                  options.steps ? "--steps" : "pull.max_displacement");
    if (!answer.full_window)
      std::printf("geospar pullout: the pull ended before one window of %.4g m: T_peak is the raw T_max\n",
                  spec.peak.window);
    std::printf(
        "geospar pullout: T_peak / frictional estimate = %.4f (T_max / it = %.4f); with the bend gain %.4f (%.4f)\n",
        answer.t_peak / analytic.total, answer.t_max / analytic.total, answer.t_peak / analytic.with_bend_gain,
        answer.t_max / analytic.with_bend_gain);
    print_mechanisms(mechanisms_at_peak, mechanism_readouts, answer.t_peak, spec.geometry);
    std::printf(
        "T_peak_kN_per_m=%.4f head_displacement_at_T_peak_m=%.5f T_max_kN_per_m=%.4f "
        "head_displacement_at_T_max_m=%.5f pull_end=%s analytic_kN_per_m=%.4f unit_weight_kN_per_m3=%.3f\n",
        answer.t_peak * 1e-3, answer.u_at_t_peak, answer.t_max * 1e-3, answer.u_at_t_max,
        pull_end_word(answer.peak_passed), analytic.total * 1e-3, unit_weight * 1e-3);
  }
  return 0;
}

}  // namespace geospar::drivers
