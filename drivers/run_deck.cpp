// geospar run DECK: read deck → materials and contact table → geometry → solver →
// samples prepared → run → report. Every rank reads the same deck and builds the
// same bodies; the decomposition then keeps on each rank the bodies of its cells.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "drivers/commands.hpp"
#include "drivers/run_loop.hpp"
#include "drivers/run_support.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/output/output_file.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/mpi/errors.hpp"

namespace geospar::drivers {

int run_any(const RunOptions& options, const parallel::Communicator& mpi) {
  std::optional<io::Deck> deck;
  std::string kind;
  if (const int status = collective_status(
          options, mpi,
          [&] {
            deck.emplace(open_deck(options));
            kind = deck->root().choice("kind", {"simulation", "pullout", "biaxial", "calibration", "study"}, "",
                                       "the kind of run: simulation, pullout, biaxial, calibration or study");
            return 0;
          });
      status != 0)
    return status;
  if (kind == "pullout") return pullout(options, mpi, *deck);
  if (kind == "biaxial") return biaxial_test(options, mpi, *deck);
  if (kind == "calibration") return calibrate(options, mpi, *deck);
  if (kind == "study") return study(options, {}, mpi);
  return run_deck(options, mpi, *deck);
}

int run_deck(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& deck) {
  // ---- read deck, materials, geometry, solver, sample preparation ----
  io::RunSpec spec;
  std::string resolved, preparation_deck;
  if (const int status = collective_status(options, mpi,
                                           [&] {
                                             spec = read_run_spec(deck, "simulation", {});
                                             resolved = deck.resolved_toml();
                                             preparation_deck = preparation_deck_text(deck, {});
                                             return 0;
                                           });
      status != 0)
    return status;
  PreparedRun run;
  if (const int status = prepare_run(options, mpi, spec, resolved, preparation_deck, {}, run);
      status != 0 || options.check)
    return status;
  core::Engine& engine = *run.engine;
  const core::SystemState& system = engine.state();
  const io::RunControl& control = run.control;
  const std::int64_t last_step = run.prepare_steps + (options.steps ? *options.steps : control.steps);
  const bool talk = mpi.rank() == 0 && !options.quiet;
  print_banner(run, mpi, talk);

  // ---- output, run ----
  const std::unique_ptr<io::OutputFile> output =
      open_output(options, mpi, run, run_metadata(options, mpi, run, "simulation"));
  if (!output) return 2;
  io::OutputFile& out = *output;
  LoopSettings loop;
  loop.last_step = last_step;
  loop.series_every = control.series_every;
  loop.snapshot_every = control.snapshot_every;
  loop.progress_label = "kinetic energy";
  loop.talk = talk;
  loop.measure_performance = !options.quiet || options.performance;
  core::ByteWriter run_values;
  write_run_values(run_values, run);
  loop.checkpoints = loop_checkpoints(options, run, "simulation", std::move(run_values));
  LoopHooks hooks;
  if (control.until_unbalanced_force)
    hooks.on_row = [&](const core::Diagnostics& row) {
      return RowAction{row.unbalanced_force < *control.until_unbalanced_force, false};
    };
  const LoopSummary summary = run_loop(engine, out, loop, hooks);
  if (summary.interrupted) return report_checkpointed("geospar run", engine, mpi, out.path());
  if (mpi.rank() == 0 && summary.performance) print_performance("geospar run", *summary.performance);

  // ---- report ----
  const core::Diagnostics d = engine.diagnostics();
  if (mpi.rank() == 0 && options.report)
    std::printf(
        "geospar run: steps=%lld time_s=%.6g kinetic_energy_J_per_m=%.6g contacts_per_disc=%.3f "
        "list_builds=%lld repartitions=%d snapshots=%lld wall_s=%.1f output=%s xdmf=%s csv=%s\n",
        static_cast<long long>(system.step_index()), system.time(), d.kinetic_energy, d.contacts_per_disc,
        static_cast<long long>(system.list_builds()), engine.domain().repartitions(),
        static_cast<long long>(summary.snapshots), summary.elapsed_s, out.path().c_str(), out.xdmf_path().c_str(),
        out.csv_path().c_str());
  return 0;
}

}  // namespace geospar::drivers
