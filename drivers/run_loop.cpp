// The shared run loop: rows, snapshots, progress and stops around Engine::step.
#include "drivers/run_loop.hpp"

#include <cmath>

#include "io/log/progress.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/mpi/errors.hpp"

namespace geospar::drivers {

LoopSummary run_loop(core::Engine& engine, io::OutputFile& out, const LoopSettings& settings, const LoopHooks& hooks) {
  LoopSummary summary;
  std::vector<io::SeriesColumn> columns = io::series_columns(engine.state());
  columns.insert(columns.end(), hooks.extra_columns.begin(), hooks.extra_columns.end());
  out.define_timeseries(io::column_names(columns), io::column_units(columns));
  io::SystemSnapshot snapshot;
  std::vector<double> row;
  auto record_row = [&] {
    summary.last_row = engine.diagnostics();
    if (!std::isfinite(summary.last_row.kinetic_energy))
      parallel::local_fatal("kinetic energy is not finite (the run diverged)", engine.step_index());
    io::column_row(columns, engine.state(), summary.last_row, row);
    out.append_timeseries(row);
    return hooks.on_row ? hooks.on_row(summary.last_row) : RowAction{};
  };
  auto write_snapshot = [&] {
    snapshot.write(out, engine.state());
    ++summary.snapshots;
  };
  write_snapshot();
  record_row();

  const std::int64_t end = settings.progress_end > 0 ? settings.progress_end : settings.last_step;
  io::Progress progress(engine.step_index(), end, settings.talk);
  bool stop = false;
  while (engine.step_index() < settings.last_step && !stop) {
    engine.step();
    const std::int64_t step = engine.step_index();
    if (hooks.after_step) stop = hooks.after_step();
    RowAction action;
    if (step % settings.series_every == 0) action = record_row();
    stop = stop || action.stop;
    const bool periodic = settings.snapshot_every > 0 && step % settings.snapshot_every == 0;
    if ((action.snapshot || periodic) && step < settings.last_step) write_snapshot();
    // The value of the last row: no collective call on rank 0 alone.
    if (progress.due(step))
      progress.print(step, engine.time(), settings.progress_label,
                     hooks.progress_value ? hooks.progress_value(summary.last_row) : summary.last_row.kinetic_energy);
  }
  if (engine.step_index() % settings.series_every != 0) record_row();
  write_snapshot();
  out.close();
  summary.elapsed_s = progress.elapsed_s();
  return summary;
}

}  // namespace geospar::drivers
