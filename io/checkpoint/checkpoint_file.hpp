// A checkpoint: one HDF5 file holding everything a run needs to go on from the step it
// was written at — the engine's state (core/system/state_archive.hpp: bodies, discs,
// contact histories and bonds, walls and servos, sheets, the contact table, the clock),
// the driver's own state, the resolved deck and the output file's progress (its time
// series so far). Written by rank 0 to `<path>.tmp`, flushed and renamed, so a
// checkpoint under its name is always whole; read on any number of ranks.
//
// Layout (layout 3: contact histories with a scalar shear force; files of layouts 1
// and 2, whose histories hold shear vectors, are refused with a message naming them):
//   /                  attributes format ("geospar checkpoint"), layout, version,
//                      git_sha, kind, stage ("preparation": written between two
//                      samples' preparations, the output not yet begun; "run": in the
//                      run loop), step, time (s), ranks (of the run that wrote it)
//   /deck_resolved     bytes: the resolved deck (TOML)
//   /state/shared      bytes: write_shared_state
//   /state/piece_<r>   bytes: write_owned_state of rank r
//   /driver            bytes: the driver's stream
//   /output            bytes: io::write_progress (a preparation's: its path only)
// Every byte dataset has an attribute fnv1a64, its checksum.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/system/state_archive.hpp"
#include "io/output/output_file.hpp"

namespace geospar::io {

// A checkpoint that cannot be used: missing, damaged, of another layout or version, of
// another deck or kind of run. Raised on every rank alike.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int checkpoint_layout = 3;

enum class CheckpointStage { preparation, run };

struct Checkpoint {
  std::string kind;  // deck kind of the run
  CheckpointStage stage = CheckpointStage::run;
  std::string resolved_deck;  // TOML
  std::string version, git_sha;
  std::int64_t step = 0;
  double time = 0.0;
  int ranks = 0;
  std::vector<char> shared;               // write_shared_state
  std::vector<std::vector<char>> pieces;  // write_owned_state, one per rank of the writer
  std::vector<char> driver;               // the driver's own stream
  OutputProgress output;

  // The saved engine state as a set-up and its contact histories (Engine::resume).
  // Throws CheckpointError for streams that do not read back.
  core::ResumedState state() const;
};

// `<output stem>.ckpt-<step>.h5` beside the output.
std::string checkpoint_path(const std::string& output_path, std::int64_t step);
// The checkpoints of that output, by step, oldest first.
std::vector<std::pair<std::int64_t, std::string>> checkpoints_of(const std::string& output_path);

// Collective over the ranks of `out`. Writes a checkpoint of `state` at `path` (rank 0
// writes; `driver` is rank 0's) with `out`'s progress (flushed first), then removes the
// checkpoints of `out` but the newest `keep`. Throws std::runtime_error on every rank
// when rank 0 cannot write it.
void write_checkpoint(OutputFile& out, const std::string& path, const std::string& kind,
                      const std::string& resolved_deck, const core::SystemState& state, const std::vector<char>& driver,
                      int keep = 2);
// The same before the output is begun (stage "preparation"): `output` is the path the
// run's output will have (absolute); the checkpoints of that output but the newest
// `keep` are removed. Collective over `comm`.
void write_preparation_checkpoint(MPI_Comm comm, const std::string& output, const std::string& path,
                                  const std::string& kind, const std::string& resolved_deck,
                                  const core::SystemState& state, const std::vector<char>& driver, int keep = 2);

// Collective. Rank 0 reads and checks the file, every rank receives it. Throws
// CheckpointError (every rank, the same message) for a missing, foreign or damaged file
// or one of another layout or geospar version.
Checkpoint read_checkpoint(MPI_Comm comm, const std::string& path);

// A record: a small file of a driver that runs others (a calibration's folder, each of
// its finished tests): attribute `format`, the resolved deck and one byte stream, both
// with checksums. Written by one rank, through a temporary name, flushed and renamed;
// read_record throws CheckpointError for a missing, damaged or foreign file (another
// format). read_record is local; the caller makes it collective.
void write_record(const std::string& path, const std::string& format, const std::string& resolved_deck,
                  const std::vector<char>& bytes);
struct Record {
  std::string resolved_deck;
  std::vector<char> bytes;
};
Record read_record(const std::string& path, const std::string& format);

}  // namespace geospar::io
