// The run loop every kind of run shares. run_stage is the one loop over Engine::step:
// step limits, a stop criterion checked every so many steps, hooks before and after each
// step; preparation stages (growth, settling, deposition), equilibria and the bench run
// it as it is. run_loop is run_stage with the recorded part of a run (simulation,
// biaxial shear, pull-out): time-series rows, snapshots, progress with ETA, checkpoints
// and the stop signals (stop_signals.hpp). A driver adds what is its own through hooks.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/storage/byte_archive.hpp"
#include "core/system/engine.hpp"
#include "drivers/performance_report.hpp"
#include "io/output/output_file.hpp"
#include "io/output/series_columns.hpp"

namespace geospar::drivers {

// A stage of steps without output.
struct Stage {
  std::int64_t max_steps = 0;    // steps of the stage at most
  std::int64_t min_steps = 0;    // `until` ends the stage only once these are done
  std::int64_t check_every = 1;  // steps between evaluations of `until`
  // Before each step, given the steps done in this stage (growth scales its bodies here).
  std::function<void(std::int64_t done)> before_step = nullptr;
  // After each step: true ends the stage after this step.
  std::function<bool()> after_step = nullptr;
  // The stop criterion, collective: evaluated before the first step, after every
  // check_every steps and after the last one; the stage ends when it holds (and
  // min_steps are done).
  std::function<bool()> until = nullptr;
};

struct StageResult {
  std::int64_t steps = 0;  // steps taken
  bool met = false;        // `until` held at its last evaluation
};

// Steps `engine` through `stage`. Collective when `until` or the hooks are.
StageResult run_stage(core::Engine& engine, const Stage& stage);

// Checkpoints of the recorded loop (io/checkpoint/checkpoint_file.hpp), at
// <output stem>.ckpt-<step>.h5: every so many steps, every so many minutes of wall time,
// and when a stop signal arrives. The driver's stream in a checkpoint is `driver_prefix`
// (what the driver keeps from before the loop), then the loop's own values, then
// LoopHooks::save_state's.
struct LoopCheckpoints {
  std::int64_t every_steps = 0;  // 0: none
  double every_minutes = 0.0;    // 0: none
  std::string kind;              // of the run, and its resolved deck: a restart checks both
  std::string resolved_deck;
  std::vector<char> driver_prefix;
  // A restart: the checkpoint's driver stream, read up to the loop's values; `out` is the
  // reopened output. The loop reads its values and LoopHooks::load_state the hooks'.
  core::ByteReader* resume = nullptr;
};

struct LoopSettings {
  std::int64_t last_step = std::numeric_limits<std::int64_t>::max();  // stop at this step at the latest
  std::int64_t progress_end = 0;                                      // the step the ETA aims at (default: last_step)
  std::int64_t series_every = 1;                                      // steps between time-series rows
  std::int64_t snapshot_every = 0;                                    // steps between periodic snapshots (0: none)
  std::string progress_label;                                         // the monitored value's name in progress lines
  bool talk = false;                                                  // progress lines (rank 0, not quiet)
  bool measure_performance = false;  // the summary's Performance (collective: the same on every rank)
  LoopCheckpoints checkpoints;
};

// What a row asks of the loop.
struct RowAction {
  bool stop = false;      // end the run after this step
  bool snapshot = false;  // a snapshot of this step
};

struct LoopHooks {
  // The driver's own time-series columns, after those of io::series_columns.
  std::vector<io::SeriesColumn> extra_columns;
  // After every row, the first and the closing one included; the action is taken only
  // for the rows of the loop (not for the first and the closing row).
  std::function<RowAction(const core::Diagnostics& row)> on_row;
  // After every step, before its row: true ends the run after this step.
  std::function<bool()> after_step;
  // The monitored value of a progress line (default: kinetic energy of the last row).
  std::function<double(const core::Diagnostics& last_row)> progress_value;
  // The run's results, written as root attributes of `out` after the closing row
  // (OutputFile::write_results).
  std::function<std::vector<std::pair<std::string, std::string>>()> results;
  // The hooks' own state in a checkpoint, and read back on a restart (in the same order).
  std::function<void(core::ByteWriter&)> save_state;
  std::function<void(core::ByteReader&)> load_state;
};

struct LoopSummary {
  std::int64_t snapshots = 0;
  core::Diagnostics last_row;              // the diagnostics of the closing row (the same on every rank)
  double elapsed_s = 0.0;                  // wall time of the loop
  double output_s = 0.0;                   // of it, this rank's time in rows and snapshots
  std::optional<Performance> performance;  // with settings.measure_performance
  std::int64_t checkpoints = 0;            // written by this loop
  double checkpoint_s = 0.0;               // wall time of the last one
  bool interrupted = false;                // a stop signal ended it after a checkpoint (no closing row)
};

// Defines the time series of `out` (io::series_columns and the driver's), writes a
// snapshot and a row of the state now (a restart: `out` reopened, neither), then steps
// until last_step or a hook stops it: a row every series_every steps, a snapshot every
// snapshot_every steps (before the last step) and when a row asks for one, a checkpoint
// when due (after the step's row and snapshot); then a closing row (unless this step
// had one), a closing snapshot and the hooks' results, and closes `out`. A stop signal ends the loop after
// a checkpoint of the step it arrived in, without the closing row and snapshot
// (summary.interrupted). The engine's profile covers the loop. A row whose kinetic
// energy is not finite or above core::kinetic_energy_ceiling is a core::StepFault (the
// run diverges); on a StepFault (the engine's too) the loop writes a snapshot of the
// state the last step left, closes `out` and throws it on. Collective.
LoopSummary run_loop(core::Engine& engine, io::OutputFile& out, const LoopSettings& settings,
                     const LoopHooks& hooks = {});

// The line a written checkpoint prints (rank 0): its path, size and write time.
void print_checkpoint_written(const std::string& path, double seconds);

}  // namespace geospar::drivers
