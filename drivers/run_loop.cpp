// The shared run loop: rows, snapshots, progress and stops around Engine::step.
#include "drivers/run_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/integration/time_step.hpp"
#include "drivers/stop_signals.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "io/log/progress.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/mpi/errors.hpp"

namespace geospar::drivers {

StageResult run_stage(core::Engine& engine, const Stage& stage) {
  StageResult r;
  // The criterion ends the stage only where it is evaluated.
  auto evaluate = [&] {
    r.met = stage.until();
    return r.met && r.steps >= stage.min_steps;
  };
  bool done = stage.until && evaluate();
  while (!done && r.steps < stage.max_steps) {
    if (stage.before_step) stage.before_step(r.steps);
    engine.step();
    ++r.steps;
    if (stage.after_step && stage.after_step()) break;
    if (stage.until && (r.steps % stage.check_every == 0 || r.steps == stage.max_steps)) done = evaluate();
  }
  return r;
}

void print_checkpoint_written(const std::string& path, double seconds) {
  std::printf("checkpoint %s: %.3g MB in %.3g s\n", path.c_str(),
              static_cast<double>(std::filesystem::file_size(path)) * 1e-6, seconds);
}

namespace {

// Steps between the polls of the stop signals and the wall clock (a global max).
constexpr std::int64_t poll_every = 10;

// The loop's own values in a checkpoint's driver stream.
void save_loop(core::ByteWriter& out, const LoopSummary& summary) { out.put(summary.snapshots); }
void load_loop(core::ByteReader& in, LoopSummary& summary) { in.get(summary.snapshots); }

}  // namespace

LoopSummary run_loop(core::Engine& engine, io::OutputFile& out, const LoopSettings& settings, const LoopHooks& hooks) {
  LoopSummary summary;
  const LoopCheckpoints& checkpoints = settings.checkpoints;
  std::vector<io::SeriesColumn> columns = io::series_columns(engine.state());
  columns.insert(columns.end(), hooks.extra_columns.begin(), hooks.extra_columns.end());
  io::SystemSnapshot snapshot;
  std::vector<double> row;
  engine.reset_profile();
  // Everything that moves and whose kinetic energy the rows count: the owned bodies and
  // the nodes of the owned sheets (a hanging sheet alone has no body).
  core::ExactSum mass;
  const core::SystemState& start = engine.state();
  for (std::size_t k = 0; k < start.owned_bodies; ++k) mass.add(start.bodies.mass[k]);
  for (const core::SheetChain& chain : start.sheets.chains)
    if (chain.owned)
      for (auto q = static_cast<std::size_t>(chain.node_begin); q < static_cast<std::size_t>(chain.node_end); ++q)
        mass.add(start.sheets.mass[q]);
  const double energy_ceiling =
      core::kinetic_energy_ceiling(engine.global_sum(mass), engine.state().params.skin, engine.state().params.dt);
  auto record_row = [&] {
    core::PhaseClock clock(true);
    summary.last_row = engine.diagnostics();
    io::column_row(columns, engine.state(), summary.last_row, row);
    out.append_timeseries(row);
    // The row is global: every rank stops alike, the row that shows it recorded.
    const double energy = summary.last_row.kinetic_energy;
    if (!std::isfinite(energy))
      throw core::StepFault("the kinetic energy is not finite (the run diverged)", engine.step_index());
    if (energy > energy_ceiling) {
      char what[256];
      std::snprintf(what, sizeof what,
                    "the kinetic energy %.4g J/m is above %.4g J/m, that of every body crossing half the skin in one "
                    "step (the run diverges: a smaller time step, more damping)",
                    energy, energy_ceiling);
      throw core::StepFault(what, engine.step_index());
    }
    clock.lap(summary.output_s);
    return hooks.on_row ? hooks.on_row(summary.last_row) : RowAction{};
  };
  auto write_snapshot = [&] {
    core::PhaseClock clock(true);
    snapshot.write(out, engine.state());
    clock.lap(summary.output_s);
    ++summary.snapshots;
  };
  auto write_checkpoint = [&] {
    core::PhaseClock clock(true);
    core::ByteWriter driver;
    driver.append(checkpoints.driver_prefix);
    save_loop(driver, summary);
    if (hooks.save_state) hooks.save_state(driver);
    const std::string path = io::checkpoint_path(out.path(), engine.step_index());
    io::write_checkpoint(out, path, checkpoints.kind, checkpoints.resolved_deck, engine.state(), driver.bytes());
    double seconds = 0.0;
    clock.lap(seconds);
    if (settings.talk) print_checkpoint_written(path, seconds);
    summary.output_s += seconds;
    summary.checkpoint_s = seconds;
    ++summary.checkpoints;
  };
  if (checkpoints.resume) {
    load_loop(*checkpoints.resume, summary);
    if (hooks.load_state) hooks.load_state(*checkpoints.resume);
    checkpoints.resume->expect_end();
  } else {
    out.define_timeseries(io::column_names(columns), io::column_units(columns));
    write_snapshot();
    record_row();
  }

  const std::int64_t end = settings.progress_end > 0 ? settings.progress_end : settings.last_step;
  io::Progress progress(engine.step_index(), end, settings.talk);
  double last_checkpoint_s = 0.0;  // on the loop's clock
  Stage stage;
  stage.max_steps = std::max<std::int64_t>(0, settings.last_step - engine.step_index());
  stage.after_step = [&] {
    const std::int64_t step = engine.step_index();
    bool stop = hooks.after_step && hooks.after_step();
    RowAction action;
    if (step % settings.series_every == 0) action = record_row();
    stop = stop || action.stop;
    const bool periodic = settings.snapshot_every > 0 && step % settings.snapshot_every == 0;
    if ((action.snapshot || periodic) && step < settings.last_step) write_snapshot();
    // A signal, or the wall clock's checkpoint: every rank agrees through one max.
    bool due = checkpoints.every_steps > 0 && step % checkpoints.every_steps == 0;
    bool signalled = false;
    if (step % poll_every == 0) {
      const bool clock_due = checkpoints.every_minutes > 0.0 &&
                             progress.elapsed_s() - last_checkpoint_s >= 60.0 * checkpoints.every_minutes;
      double flags[2] = {stop_signal() != 0 ? 1.0 : 0.0, clock_due ? 1.0 : 0.0};
      engine.global_max(flags);
      signalled = flags[0] > 0.0;
      due = due || signalled || flags[1] > 0.0;
    }
    const bool ends = stop || step >= settings.last_step;
    if (due && !ends) {
      write_checkpoint();
      last_checkpoint_s = progress.elapsed_s();
      summary.interrupted = signalled;
    }
    // The value of the last row: no collective call on rank 0 alone.
    if (progress.due(step))
      progress.print(step, engine.time(), settings.progress_label,
                     hooks.progress_value ? hooks.progress_value(summary.last_row) : summary.last_row.kinetic_energy);
    return stop || summary.interrupted;
  };
  try {
    run_stage(engine, stage);
  } catch (const core::StepFault&) {
    write_snapshot();  // the state the last step left, for the record of what went wrong
    out.close();
    throw;
  }
  if (!summary.interrupted) {
    if (engine.step_index() % settings.series_every != 0) record_row();
    write_snapshot();
    if (hooks.results) out.write_results(hooks.results());
  }
  out.close();
  summary.elapsed_s = progress.elapsed_s();
  if (settings.measure_performance)
    summary.performance = measure_performance(engine, summary.elapsed_s, summary.output_s);
  return summary;
}

}  // namespace geospar::drivers
