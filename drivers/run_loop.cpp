// The shared run loop: rows, snapshots, progress and stops around Engine::step.
#include "drivers/run_loop.hpp"

#include <algorithm>
#include <cmath>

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

LoopSummary run_loop(core::Engine& engine, io::OutputFile& out, const LoopSettings& settings, const LoopHooks& hooks) {
  LoopSummary summary;
  std::vector<io::SeriesColumn> columns = io::series_columns(engine.state());
  columns.insert(columns.end(), hooks.extra_columns.begin(), hooks.extra_columns.end());
  out.define_timeseries(io::column_names(columns), io::column_units(columns));
  io::SystemSnapshot snapshot;
  std::vector<double> row;
  engine.reset_profile();
  auto record_row = [&] {
    core::PhaseClock clock(true);
    summary.last_row = engine.diagnostics();
    if (!std::isfinite(summary.last_row.kinetic_energy))
      parallel::local_fatal("kinetic energy is not finite (the run diverged)", engine.step_index());
    io::column_row(columns, engine.state(), summary.last_row, row);
    out.append_timeseries(row);
    clock.lap(summary.output_s);
    return hooks.on_row ? hooks.on_row(summary.last_row) : RowAction{};
  };
  auto write_snapshot = [&] {
    core::PhaseClock clock(true);
    snapshot.write(out, engine.state());
    clock.lap(summary.output_s);
    ++summary.snapshots;
  };
  write_snapshot();
  record_row();

  const std::int64_t end = settings.progress_end > 0 ? settings.progress_end : settings.last_step;
  io::Progress progress(engine.step_index(), end, settings.talk);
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
    // The value of the last row: no collective call on rank 0 alone.
    if (progress.due(step))
      progress.print(step, engine.time(), settings.progress_label,
                     hooks.progress_value ? hooks.progress_value(summary.last_row) : summary.last_row.kinetic_energy);
    return stop;
  };
  run_stage(engine, stage);
  if (engine.step_index() % settings.series_every != 0) record_row();
  write_snapshot();
  out.close();
  summary.elapsed_s = progress.elapsed_s();
  if (settings.measure_performance)
    summary.performance = measure_performance(engine, summary.elapsed_s, summary.output_s);
  return summary;
}

}  // namespace geospar::drivers
