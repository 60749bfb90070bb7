// What every deck-driven run shares (geospar run, geospar biaxial): reading the deck
// into a decomposed system, preparing its samples, activating cohesion, choosing the
// time step, and the output file's metadata. A driver adds its own tables and walls
// through RunHooks and then runs its own loop.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/storage/byte_archive.hpp"
#include "drivers/commands.hpp"
#include "drivers/prepared_store.hpp"
#include "drivers/run_loop.hpp"
#include "drivers/sample_preparation.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "io/deck/system_deck.hpp"
#include "io/output/output_file.hpp"
#include "parallel/domain/mpi_domain.hpp"

namespace geospar::drivers {

struct PreparedRun {
  std::optional<core::Engine> engine;   // from the decomposition on
  std::vector<io::SampleSpec> samples;  // as built: with their gids
  std::vector<PreparationReport> prepared;
  io::RunControl control;
  std::string resolved;  // the resolved deck (TOML)
  std::string title;
  double dt_critical = 0.0;  // s, after preparation
  std::int64_t prepare_steps = 0;
  std::string output;  // the output's path, absolute, once known before the run (preparation checkpoints)
  // A restart: the checkpoint, and its driver stream after the run's values (prepare_run):
  // the driver reads its own values from it, then the loop (LoopCheckpoints::resume).
  std::optional<io::Checkpoint> checkpoint;
  std::optional<core::ByteReader> resume;
};

struct RunHooks {
  // Before the shared sections are read: a driver's checks of the deck's tables (the
  // pull-out refuses the tables it makes). Throws DeckError.
  std::function<void(const io::DeckTable& root)> check_deck;
  // After the shared sections are read (before the checks across them and of unused
  // keys): the driver's own tables, and the specs it makes (walls, samples, a sheet).
  // Throws DeckError.
  std::function<void(const io::DeckTable& root, io::RunSpec& spec)> read_deck;
  // After the samples are prepared and the formwork removed, before cohesion is
  // activated (e.g. a consolidation). Throws std::invalid_argument for a collective error.
  std::function<void(PreparedRun& run)> after_preparation;
};

// The deck of a run, read once: options.deck with options.sets applied. Throws DeckError.
io::Deck open_deck(const RunOptions& options);

// A deck of `kind` read into its spec: the shared sections, hooks.check_deck before and
// hooks.read_deck after them, the checks across sections, every key used. Throws DeckError.
io::RunSpec read_run_spec(io::Deck& deck, const std::string& kind, const RunHooks& hooks);

// Runs `body` (deck reading); returns its status, or 2 after reporting a DeckError (or
// an std::invalid_argument, prefixed by the deck's path) once.
int collective_status(const RunOptions& options, const parallel::Communicator& mpi, const std::function<int()>& body);

// Builds, decomposes and prepares the spec; returns 0, or 2 after reporting a
// collective error (set-up) once. `resolved`: the resolved deck text, the record of
// the run. With options.check it stops (0, "geospar check: … ok" on rank 0) before
// the samples are prepared, and the driver then returns too.
// The preparation writes checkpoints where a sample is prepared (options.checkpoint_*,
// or a stop signal: it then returns status_checkpointed after saying so).
// A restart (options.restart): the checkpoint is read and checked against this run (its
// kind spec.kind and resolved deck), the engine resumed from it. One of the preparation
// goes on with the next sample, and the run's output is begun afresh at the path the
// checkpoint names (run.output). One of the run loop stops there: run.prepare_steps and
// dt_critical are read back (write_run_values), run.resume holds the driver's stream
// after them and run.checkpoint the output to reopen (open_output). Returns 2 after
// reporting once a checkpoint that cannot be used. With options.check it stops after
// reading it.
// The store of prepared states (prepared_store.hpp; options.prepared): a run that is not a
// restart restores its samples as prepared before when the store has `preparation_deck`
// (preparation_deck_text) of its kind, and otherwise stores them once prepared.
int prepare_run(const RunOptions& options, const parallel::Communicator& mpi, const io::RunSpec& spec,
                const std::string& resolved, const std::string& preparation_deck, const RunHooks& hooks,
                PreparedRun& run);

// What a checkpoint keeps of the PreparedRun, first in the driver's stream.
void write_run_values(core::ByteWriter& out, const PreparedRun& run);

// The loop's checkpoint settings from the options: the driver's values before the loop
// (`prefix`: write_run_values and the driver's), the resume stream on a restart.
LoopCheckpoints loop_checkpoints(const RunOptions& options, PreparedRun& run, const std::string& kind,
                                 core::ByteWriter prefix);

// The output file of the run: created with `meta`, or on a restart the checkpoint's
// output reopened. nullptr after reporting once an output that cannot be reopened.
std::unique_ptr<io::OutputFile> open_output(const RunOptions& options, const parallel::Communicator& mpi,
                                            const PreparedRun& run, const io::RunMetadata& meta);

// A run a stop signal ended after its checkpoint: says so on rank 0 (the checkpoint and
// how to go on) and returns status_checkpointed.
int report_checkpointed(const std::string& command, const core::Engine& engine, const parallel::Communicator& mpi,
                        const std::string& output);

// The banner of a run on rank 0 (version, ranks × threads, bodies, walls, dt, bonds).
void print_banner(const PreparedRun& run, const parallel::Communicator& mpi, bool talk);

// The output path (options.output or out/<deck stem>.h5; its folder made on rank 0)
// and the metadata every output file carries.
std::string output_path(const RunOptions& options, const parallel::Communicator& mpi);
io::RunMetadata run_metadata(const RunOptions& options, const parallel::Communicator& mpi, const PreparedRun& run,
                             const std::string& kind);

int thread_count();

}  // namespace geospar::drivers
