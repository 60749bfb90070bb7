// The subcommands of the geospar executable; each returns the process exit status
// (0 success, 1 run-time failure, 2 bad deck, arguments or checkpoint, 75 stopped by a
// signal after writing a checkpoint: drivers/stop_signals.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "parallel/mpi/communicator.hpp"

namespace geospar::io {
class Deck;
}

namespace geospar::drivers {

struct RunOptions {
  std::string deck;                   // path of the TOML deck
  std::string output;                 // HDF5 path; empty: out/<deck stem>.h5
  std::optional<std::int64_t> steps;  // stop when the step counter reaches this
  std::vector<std::string> sets;      // "key.path=value" deck overrides
  bool quiet = false;                 // no progress lines
  // The closing report lines (rank 0; a pull-out's and a biaxial test's end with their
  // result line). False for the runs of calibrate and study, which print a line per run
  // and keep the results in their tables.
  bool report = true;
  // --check: read and check the deck (every key, the geometry, the time step), then
  // stop before the samples are prepared; nothing is written. Status 0 or 2 as a run's.
  bool check = false;
  // The recorded loop's Performance printed at its end also when quiet (geospar bench).
  bool performance = false;
  // Checkpoints of the recorded loop (drivers/run_loop.hpp): every N steps, every M minutes
  // of wall time (0: never); a restart from one (its output goes on where it was).
  std::int64_t checkpoint_every = 0;
  double checkpoint_minutes = 0.0;
  std::string restart;
  // The store of prepared states (drivers/prepared_store.hpp): its folder, "none" for
  // none, empty for the default; entries beyond the limit go, least recently used first.
  std::string prepared;
  double prepared_limit_mb = 2048.0;
  std::string command_line;
};

// geospar prepared list|clean: the entries of a store of prepared states
// (drivers/prepared_store.hpp; `folder` as --prepared: empty for the default), the most
// recently used first, or every one removed.
struct PreparedOptions {
  std::string action;  // "list" or "clean"
  std::string folder;
};
int prepared_command(const PreparedOptions& options, const parallel::Communicator& mpi);

// geospar run DECK: the deck, read once, and its `kind` choose the driver
// ("simulation": run_deck; "pullout", "biaxial", "calibration", "study": as their own commands).
// The overloads with a `deck` take the deck read (options.sets applied) from there.
int run_any(const RunOptions& options, const parallel::Communicator& mpi);
int run_deck(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& deck);

// geospar biaxial DECK (deck kind "biaxial"): options.steps, when given, caps the
// shear's steps (the test stops at its axial strain limit or there). `result`, when given, receives the outcome (the
// same on every rank).
struct BiaxialResult {
  double sigma3 = 0.0;       // Pa
  double peak_q = 0.0;       // Pa: the largest moving mean of the deviator (BiaxialSpec::peak_window)
  double peak_strain = 0.0;  // axial strain at the middle of that window
  double raw_peak_q = 0.0;   // Pa: the largest deviator of any one step
  double end_q = 0.0;        // Pa: mean deviator over the last tenth of the axial strain (large-strain state)
  double porosity = 0.0;     // after consolidation, in the box the walls closed to
  double inertial_number = 0.0;
  double bulk_porosity = 0.0;  // a soil's sample: in its bulk when prepared (the soil's state's measure); else NaN
};
int biaxial_test(const RunOptions& options, const parallel::Communicator& mpi, BiaxialResult* result = nullptr);
int biaxial_test(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& deck);

// geospar calibrate DECK (deck kind "calibration"): biaxial tests of one biaxial deck
// at several confining stresses and seeds, side by side on groups of the ranks; the
// Mohr–Coulomb c and φ of their peak and large-strain states. With
// [calibration.inverse]: the search of contact parameters reaching a target c and φ
// (status 1 when max_iterations pass without reaching it).
int calibrate(const RunOptions& options, const parallel::Communicator& mpi);
int calibrate(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& deck);

// geospar pullout DECK (deck kind "pullout"): an anchorage pulled out of its trench until
// its peak is passed (io::PulloutSpec::peak); options.steps, when given, replaces the
// pull's cap (max_displacement / (speed·dt) steps). `result`, when given, receives the
// outcome (the same on every rank).
struct PulloutResult {
  double t_peak = 0.0;             // N/m: the largest moving mean of T over pull.peak_window of u
  double u_at_t_peak = 0.0;        // m: the middle of that window
  double t_max = 0.0;              // N/m: the largest pull tension of a row
  double u_at_t_max = 0.0;         // m: the head displacement at that row
  bool peak_passed = false;        // the peak passed ended the pull (else the cap)
  double pulled = 0.0;             // m: the head's displacement along the pull at the end
  double head_displacement = 0.0;  // m: the head's distance from its start, at the end
  double analytic = 0.0, analytic_runout = 0.0, analytic_legs = 0.0, analytic_with_bend_gain = 0.0;  // N/m
  std::int64_t steps = 0;  // the run's last step, the preparation's included
  // The mechanisms at T_peak (means over its window; core/anchorage/anchorage_mechanisms.hpp):
  double upper_face_resistance = 0.0, lower_face_resistance = 0.0;  // N/m, the run-out's
  double lip_ratio = 0.0;                                           // T_in / T_out at the trench's lip
  double near_leg_pressure = 0.0, far_leg_pressure = 0.0;           // K = σn / σv at the legs' mid-depth
  double front_wall_on_cover = 0.0;                                 // N/m
  double components_sum = 0.0;                                      // N/m, R_upper + R_lower + lip ratio · legs' shear
  double restated = 0.0;  // N/m, the frictional estimate with the measured K and friction
};
// What ended a pull, as its result line, attributes and study table say it: "peak" (passed) or "cap".
inline const char* pull_end_word(bool peak_passed) { return peak_passed ? "peak" : "cap"; }
int pullout(const RunOptions& options, const parallel::Communicator& mpi, PulloutResult* result = nullptr);
int pullout(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& deck,
            PulloutResult* result = nullptr);

// geospar study DECK (deck kind "study", io/deck/study_deck.hpp): the cases of a base
// deck, side by side on groups of the ranks; each case's outcome recorded in its folder
// (a case recorded done is not run again; one with a checkpoint goes on from it); then
// study.csv and study.h5. `only_case`: run that case alone on every rank (a SLURM
// array task); `collect`: no case run, the table from the records.
struct StudyOptions {
  std::optional<int> only_case;
  bool collect = false;
  bool slurm = false;  // write and submit the job array (cluster-scripts/slurm-study.sbatch)
};
int study(const RunOptions& options, const StudyOptions& study, const parallel::Communicator& mpi);

struct DiscBedOptions {
  int nx = 100;                 // lattice columns (the peer's NX)
  int ny = 200;                 // lattice rows (NY)
  std::int64_t settle = 80000;  // steps before timing
  std::int64_t steps = 10000;   // timed steps
  double skin = 0.2;            // Verlet skin (the peer's neighbor 0.2 bin)
};

int bench_disc_bed(const DiscBedOptions& options, const parallel::Communicator& mpi);

// geospar bench biaxial|pullout DECK: the deck's preparation as a run's, then
// options.steps steps of the shear or the pull, timed, with their Performance
// (performance_report.hpp) printed; the output goes to options.output (default
// out/bench-<deck stem>.h5).
int bench_biaxial(RunOptions options, const parallel::Communicator& mpi);
int bench_pullout(RunOptions options, const parallel::Communicator& mpi);

struct DiffOptions {
  std::string a;     // first output file
  std::string b;     // second output file
  double tol = 0.0;  // largest accepted |a − b|; 0: bitwise equal
};

// Rank 0 compares the files (io/diff/h5_diff.hpp) and prints one line per compared item and a
// summary; every rank returns rank 0's status: 0 within tol, 1 beyond, 2 unreadable or
// structurally different files.
int diff_files(const DiffOptions& options, const parallel::Communicator& mpi);

}  // namespace geospar::drivers
