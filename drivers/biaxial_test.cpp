// geospar biaxial DECK: the paper's biaxial compression (§3.2.1, Fig. 6; DESIGN §3).
// read deck → a rectangle of clusters ([[sample]]) between four frictionless walls
// → preparation (compaction by the servo walls, or radius growth between fixed ones)
// → isotropic consolidation to σ3 → shear: the top wall closes at a constant axial
// strain rate, the bottom is fixed, the side walls hold σ3 → stop at the axial
// strain limit → report the peak deviator. Each wall's stress is its normal force
// over the current length of the sample side it bears on.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "core/diagnostics/moving_mean_peak.hpp"
#include "core/storage/units.hpp"
#include "drivers/biaxial_test.hpp"
#include "drivers/commands.hpp"
#include "drivers/run_loop.hpp"
#include "drivers/run_support.hpp"
#include "io/deck/deck_limits.hpp"
#include "io/deck/servo_deck.hpp"
#include "io/output/exact_number.hpp"
#include "io/output/output_file.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/mpi/errors.hpp"

namespace geospar::drivers {

namespace {

using units::kPa;

// The wall indices of the box, in add_box_walls' order (a biaxial deck has no other walls).
struct BoxWalls {
  std::size_t left = 0, right = 1, bottom = 2, top = 3;
};

// [biaxial], and the checks of the sample it takes.
BiaxialSpec read_biaxial(const io::DeckTable& root, const io::RunSpec& spec) {
  BiaxialSpec b;
  const io::DeckTable t = root.table("biaxial", "the biaxial test: confining stress, strain rate, walls");
  b.sigma3 = t.real_unit("confining_stress", "kPa", kPa, io::Range::positive_at_most(io::limits::stress),
                         "the confining stress σ3 in Pa");
  b.strain_rate = t.real_or("strain_rate", b.strain_rate, io::Range::positive_at_most(io::limits::strain_rate),
                            "the axial strain rate in 1/s");
  b.axial_strain_limit = t.real_or("axial_strain_limit", b.axial_strain_limit, {0.0, 0.5, true, false},
                                   "the axial strain at which the test stops, in (0, 0.5]");
  if (b.axial_strain_limit / b.strain_rate > io::limits::duration)
    throw t.error("strain_rate", "the shear would last axial_strain_limit / strain_rate = " +
                                     io::limits::text(b.axial_strain_limit / b.strain_rate) +
                                     " s of simulated time, more than " + io::limits::text(io::limits::duration) +
                                     " s");
  b.peak_window = t.real_or("peak_window_strain", b.peak_window, io::Range::positive(),
                            "the axial-strain window of the peak's moving mean, in (0, axial_strain_limit)");
  if (!(b.peak_window < b.axial_strain_limit))
    throw t.error("peak_window_strain", "the peak's window must be shorter than axial_strain_limit");
  b.servo = io::read_servo_control(t, "servo_", io::ServoDefaults{0.5, 0.02, 0.5}, "the four walls");
  const std::string wall_name = t.string("wall_material", "the material of the four walls (frictionless contacts)");
  b.wall_material = spec.table.find(wall_name);
  if (b.wall_material < 0 || spec.table.density(b.wall_material) != 0.0)
    throw t.error("wall_material", "'" + wall_name + "' is not a wall material (wall = true)");
  if (spec.samples.size() != 1) throw root.error("sample", "a biaxial deck has exactly one [[sample]], the rectangle");
  const io::SampleSpec& sample = spec.samples.front();
  if (sample.method != io::PreparationMethod::compaction && sample.method != io::PreparationMethod::radius_growth)
    throw root.error("sample", "the biaxial sample is prepared by \"compaction\" or \"radius-growth\"");
  core::Vec2 lo, hi;
  core::polygon_bounds(sample.fill.region, lo, hi);
  if (std::abs(core::polygon_area(sample.fill.region) - (hi - lo).prod()) > 1e-9 * (hi - lo).prod())
    throw root.error("sample", "the biaxial sample's region must be an axis-aligned rectangle");
  if (!spec.walls.empty() || sample.edge_wall_material)
    throw root.error("walls", "a biaxial deck makes its own four walls: no [[walls]] and edge_walls = false");
  return b;
}

// The walls of the box around the sample's rectangular region, servo-controlled to σ3
// (compaction) or fixed (radius growth: the sample grows against them first); each
// side's length spans the other two.
void add_box_walls(io::RunSpec& spec, const BiaxialSpec& b) {
  const io::SampleSpec& sample = spec.samples.front();
  core::Vec2 lo, hi;
  core::polygon_bounds(sample.fill.region, lo, hi);
  core::ServoParams servo = b.servo;
  servo.target_stress = b.sigma3;
  auto add_wall = [&](const char* name, const core::Vec2& point, const core::Vec2& normal, const char* from,
                      const char* to) {
    io::WallSpec w{core::line_wall(0, name, point, normal, b.wall_material), std::array<std::string, 2>{from, to}};
    w.wall.motion =
        sample.method == io::PreparationMethod::compaction ? core::WallMotion::servo : core::WallMotion::fixed;
    w.wall.servo = servo;
    spec.box_walls.push_back(w);
  };
  add_wall("left", lo, core::Vec2(1.0, 0.0), "bottom", "top");
  add_wall("right", hi, core::Vec2(-1.0, 0.0), "bottom", "top");
  add_wall("bottom", lo, core::Vec2(0.0, 1.0), "left", "right");
  add_wall("top", hi, core::Vec2(0.0, -1.0), "left", "right");
}

// Wall stresses and box of the current state (walls are the same on every rank).
struct BoxState {
  double width = 0.0, height = 0.0;   // m
  double sigma1 = 0.0, sigma3 = 0.0;  // Pa: top wall; mean of the side walls
};

// The shear's start, kept in a checkpoint's driver stream (after write_run_values):
// the box then, the solid area and porosity, the inertial number, the consolidation.
struct ShearStart {
  BoxState box;
  double area_solid = 0.0, porosity0 = 0.0, inertial = 0.0;
  std::int64_t consolidation_steps = 0;
  bool consolidated = false;
  double bulk_porosity = 0.0;  // the sample's when prepared (NaN without a soil state)
};

void write_shear_start(core::ByteWriter& out, const ShearStart& s) {
  out.put(s.box.width);
  out.put(s.box.height);
  out.put(s.box.sigma1);
  out.put(s.box.sigma3);
  out.put(s.area_solid);
  out.put(s.porosity0);
  out.put(s.inertial);
  out.put(s.consolidation_steps);
  out.put(static_cast<std::uint8_t>(s.consolidated));
  out.put(s.bulk_porosity);
}

// Throws io::CheckpointError for a stream that does not read back.
void read_shear_start(core::ByteReader& in, ShearStart& s) {
  try {
    in.get(s.box.width);
    in.get(s.box.height);
    in.get(s.box.sigma1);
    in.get(s.box.sigma3);
    in.get(s.area_solid);
    in.get(s.porosity0);
    in.get(s.inertial);
    in.get(s.consolidation_steps);
    s.consolidated = in.get<std::uint8_t>() != 0;
    in.get(s.bulk_porosity);
  } catch (const core::ArchiveError& e) {
    throw io::CheckpointError(e.what());
  }
}

BoxState box_state(const core::SystemState& s, const BoxWalls& b) {
  const core::WallStore& w = s.walls;
  return {w[b.right].a.x() - w[b.left].a.x(), w[b.top].a.y() - w[b.bottom].a.y(), w[b.top].normal_stress(),
          0.5 * (w[b.left].normal_stress() + w[b.right].normal_stress())};
}

}  // namespace

BiaxialDeck read_biaxial_deck(io::Deck& deck) {
  BiaxialDeck out;
  RunHooks hooks;
  hooks.read_deck = [&](const io::DeckTable& root, io::RunSpec& spec) { out.biaxial = read_biaxial(root, spec); };
  out.run = read_run_spec(deck, "biaxial", hooks);
  out.resolved = deck.resolved_toml();
  out.preparation_deck = preparation_deck_text(deck, {});
  return out;
}

int biaxial_test(const RunOptions& options, const parallel::Communicator& mpi, BiaxialResult* result) {
  std::optional<BiaxialDeck> spec;
  if (const int status = collective_status(options, mpi,
                                           [&] {
                                             io::Deck deck = open_deck(options);
                                             spec = read_biaxial_deck(deck);
                                             return 0;
                                           });
      status != 0)
    return status;
  return run_biaxial(options, mpi, *spec, result);
}

int biaxial_test(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& deck) {
  std::optional<BiaxialDeck> spec;
  if (const int status = collective_status(options, mpi, [&] { return spec = read_biaxial_deck(deck), 0; });
      status != 0)
    return status;
  return run_biaxial(options, mpi, *spec);
}

int run_biaxial(const RunOptions& options, const parallel::Communicator& mpi, const BiaxialDeck& spec,
                BiaxialResult* result) {
  // ---- the sample and its box; preparation; consolidation ----
  const BiaxialSpec& b = spec.biaxial;
  const BoxWalls box;
  io::RunSpec run_spec = spec.run;
  add_box_walls(run_spec, spec.biaxial);
  std::int64_t consolidation_steps = 0;
  bool consolidated = false;
  RunHooks hooks;
  hooks.after_preparation = [&](PreparedRun& run) {
    // Isotropic consolidation to σ3 with the contact friction of the table.
    run.engine->edit_walls([&](core::WallStore& walls) {
      for (const std::size_t w : {box.left, box.right, box.bottom, box.top}) walls[w].motion = core::WallMotion::servo;
    });
    const Settled c = settle(*run.engine, run.samples.front().settle);
    consolidation_steps = c.steps;
    consolidated = c.settled;
  };
  PreparedRun run;
  if (const int status = prepare_run(options, mpi, run_spec, spec.resolved, spec.preparation_deck, hooks, run);
      status != 0 || options.check)
    return status;
  core::Engine& engine = *run.engine;
  const core::SystemState& system = engine.state();
  const bool talk = mpi.rank() == 0 && !options.quiet;
  print_banner(run, mpi, talk);

  // ---- shear: top wall at constant axial strain rate, bottom fixed, sides at σ3 ----
  ShearStart shear;
  if (run.resume) {
    if (const int status = collective_status(options, mpi, [&] { return read_shear_start(*run.resume, shear), 0; });
        status != 0)
      return status;
  } else {
    shear.box = box_state(system, box);
    shear.area_solid = solid_area(engine, run.samples.front());  // the one sample: every body
    shear.porosity0 = 1.0 - shear.area_solid / (shear.box.width * shear.box.height);
    engine.edit_walls([&](core::WallStore& walls) {
      walls[box.bottom].motion = core::WallMotion::fixed;
      walls[box.top].motion = core::WallMotion::kinematic;
      walls[box.top].velocity = core::Vec2(0.0, -b.strain_rate * shear.box.height);
    });
    // Inertial number I = ε̇·d·√(ρs/σ3), d the mean disc diameter.
    const io::SampleSpec& sample = run.samples.front();
    core::ExactSum diameters;
    for (std::size_t i = 0; i < system.owned_discs(); ++i) diameters.add(2.0 * system.discs.radius[i]);
    const double d = engine.global_sum(diameters) / static_cast<double>(engine.diagnostics().discs);
    shear.inertial = b.strain_rate * d * std::sqrt(system.table.density(sample.fill.material) / b.sigma3);
    shear.consolidation_steps = consolidation_steps;
    shear.consolidated = consolidated;
    shear.bulk_porosity = run.prepared.front().bulk_porosity.value_or(std::nan(""));
  }
  const BoxState& start = shear.box;
  const double area_solid = shear.area_solid, porosity0 = shear.porosity0, inertial = shear.inertial;
  core::ByteWriter prefix;
  write_run_values(prefix, run);
  write_shear_start(prefix, shear);
  if (talk)
    std::printf(
        "consolidated to sigma3 = %.4g kPa in %lld steps (%s); porosity %.4f; shearing at %.3g 1/s "
        "(inertial number %.2e) to axial strain %.3g; local damping %g\n",
        b.sigma3 / kPa, static_cast<long long>(shear.consolidation_steps),
        shear.consolidated ? "settled" : "NOT settled", porosity0, b.strain_rate, inertial, b.axial_strain_limit,
        system.params.local_damping);

  // ---- output ----
  io::RunMetadata meta = run_metadata(options, mpi, run, "biaxial");
  meta.extra.emplace_back("sigma3", io::exact_number(b.sigma3));
  meta.extra.emplace_back("inertial_number", io::exact_number(inertial));
  const std::unique_ptr<io::OutputFile> output = open_output(options, mpi, run, meta);
  if (!output) return 2;
  io::OutputFile& out = *output;

  // ---- run: the deviator's moving mean and its peak are followed every step ----
  auto axial_strain = [&](const BoxState& now) { return 1.0 - now.height / start.height; };
  const auto shear_steps =
      static_cast<std::int64_t>(std::ceil(b.axial_strain_limit / (b.strain_rate * system.params.dt)));
  core::MovingMeanPeak peak(b.peak_window);
  double strain = 0.0;
  double end_q_sum = 0.0;  // over the steps of the last tenth of the axial strain
  std::int64_t end_steps = 0;
  LoopSettings loop;
  loop.progress_end = run.prepare_steps + shear_steps;
  if (options.steps) loop.last_step = run.prepare_steps + *options.steps;
  loop.series_every = run.control.series_every;
  loop.snapshot_every = run.control.snapshot_every;
  loop.progress_label = "axial strain";
  loop.talk = talk;
  loop.measure_performance = !options.quiet || options.performance;
  LoopHooks loop_hooks;
  loop_hooks.after_step = [&] {
    const BoxState now = box_state(system, box);
    strain = axial_strain(now);
    peak.add(strain, now.sigma1 - now.sigma3);
    if (strain >= 0.9 * b.axial_strain_limit) {
      end_q_sum += now.sigma1 - now.sigma3;
      ++end_steps;
    }
    return strain >= b.axial_strain_limit;
  };
  // The box's columns, from the wall positions and stresses (the same on every rank).
  struct BoxColumn {
    const char* name;
    const char* unit;
    std::function<double(const BoxState&)> read;
  };
  const BoxColumn box_columns[] = {
      {"axial_strain", "1", [&](const BoxState& now) { return axial_strain(now); }},
      {"volumetric_strain", "1",
       [&](const BoxState& now) { return 1.0 - now.width * now.height / (start.width * start.height); }},
      {"sigma1", "Pa", [](const BoxState& now) { return now.sigma1; }},
      {"sigma3", "Pa", [](const BoxState& now) { return now.sigma3; }},
      {"deviator", "Pa", [](const BoxState& now) { return now.sigma1 - now.sigma3; }},
      {"stress_ratio", "1", [](const BoxState& now) { return now.sigma1 / now.sigma3; }},
      {"porosity", "1", [&](const BoxState& now) { return 1.0 - area_solid / (now.width * now.height); }},
  };
  for (const BoxColumn& c : box_columns)
    loop_hooks.extra_columns.push_back(
        {c.name, c.unit, [&box, read = c.read](const core::SystemState& s, const core::Diagnostics&) {
           return read(box_state(s, box));
         }});
  loop_hooks.progress_value = [&](const core::Diagnostics&) { return strain; };
  loop_hooks.save_state = [&](core::ByteWriter& state) {
    peak.save(state);
    state.put(strain);
    state.put(end_q_sum);
    state.put(end_steps);
  };
  loop_hooks.load_state = [&](core::ByteReader& state) {
    peak.restore(state);
    state.get(strain);
    state.get(end_q_sum);
    state.get(end_steps);
  };
  loop.checkpoints = loop_checkpoints(options, run, "biaxial", std::move(prefix));
  const LoopSummary summary = run_loop(engine, out, loop, loop_hooks);
  if (summary.interrupted) return report_checkpointed("geospar biaxial", engine, mpi, out.path());
  if (mpi.rank() == 0 && summary.performance) print_performance("geospar biaxial shear", *summary.performance);
  const core::Diagnostics& last = summary.last_row;

  // ---- report ----
  // A run cut short by --steps before one window has passed reports the raw maximum.
  const double peak_q = peak.has_peak() ? peak.peak() : peak.raw_peak();
  const double peak_strain = peak.has_peak() ? peak.peak_x() : peak.raw_peak_x();
  if (result)
    *result = {b.sigma3,  peak_q,   peak_strain,        peak.raw_peak(), end_q_sum / static_cast<double>(end_steps),
               porosity0, inertial, shear.bulk_porosity};
  if (mpi.rank() == 0 && options.report) {
    std::printf(
        "geospar biaxial: steps=%lld time_s=%.6g broken_bonds=%lld inertial_number=%.3g wall_s=%.1f output=%s "
        "csv=%s\n",
        static_cast<long long>(system.step_index()), system.time(), static_cast<long long>(last.bonds_broken), inertial,
        summary.elapsed_s, out.path().c_str(), out.csv_path().c_str());
    if (peak.has_peak())
      std::printf(
          "peak: moving mean over %.3g %% of axial strain; the largest single step's deviator, %.6g kPa at "
          "%.4g, is %+.1f %% above it\n",
          100.0 * b.peak_window, peak.raw_peak() / kPa, peak.raw_peak_x(), 100.0 * (peak.raw_peak() / peak_q - 1.0));
    else
      std::printf("peak: the run stopped before %.3g %% of axial strain: the largest single step's deviator\n",
                  100.0 * b.peak_window);
    std::printf("sigma3_kPa=%.6g peak_q_kPa=%.6g peak_axial_strain=%.6g porosity=%.6g\n", b.sigma3 / kPa, peak_q / kPa,
                peak_strain, porosity0);
  }
  return 0;
}

}  // namespace geospar::drivers
