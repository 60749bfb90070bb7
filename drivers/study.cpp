// geospar study DECK: a base deck run as many cases (io/deck/study_deck.hpp), side by
// side on groups of the ranks as calibrate runs its tests; each case's outcome recorded
// in the study's folder (study_table.hpp), then study.csv and study.h5. A re-run skips
// the cases recorded done and restarts the interrupted ones from their newest
// checkpoint; a failed case (a bad value in the sweep, a preparation that cannot reach
// its target, a run-time fault) is a row with its message, and the others go on.
// `--case K` runs case K alone (a SLURM array task, cluster-scripts/slurm-study.sbatch);
// `--collect` writes the table from the records; `--slurm` submits the array and its
// collecting job.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/system/engine.hpp"
#include "drivers/commands.hpp"
#include "drivers/grouped_runs.hpp"
#include "drivers/run_support.hpp"
#include "drivers/stop_signals.hpp"
#include "drivers/study_table.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "io/deck/deck_reader.hpp"
#include "parallel/mpi/errors.hpp"
#include "parallel/mpi/root_broadcast.hpp"

namespace geospar::drivers {

namespace fs = std::filesystem;

namespace {

constexpr const char* study_record_format = "geospar study";

// The options of one case's run: the base deck with the case's values, its output in
// the study's folder, the study's checkpoint options; a restart from the case's newest
// checkpoint when it has one.
RunOptions case_options(const io::StudySpec& spec, const io::StudyCase& c, const RunOptions& options,
                        const fs::path& folder) {
  RunOptions run = member_options(options, spec.base_deck, (folder / (c.name() + ".h5")).string(), !options.check);
  run.sets = c.sets(spec.sets, spec.seed_key);
  return run;
}

// Runs one case on `part` (collective over it).
CaseOutcome run_case(const io::StudySpec& spec, const RunOptions& run, const parallel::Communicator& part) {
  CaseOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  try {
    outcome.status = spec.base_kind == "pullout" ? pullout(run, part, &outcome.result) : run_any(run, part);
  } catch (const core::StepFault& e) {  // every rank of the part alike
    outcome.status = 1;
    outcome.message = "the run stopped at step " + std::to_string(e.step()) + ": " + e.what();
  }
  outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (outcome.status != 0 && outcome.status != status_checkpointed && outcome.message.empty())
    outcome.message = parallel::last_collective_error();
  if (outcome.status != 0 && outcome.message.empty())
    outcome.message = outcome.status == status_checkpointed ? "stopped by a signal after a checkpoint"
                                                            : "status " + std::to_string(outcome.status);
  return outcome;
}

// --check: every case's resolved deck checked by its driver. Returns 0, or 2 when one fails.
int check_cases(const io::StudySpec& spec, const RunOptions& options, const parallel::Communicator& mpi) {
  int failed = 0;
  for (const io::StudyCase& c : spec.cases) {
    if (run_any(case_options(spec, c, options, {}), mpi) == 0) continue;
    ++failed;
    if (mpi.rank() == 0) std::fprintf(stderr, "geospar study: %s does not check (above)\n", c.name().c_str());
  }
  if (mpi.rank() == 0)
    std::printf("geospar study: %s: %zu case(s) of %s checked: %s\n", options.deck.c_str(), spec.cases.size(),
                spec.base_deck.c_str(), failed == 0 ? "ok" : (std::to_string(failed) + " failed").c_str());
  return failed == 0 ? 0 : 2;
}

// The folder's record names the study it is of: refused when it holds another's.
// Collective; returns 0 or 2.
int claim_folder(const io::StudySpec& spec, const fs::path& folder, const parallel::Communicator& mpi) {
  const fs::path record = folder / "study.ckpt.h5";
  std::string problem;
  if (mpi.rank() == 0) {
    try {
      fs::create_directories(folder);
      if (fs::exists(record)) {
        if (io::read_record(record.string(), study_record_format).resolved_deck != spec.resolved)
          problem = "the folder " + folder.string() +
                    " holds the cases of another study (another deck or --set values): give another -o";
      } else {
        io::write_record(record.string(), study_record_format, spec.resolved, {});
      }
    } catch (const std::exception& e) {
      problem = record.string() + ": " + e.what();
    }
  }
  if (!parallel::broadcast_flag(mpi.comm(), !problem.empty())) return 0;
  parallel::report_collective_error(mpi.comm(), problem.empty() ? "the study's folder cannot be used" : problem);
  return 2;
}

std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted.append(c == '\'' ? "'\\''" : std::string(1, c));
  return quoted.append("'");
}

// --slurm: the job array (one task per case) and its collecting job, through sbatch.
int submit(const io::StudySpec& spec, const RunOptions& options, const fs::path& folder,
           const parallel::Communicator& mpi) {
  if (mpi.rank() != 0) return 0;
  const char* from_env = std::getenv("GEOSPAR_SLURM_STUDY");
  const std::string script = from_env ? from_env : GEOSPAR_SLURM_STUDY_SCRIPT;
  std::string args = shell_quoted(script);
  args.append(" ").append(shell_quoted(fs::absolute(options.deck).string()));
  args.append(" ").append(shell_quoted(fs::absolute(folder).string()));
  std::string array = "sbatch --parsable --array=0-";
  array.append(std::to_string(spec.cases.size() - 1)).append(" ").append(args);
  std::printf("geospar study: %s\n", array.c_str());
  if (std::system("command -v sbatch > /dev/null 2>&1") != 0) {
    std::fprintf(stderr,
                 "geospar: error: no sbatch on this machine: run each case with `geospar study %s -o %s --case K` "
                 "(K = 0 … %zu), then `--collect`\n",
                 options.deck.c_str(), folder.string().c_str(), spec.cases.size() - 1);
    return 2;
  }
  FILE* pipe = popen(array.c_str(), "r");
  char id[64] = "";
  const bool read = pipe && std::fgets(id, sizeof id, pipe) != nullptr;
  if (pipe == nullptr || pclose(pipe) != 0 || !read) {
    std::fprintf(stderr, "geospar: error: sbatch refused the job array\n");
    return 2;
  }
  const std::string job(id, std::strcspn(id, ";\n"));  // "<job id>[;cluster]"
  std::string collect = "sbatch --dependency=afterany:";
  collect.append(job).append(" --export=ALL,GEOSPAR_STUDY_COLLECT=1 ").append(args);
  std::printf("geospar study: %s\n", collect.c_str());
  return std::system(collect.c_str()) == 0 ? 0 : 2;
}

}  // namespace

int study(const RunOptions& options, const StudyOptions& study, const parallel::Communicator& mpi) {
  io::StudySpec spec;
  if (const int status = collective_status(options, mpi,
                                           [&] {
                                             io::Deck deck = open_deck(options);
                                             spec = io::read_study_deck(deck, options.deck);
                                             return 0;
                                           });
      status != 0)
    return status;
  if (study.only_case && (*study.only_case < 0 || *study.only_case >= static_cast<int>(spec.cases.size()))) {
    parallel::report_collective_error(mpi.comm(), options.deck + ": --case " + std::to_string(*study.only_case) +
                                                      ": the study has cases 0 to " +
                                                      std::to_string(spec.cases.size() - 1));
    return 2;
  }
  if (options.check) return check_cases(spec, options, mpi);
  const fs::path folder = runs_folder(options);
  if (const int status = claim_folder(spec, folder, mpi); status != 0) return status;
  if (study.slurm) return submit(spec, options, folder, mpi);
  const bool talk = mpi.rank() == 0 && !options.quiet;
  if (talk && !study.collect) {
    if (!spec.title.empty()) std::printf("%s\n", spec.title.c_str());
    std::printf("study: %zu case(s) of %s on %d rank(s), in %s\n", spec.cases.size(), spec.base_deck.c_str(),
                mpi.size(), folder.string().c_str());
  }

  // ---- the cases, side by side (or the one of --case) ----
  int status = 0;
  if (!study.collect) {
    std::vector<int> mine;
    for (int i = 0; i < static_cast<int>(spec.cases.size()); ++i)
      if (!study.only_case || i == *study.only_case) mine.push_back(i);
    // A failed case is recorded and the others go on: only a stop ends a group's loop.
    status = run_side_by_side(mpi, static_cast<int>(mine.size()), [&](int k, const parallel::Communicator& part) {
      const io::StudyCase& c = spec.cases[static_cast<std::size_t>(mine[static_cast<std::size_t>(k)])];
      const std::optional<CaseOutcome> recorded =
          part.rank() == 0 ? read_case_record(spec, c, folder) : std::optional<CaseOutcome>{};
      if (parallel::broadcast_flag(part.comm(), recorded && recorded->status == 0)) return 0;  // done before
      const CaseOutcome outcome = run_case(spec, case_options(spec, c, options, folder), part);
      if (outcome.status == status_checkpointed) return status_checkpointed;
      if (part.rank() == 0) {
        write_case_record(spec, c, folder, outcome);
        if (!options.quiet) {
          std::string values;
          for (const std::string& set : c.sets({}, spec.seed_key)) values.append(values.empty() ? "" : " ").append(set);
          std::printf("  %s (%s) on %d rank(s): %s", c.name().c_str(), values.c_str(), part.size(),
                      status_word(outcome.status));
          if (outcome.status == 0 && spec.base_kind == "pullout")
            std::printf(", T_peak = %.4f kN/m (T_max %.4f), %s at u = %.4g m", outcome.result.t_peak * 1e-3,
                        outcome.result.t_max * 1e-3, outcome.result.peak_passed ? "peak passed" : "cap reached",
                        outcome.result.pulled);
          if (outcome.status != 0) std::printf(": %s", outcome.message.c_str());
          std::printf(" (%.1f s)\n", outcome.wall_s);
          std::fflush(stdout);
        }
      }
      return 0;
    });
    if (status == status_checkpointed) {
      if (mpi.rank() == 0)
        std::printf(
            "geospar study: stopped by signal %d: the running cases left checkpoints; not finished (status %d); "
            "run the same command again to go on\n",
            stop_signal(), status);
      return status;
    }
    if (study.only_case) return 0;  // the collecting job writes the table
  }

  // ---- the table ----
  int done = 0;
  if (mpi.rank() == 0) {
    done = write_study_table(spec, folder);
    std::printf("study: %d of %zu case(s) done; table %s, %s (plots: /usr/bin/python3 io/scripts/plot_study.py %s)\n",
                done, spec.cases.size(), (folder / "study.csv").string().c_str(),
                (folder / "study.h5").string().c_str(), folder.string().c_str());
  }
  done = parallel::broadcast_int(mpi.comm(), done);
  return done == static_cast<int>(spec.cases.size()) ? 0 : 1;
}

}  // namespace geospar::drivers
