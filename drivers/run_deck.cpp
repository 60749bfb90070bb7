// geospar run DECK: read deck → materials and contact table → geometry → solver →
// samples prepared → run → report. Every rank reads the same deck and builds the
// same bodies; the decomposition then keeps on each rank the bodies of its cells.
#include <cmath>
#include <cstdio>

#include "drivers/commands.hpp"
#include "drivers/run_support.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/log/progress.hpp"
#include "io/output/output_file.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/mpi/errors.hpp"

namespace geospar::drivers {

int run_any(const RunOptions& options, const parallel::Communicator& mpi) {
  std::string kind;
  try {
    io::Deck deck = io::Deck::from_file(options.deck);
    for (const std::string& s : options.sets) deck.set(s);
    kind = deck.root().choice("kind", {"simulation", "pullout", "biaxial", "calibration"}, "",
                              "the kind of run: simulation, pullout, biaxial or calibration");
  } catch (const io::DeckError& e) {
    parallel::report_collective_error(mpi.comm(), e.what());
    return 2;
  }
  if (kind == "pullout") return pullout(options, mpi);
  if (kind == "biaxial") return biaxial_test(options, mpi);
  if (kind == "calibration") return calibrate(options, mpi);
  return run_deck(options, mpi);
}

int run_deck(const RunOptions& options, const parallel::Communicator& mpi) {
  // ---- read deck, materials, geometry, solver, sample preparation ----
  PreparedRun run;
  if (const int status = prepare_run(options, mpi, "simulation", {}, run); status != 0 || options.check) return status;
  core::DemSystem& system = run.system;
  parallel::ParallelSystem& domain = *run.domain;
  const io::RunControl& control = run.control;
  const std::int64_t last_step = run.prepare_steps + (options.steps ? *options.steps : control.steps);
  const bool talk = mpi.rank() == 0 && !options.quiet;
  print_banner(run, mpi, talk);

  // ---- output ----
  io::OutputFile out(mpi.comm(), output_path(options, mpi), run_metadata(options, mpi, run, "simulation"));
  out.define_timeseries(io::series_names(system), io::series_units(system));
  io::SystemSnapshot snapshot;
  std::vector<double> row;
  core::Diagnostics last;  // of the last time-series row: the same on every rank
  auto record_series = [&] {
    last = series_diagnostics(domain, row);
    out.append_timeseries(row);
  };
  snapshot.write(out, system);
  record_series();

  // ---- run ----
  io::Progress progress(run.prepare_steps, last_step, talk);
  std::int64_t snapshots = 1;
  bool settled = false;
  while (system.step_index() < last_step && !settled) {
    domain.step();
    const std::int64_t step = system.step_index();
    if (step % control.series_every == 0) {
      record_series();
      settled = control.until_unbalanced_force && last.unbalanced_force < *control.until_unbalanced_force;
    }
    if (control.snapshot_every > 0 && step % control.snapshot_every == 0 && step < last_step) {
      snapshot.write(out, system);
      ++snapshots;
    }
    // The kinetic energy of the last time-series row: no collective call on rank 0 alone.
    if (progress.due(step)) progress.print(step, system.time(), "kinetic energy", last.kinetic_energy);
  }
  if (system.step_index() % control.series_every != 0) record_series();
  snapshot.write(out, system);
  ++snapshots;
  out.close();

  // ---- report ----
  const core::Diagnostics d = domain.diagnostics();
  if (mpi.rank() == 0)
    std::printf(
        "geospar run: steps=%lld time_s=%.6g kinetic_energy_J_per_m=%.6g contacts_per_disc=%.3f "
        "list_builds=%lld repartitions=%d snapshots=%lld wall_s=%.1f output=%s xdmf=%s csv=%s\n",
        static_cast<long long>(system.step_index()), system.time(), d.kinetic_energy, d.contacts_per_disc,
        static_cast<long long>(system.list_builds()), domain.repartitions(), static_cast<long long>(snapshots),
        progress.elapsed_s(), out.path().c_str(), out.xdmf_path().c_str(), out.csv_path().c_str());
  return 0;
}

}  // namespace geospar::drivers
