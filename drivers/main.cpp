// geospar: the command line. Each subcommand is a thin driver (commands.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>
#include <tuple>

#include "core/system/engine.hpp"
#include "drivers/commands.hpp"
#include "drivers/stop_signals.hpp"
#include "geospar/build_info.hpp"
#include "parallel/mpi/errors.hpp"
#include "parallel/mpi/mpi_session.hpp"
#include "parallel/mpi/thread_count.hpp"

int main(int argc, char** argv) {
  const geospar::parallel::MpiSession session(argc, argv);
  const geospar::parallel::Communicator mpi = geospar::parallel::Communicator::world();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // whole lines, also into a batch job's log file
  geospar::parallel::configure_threads(mpi.comm());
  std::string command_line;
  for (int k = 0; k < argc; ++k) command_line += (k ? " " : "") + std::string(argv[k]);

  CLI::App app{"geospar: parallel 2D DEM–DSEM solver for geosynthetic-reinforced soil"};
  app.set_version_flag(
      "--version", std::string("geospar ") + geospar::build_info::version + " (" + geospar::build_info::git_sha + ")");
  app.require_subcommand(1);

  // The options every run subcommand takes: the deck, -o, --set, --quiet, --check; --steps
  // where a run has a step count (`steps_help` empty: none).
  const auto add_run_command = [&app, &command_line](const char* name, const char* help,
                                                     geospar::drivers::RunOptions& options, const char* deck_help,
                                                     const char* output_help, const char* set_help,
                                                     const char* steps_help) {
    options.command_line = command_line;
    CLI::App* cmd = app.add_subcommand(name, help);
    cmd->add_option("deck", options.deck, deck_help)->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", options.output, output_help);
    if (*steps_help) cmd->add_option("--steps", options.steps, steps_help)->check(CLI::NonNegativeNumber);
    cmd->add_option("--set", options.sets, set_help);
    cmd->add_flag("-q,--quiet", options.quiet, "No progress lines");
    cmd->add_flag("--check", options.check,
                  "Read and check the deck, then stop before preparing the samples (nothing written)");
    cmd->add_option("--prepared", options.prepared,
                    "The store of prepared states (default $GEOSPAR_PREPARED, else ~/.cache/geospar/prepared; "
                    "none: prepare every time)");
    cmd->add_option("--prepared-limit", options.prepared_limit_mb,
                    "The store's size in MB beyond which its least recently used entries go (default 2048)")
        ->check(CLI::PositiveNumber);
    return cmd;
  };
  const char* h5_help = "HDF5 output file (default out/<deck stem>.h5; .h5 appended when missing)";
  geospar::drivers::RunOptions run, biaxial, calibration, pull;
  // Checkpoints and restarts, for the runs with a recorded loop (drivers/run_loop.hpp).
  const auto add_checkpoint_options = [](CLI::App* cmd, geospar::drivers::RunOptions& options) {
    cmd->add_option("--checkpoint-every", options.checkpoint_every,
                    "Write a checkpoint every N steps of the recorded run (<output stem>.ckpt-<step>.h5; the newest "
                    "two are kept)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--checkpoint-minutes", options.checkpoint_minutes,
                    "Write a checkpoint every M minutes of wall time (what a cluster job sets)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--restart", options.restart,
                    "Go on from a checkpoint of this deck (any number of ranks); its output file goes on where it was")
        ->check(CLI::ExistingFile);
  };
  auto* run_cmd = add_run_command("run", "Run a deck (its `kind` says which test)", run, "TOML deck", h5_help,
                                  "Override a deck key: --set run.steps=1000 (repeatable)",
                                  "Run N steps after the sample preparation (default: run.steps)");
  auto* biaxial_cmd =
      add_run_command("biaxial", "Biaxial compression of a soil sample (deck kind \"biaxial\")", biaxial, "TOML deck",
                      h5_help, "Override a deck key: --set biaxial.confining_stress_kPa=100",
                      "Shear N steps at most (default: to biaxial.axial_strain_limit)");
  auto* calibrate_cmd =
      add_run_command("calibrate", "Biaxial tests at several confining stresses → Mohr–Coulomb c and φ", calibration,
                      "TOML deck (kind \"calibration\")", "Folder of the runs (default out/<deck stem>/)",
                      "Override a key of the calibration deck", "");
  auto* pullout_cmd = add_run_command("pullout", "Pull-out of a geosynthetic anchorage (deck kind \"pullout\")", pull,
                                      "TOML deck", h5_help, "Override a deck key: --set trench.depth=0.4 (repeatable)",
                                      "Pull N steps (default: to pull.max_displacement)");
  add_checkpoint_options(run_cmd, run);
  add_checkpoint_options(biaxial_cmd, biaxial);
  add_checkpoint_options(pullout_cmd, pull);
  add_checkpoint_options(calibrate_cmd, calibration);
  geospar::drivers::RunOptions study;
  geospar::drivers::StudyOptions study_mode;
  auto* study_cmd = add_run_command(
      "study", "Many cases of one base deck: the table and plots of their results (deck kind \"study\")", study,
      "TOML deck (kind \"study\")", "Folder of the cases (default out/<deck stem>/)",
      "Override a key of the study deck", "");
  study_cmd->add_option("--checkpoint-every", study.checkpoint_every, "Each case: a checkpoint every N steps")
      ->check(CLI::NonNegativeNumber);
  study_cmd->add_option("--checkpoint-minutes", study.checkpoint_minutes, "Each case: a checkpoint every M minutes")
      ->check(CLI::NonNegativeNumber);
  study_cmd->add_option("--case", study_mode.only_case, "Run case K alone, on every rank (a SLURM array task)")
      ->check(CLI::NonNegativeNumber);
  study_cmd->add_flag("--collect", study_mode.collect, "Run no case: the table from the cases' records");
  study_cmd->add_flag("--slurm", study_mode.slurm,
                      "Submit a SLURM job array, one task per case, and a job that collects the table after it");

  geospar::drivers::PreparedOptions prepared;
  auto* prepared_cmd = app.add_subcommand("prepared", "The store of prepared states: list its entries, or clean it");
  prepared_cmd->add_option("action", prepared.action, "list or clean")
      ->required()
      ->check(CLI::IsMember({"list", "clean"}));
  prepared_cmd->add_option("--prepared", prepared.folder, "The store (default as the runs')");

  geospar::drivers::DiscBedOptions bed;
  auto* bench_cmd = app.add_subcommand("bench", "Throughput benchmarks beside a peer code");
  bench_cmd->require_subcommand(1);
  auto* bed_cmd = bench_cmd->add_subcommand("disc-bed", "2D disc bed under gravity (the LAMMPS peer deck)");
  bed_cmd->add_option("--nx", bed.nx, "Lattice columns")->check(CLI::PositiveNumber);
  bed_cmd->add_option("--ny", bed.ny, "Lattice rows")->check(CLI::PositiveNumber);
  bed_cmd->add_option("--settle", bed.settle, "Steps before timing")->check(CLI::NonNegativeNumber);
  bed_cmd->add_option("--steps", bed.steps, "Timed steps")->check(CLI::PositiveNumber);
  bed_cmd->add_option("--skin", bed.skin, "Verlet skin")->check(CLI::PositiveNumber);
  // The real workloads: a deck's preparation, then N timed steps of its shear or pull.
  geospar::drivers::RunOptions bench_biaxial, bench_pullout;
  for (auto [name, help, options, deck_help] :
       {std::tuple{"biaxial", "The shear of a biaxial test (drivers/decks/biaxial-sand.toml: 4000 clusters)",
                   &bench_biaxial, "Biaxial deck"},
        std::tuple{"pullout", "The pull of a pull-out, sheet included (drivers/decks/demo.toml)", &bench_pullout,
                   "Pull-out deck"}}) {
    options->command_line = command_line;
    options->steps = 2000;
    auto* cmd = bench_cmd->add_subcommand(name, help);
    cmd->add_option("deck", options->deck, deck_help)->required()->check(CLI::ExistingFile);
    cmd->add_option("--steps", options->steps, "Timed steps (default 2000)")->check(CLI::PositiveNumber);
    cmd->add_option("--set", options->sets, "Override a deck key (repeatable)");
    cmd->add_option("-o,--output", options->output, "HDF5 output (default out/bench-<deck stem>.h5)");
    cmd->add_option("--prepared", options->prepared, "The store of prepared states, as the runs' (none: prepare)");
  }

  geospar::drivers::DiffOptions diff;
  auto* diff_cmd = app.add_subcommand("diff", "Compare two output files (snapshot rows by gid): exit 0 within --tol");
  diff_cmd->add_option("a", diff.a, "First HDF5 output file")->required()->check(CLI::ExistingFile);
  diff_cmd->add_option("b", diff.b, "Second HDF5 output file")->required()->check(CLI::ExistingFile);
  // A negative --tol is refused by diff_files, with a sentence (status 2).
  diff_cmd->add_option("--tol", diff.tol, "Largest accepted |a - b| (default 0: bitwise equal)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every rank parsed the same argv; only rank 0 prints the help or the error.
    std::ostringstream sink;
    const int status = mpi.rank() == 0 ? app.exit(e) : app.exit(e, sink, sink);
    return status == 0 ? 0 : 2;
  }
  // An exception that escapes a driver was raised on some ranks only (collective
  // errors are handled inside the drivers): abort them all rather than hang.
  // A stop signal checkpoints a run with a recorded loop (drivers/stop_signals.hpp).
  if (*run_cmd || *biaxial_cmd || *pullout_cmd || *calibrate_cmd || *study_cmd)
    geospar::drivers::install_stop_signals();
  try {
    if (*run_cmd) return geospar::drivers::run_any(run, mpi);
    if (*biaxial_cmd) return geospar::drivers::biaxial_test(biaxial, mpi);
    if (*pullout_cmd) return geospar::drivers::pullout(pull, mpi);
    if (*calibrate_cmd) return geospar::drivers::calibrate(calibration, mpi);
    if (*study_cmd) return geospar::drivers::study(study, study_mode, mpi);
    if (*bed_cmd) return geospar::drivers::bench_disc_bed(bed, mpi);
    if (*bench_cmd->get_subcommand("biaxial")) return geospar::drivers::bench_biaxial(bench_biaxial, mpi);
    if (*bench_cmd->get_subcommand("pullout")) return geospar::drivers::bench_pullout(bench_pullout, mpi);
    if (*diff_cmd) return geospar::drivers::diff_files(diff, mpi);
    if (*prepared_cmd) return geospar::drivers::prepared_command(prepared, mpi);
  } catch (const geospar::core::StepFault& e) {  // every rank alike: the run stops, the output closed
    if (mpi.rank() == 0)
      std::fprintf(stderr, "geospar: error: the run stopped at step %lld: %s\n", static_cast<long long>(e.step()),
                   e.what());
    return 1;
  } catch (const std::exception& e) {
    geospar::parallel::local_fatal(e.what());
  }
  return 2;
}
