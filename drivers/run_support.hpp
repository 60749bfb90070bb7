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

#include "drivers/commands.hpp"
#include "drivers/sample_preparation.hpp"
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
int prepare_run(const RunOptions& options, const parallel::Communicator& mpi, const io::RunSpec& spec,
                const std::string& resolved, const RunHooks& hooks, PreparedRun& run);

// The banner of a run on rank 0 (version, ranks × threads, bodies, walls, dt, bonds).
void print_banner(const PreparedRun& run, const parallel::Communicator& mpi, bool talk);

// The output path (options.output or out/<deck stem>.h5; its folder made on rank 0)
// and the metadata every output file carries.
std::string output_path(const RunOptions& options, const parallel::Communicator& mpi);
io::RunMetadata run_metadata(const RunOptions& options, const parallel::Communicator& mpi, const PreparedRun& run,
                             const std::string& kind);

int thread_count();

}  // namespace geospar::drivers
