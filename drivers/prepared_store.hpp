// The store of prepared states: the state a run reaches when its samples are prepared (a
// checkpoint of stage "preparation", io/checkpoint/checkpoint_file.hpp), kept in a folder
// under the key of everything that preparation read, so that a later run of the same key
// restores it instead of preparing again. Restored, a run goes on bitwise as the run that
// prepared it (a restart from a preparation checkpoint does: restart_identity.sh).
//
// The key: the kind of run, the preparation's deck text (the resolved deck, every key
// and default, less the keys the driver reads only after the preparation:
// preparation_deck_text) and the build (a hash of the executable's bytes: another build,
// even of the same commit, prepares again). An entry is <folder>/<16 hex digits>.h5, the
// FNV-1a hash of the key; the checkpoint in it names its kind and holds its deck text,
// both compared when it is found. An entry is written as a checkpoint is (a temporary of
// the writer's own, renamed into place), so runs that share a store never see half an
// entry; a store larger than its limit loses its least recently used entries.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/system/system_state.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "io/deck/deck_reader.hpp"

namespace geospar::drivers {

// The keys of [run] that no preparation reads: the step count and stop of the run after
// it, and its outputs' cadence.
inline const std::vector<std::string> run_keys_after_preparation = {"run.steps", "run.until", "run.series_every",
                                                                    "run.snapshot_every"};

// The deck text a preparation's key is made of: the resolved deck without
// `after_preparation` (dotted keys or tables the driver reads only after the preparation).
std::string preparation_deck_text(const io::Deck& deck, const std::vector<std::string>& after_preparation);

// The store's folder: `option` (--prepared), else $GEOSPAR_PREPARED, else
// $XDG_CACHE_HOME/geospar/prepared, else $HOME/.cache/geospar/prepared; none when the
// one chosen is "none", or when there is no home.
std::optional<std::filesystem::path> prepared_store_folder(const std::string& option);

struct PreparedEntry {
  std::filesystem::path path;
  std::uintmax_t bytes = 0;
  std::filesystem::file_time_type used;  // its last write or restore
};

// The store's files (one process: rank 0 of a run).
class PreparedStore {
 public:
  PreparedStore(std::filesystem::path folder, std::uintmax_t limit_bytes)
      : folder_(std::move(folder)), limit_bytes_(limit_bytes) {}

  const std::filesystem::path& folder() const { return folder_; }
  // <folder>/<fnv1a64 of the build, kind and deck text, 16 hex digits>.h5
  std::filesystem::path entry_path(const std::string& kind, const std::string& deck_text) const;
  // After `entry` is written: marked used, then, while the store is above its limit, its
  // least recently used other entries removed.
  void commit(const std::filesystem::path& entry) const;
  void mark_used(const std::filesystem::path& entry) const;
  // Its entries, the most recently used first.
  std::vector<PreparedEntry> entries() const;
  // Removes every entry and every temporary one left by a writer that stopped; returns
  // how many files went.
  std::size_t clean() const;

 private:
  std::filesystem::path folder_;
  std::uintmax_t limit_bytes_;
};

// The prepared state stored for this run, read on every rank: nullopt when none is stored
// or when the entry cannot be used (damaged, of another layout, of another key under the
// same name: it is removed, after saying so when `talk`). Collective over `comm`; `entry`
// is read on rank 0.
std::optional<io::Checkpoint> find_prepared(MPI_Comm comm, const PreparedStore& store,
                                            const std::filesystem::path& entry, const std::string& kind,
                                            const std::string& deck_text, bool talk);

// Stores `state` (its preparation reports in `driver`) as `entry`. A store that cannot be
// written is said (rank 0) and the run goes on. Collective over `comm`.
void store_prepared(MPI_Comm comm, const PreparedStore& store, const std::filesystem::path& entry,
                    const std::string& kind, const std::string& deck_text, const core::SystemState& state,
                    const std::vector<char>& driver, bool talk);

}  // namespace geospar::drivers
