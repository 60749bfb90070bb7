// One HDF5 file per run, written collectively by every rank of a communicator
// (parallel HDF5, MPI-IO driver), with an XDMF index beside it for ParaView.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/storage/byte_archive.hpp"

namespace geospar::io {

// What a run records about itself; written as root attributes of the file.
struct RunMetadata {
  std::string deck_path;      // the deck as given on the command line
  std::string resolved_deck;  // the fully resolved deck (TOML text, defaults filled in)
  std::string command_line;   // argv joined by spaces
  std::string kind;           // deck kind: "simulation", "biaxial", "pullout", "bench"
  std::string version;        // geospar version
  std::string git_sha;        // git commit the binary was built from
  int ranks = 1;
  int threads = 1;
  std::vector<std::pair<std::string, std::string>> extra;  // more string attributes
};

// A column of real values: `components` values per row, rows = this rank's owned entries.
struct RealColumn {
  std::string name;
  std::span<const double> values;  // row-major, size = rows × components
  int components = 1;
  std::string unit;  // written as the dataset's "unit" attribute
};

// A column of 64-bit integers, one per row (gids, body gids, flags).
struct IntColumn {
  std::string name;
  std::span<const std::int64_t> values;
};

// One snapshot of one kind of entity ("discs", "sheet_nodes", ...): this rank's rows.
// The column named `position_column` (2 components) is the XDMF geometry.
// Segments (XDMF only): pairs of this rank's row indices, made global and gathered in
// rank order; when there are any the XDMF grid is a set of 2-node polylines instead
// of points, and `cell_entity` names the entity whose snapshot of the same index holds
// one row per segment in the same order (each rank's rows in its segments' order), its
// 1-component real columns `cell_columns` shown as cell data (a sheet's nodes as
// lines, coloured by the tension of its elements).
struct SnapshotTable {
  std::string entity = "discs";
  std::vector<RealColumn> real;
  std::vector<IntColumn> integer;
  std::string position_column = "position";
  std::vector<std::int64_t> segments;  // 2 per segment
  std::string cell_entity;
  std::vector<std::string> cell_columns;
};

// What a checkpoint keeps of an output file, to reopen it where the run was: the time
// series so far, the snapshots written of each entity and the XDMF index's grids.
struct OutputProgress {
  std::string path;
  std::vector<std::string> names, units;                        // the time-series columns
  std::vector<std::vector<double>> rows;                        // rows[c]: every row of column c so far
  std::vector<std::pair<std::string, std::int64_t>> snapshots;  // entity, snapshots written
  std::vector<char> xdmf;                                       // XdmfWriter::save
};
void write_progress(core::ByteWriter& out, const OutputProgress& progress);
OutputProgress read_progress(core::ByteReader& in);  // throws core::ArchiveError

// Every call marked collective is made by every rank of `comm`, in the same order; `comm`
// must outlive the object, which must be closed (or destroyed) before MPI_Finalize.
class OutputFile {
 public:
  // Collective. Creates (truncates) `path` and writes `meta` as attributes (rank 0's `meta`,
  // broadcast, so every rank writes the same). The XDMF and CSV go beside `path`.
  OutputFile(MPI_Comm comm, const std::string& path, const RunMetadata& meta);
  // Collective. Reopens the output of a checkpointed run (`at`, rank 0's, broadcast): its
  // time series cut back to the checkpoint's rows and written again from them (the CSV
  // too), the snapshots after the checkpoint's removed, the XDMF index the checkpoint's.
  // The time series is defined. Throws std::runtime_error on every rank when the file
  // cannot be opened, holds another run (`resolved_deck`) or fewer snapshots or columns
  // than the checkpoint.
  OutputFile(MPI_Comm comm, const OutputProgress& at, const std::string& resolved_deck);
  ~OutputFile();  // closes the file (writes the XDMF if not yet done)
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Collective. Names the time-series columns (SI unit strings beside them).
  void define_timeseries(const std::vector<std::string>& names, const std::vector<std::string>& units);
  // Collective. Appends one row; every rank passes the same (globally reduced) values.
  void append_timeseries(std::span<const double> values);

  // Collective. Writes /snapshots/<entity>/<index 6 digits>/<column> for every column,
  // each rank its rows at the offset given by an exclusive scan of row counts, with
  // attributes step and time on the group. Index = snapshots of this entity so far. If any
  // rank's table is malformed, or ranks disagree on its columns, every rank throws
  // std::invalid_argument. A snapshot without segments extends /xdmf/vertex_index (0..n-1,
  // the XDMF's Polyvertex connectivity) to its rows. The XDMF is rewritten (rank 0) after
  // every snapshot.
  void write_snapshot(std::int64_t step, double time, const SnapshotTable& table);

  // Collective. Writes root string attributes of the run's results (known at its end),
  // replacing any of the same name (a run restarted from a checkpoint of a finished one);
  // every rank passes the same pairs.
  void write_results(const std::vector<std::pair<std::string, std::string>>& results);

  // Collective. Flushes the time series and the file (a killed run's file is readable up
  // to here) and returns what a checkpoint keeps of it (the rows on rank 0 only).
  OutputProgress progress();

  // Collective. Flushes, writes the XDMF (rank 0) and the CSV of the time series, closes.
  // (Rank 0 appends to the CSV as rows are flushed; it exists if define_timeseries was called.)
  // A CSV or XDMF write failure on rank 0 is raised here, on every rank, as std::runtime_error.
  void close();

  const std::string& path() const { return path_; }
  MPI_Comm comm() const;
  std::string xdmf_path() const;  // path with .h5 replaced by .xdmf
  std::string csv_path() const;   // path with .h5 replaced by .csv

 private:
  struct Impl;
  Impl* impl_;
  std::string path_;
};

}  // namespace geospar::io
