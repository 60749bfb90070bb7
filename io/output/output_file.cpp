// Parallel HDF5 output of one run (metadata, time series, snapshots) with its XDMF and CSV.
#include "io/output/output_file.hpp"

#include "io/output/h5_attributes.hpp"
#include "io/output/h5_check.hpp"
#include "io/output/timeseries_csv.hpp"
#include "io/output/xdmf_writer.hpp"
#include "parallel/mpi/mpi_check.hpp"
#include "parallel/mpi/root_broadcast.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace geospar::io {
namespace {

// File layout:
//   /                             attributes: every RunMetadata field and the extra pairs
//   /deck/resolved                the resolved deck, one string
//   /timeseries/<column>          (rows) double, extendible, attribute "unit"
//   /snapshots/<entity>/<index>/  attributes step (int64) and time (double, s)
//       <real column>             (rows) or (rows, components) double, attribute "unit"
//       <integer column>          (rows) int64
//   /xdmf/vertex_index            (n) int64 0..n-1, extendible: the connectivity of the XDMF's
//                                 Polyvertex grids, n the most rows of such a snapshot so far
// Rows of a snapshot are in rank order (rank 0's rows first), each rank's in its own order.

constexpr std::size_t timeseries_block_rows = 256;  // rows buffered before a collective write
constexpr hsize_t timeseries_chunk_rows = 1024;     // chunk length of a time-series dataset
constexpr hsize_t vertex_index_chunk_min = 1024;    // chunk length of /xdmf/vertex_index: the first
constexpr hsize_t vertex_index_chunk_max = 65536;   // snapshot's rows, within these bounds

// Names that become HDF5 links and XDMF paths: letters, digits, '_', '-', '.'; not only dots.
bool valid_name(std::string_view name) {
  if (name.find_first_not_of('.') == std::string_view::npos) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
}

// Rank 0's metadata on every rank, so that every rank writes identical attributes.
RunMetadata bcast_metadata(MPI_Comm comm, const RunMetadata& meta) {
  RunMetadata m = meta;
  for (std::string* field : {&m.deck_path, &m.resolved_deck, &m.command_line, &m.kind, &m.version, &m.git_sha}) {
    parallel::broadcast_text(comm, *field);
  }
  std::array<int, 2> counts{m.ranks, m.threads};
  GEOSPAR_MPI(MPI_Bcast(counts.data(), 2, MPI_INT, 0, comm));
  m.ranks = counts[0];
  m.threads = counts[1];
  unsigned long long extras = m.extra.size();
  GEOSPAR_MPI(MPI_Bcast(&extras, 1, MPI_UNSIGNED_LONG_LONG, 0, comm));
  m.extra.resize(extras);
  for (auto& [key, value] : m.extra) {
    parallel::broadcast_text(comm, key);
    parallel::broadcast_text(comm, value);
  }
  return m;
}

constexpr std::array<std::string_view, 8> metadata_names = {"deck_path", "resolved_deck", "command_line", "kind",
                                                            "version",   "git_sha",       "ranks",        "threads"};

void validate_extra(const RunMetadata& meta) {
  for (std::size_t i = 0; i < meta.extra.size(); ++i) {
    const std::string& key = meta.extra[i].first;
    const bool reserved = std::find(metadata_names.begin(), metadata_names.end(), key) != metadata_names.end();
    bool repeated = false;
    for (std::size_t j = 0; j < i; ++j) repeated = repeated || meta.extra[j].first == key;
    if (key.empty() || reserved || repeated) {
      throw std::invalid_argument("OutputFile: extra metadata key '" + key + "' is empty, repeated or a reserved name");
    }
  }
}

// FNV-1a over the parts of a snapshot table that every rank must pass identically.
class SchemaHash {
 public:
  void add(std::string_view text) {
    for (char c : text) mix(static_cast<unsigned char>(c));
    mix(0xff);  // separator: ("ab","c") and ("a","bc") differ
  }
  void add(long long number) {
    for (int byte = 0; byte < 8; ++byte) mix(static_cast<unsigned char>(number >> (8 * byte)));
  }
  unsigned long long value() const { return hash_; }

 private:
  void mix(unsigned char byte) {
    hash_ ^= byte;
    hash_ *= 1099511628211ULL;
  }
  unsigned long long hash_ = 14695981039346656037ULL;
};

unsigned long long schema_hash(const SnapshotTable& table) {
  SchemaHash hash;
  hash.add(table.entity);
  hash.add(table.position_column);
  for (const RealColumn& column : table.real) {
    hash.add(column.name);
    hash.add(static_cast<long long>(column.components));
    hash.add(column.unit);
  }
  hash.add(static_cast<long long>(table.integer.size()));
  for (const IntColumn& column : table.integer) hash.add(column.name);
  return hash.value();
}

// What is wrong with this rank's table, or "" (rows set to this rank's row count).
std::string table_problem(const SnapshotTable& table, std::size_t& rows) {
  rows = 0;
  if (!valid_name(table.entity)) return "entity name '" + table.entity + "' is not a valid name";
  const auto position = std::find_if(table.real.begin(), table.real.end(),
                                     [&](const RealColumn& c) { return c.name == table.position_column; });
  if (position == table.real.end() || position->components != 2) {
    return "entity '" + table.entity + "' has no 2-component real column '" + table.position_column +
           "' for the positions";
  }
  rows = position->values.size() / 2;
  std::vector<std::string_view> names;
  names.reserve(table.real.size() + table.integer.size());
  const auto check_name = [&](const std::string& name) -> std::string {
    if (!valid_name(name)) return "column name '" + name + "' is not a valid name";
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      return "column '" + name + "' appears twice";
    }
    names.push_back(name);
    return "";
  };
  for (const RealColumn& column : table.real) {
    if (std::string problem = check_name(column.name); !problem.empty()) return problem;
    if (column.components < 1 || column.values.size() != rows * static_cast<std::size_t>(column.components)) {
      return "column '" + column.name + "' holds " + std::to_string(column.values.size()) + " values, not " +
             std::to_string(rows) + " rows of " + std::to_string(column.components);
    }
  }
  for (const IntColumn& column : table.integer) {
    if (std::string problem = check_name(column.name); !problem.empty()) return problem;
    if (column.values.size() != rows) {
      return "column '" + column.name + "' holds " + std::to_string(column.values.size()) + " values, not " +
             std::to_string(rows);
    }
  }
  return "";
}

}  // namespace

struct OutputFile::Impl {
  Impl(MPI_Comm comm_in, const std::string& path, std::string xdmf_file, std::string csv_file, const RunMetadata& meta);
  // Reopens a checkpointed run's file (OutputFile's reopening constructor).
  Impl(MPI_Comm comm_in, const OutputProgress& at, const std::string& resolved_deck, std::string xdmf_file,
       std::string csv_file);

  void require_open(const char* call) const {
    if (closed) throw std::logic_error(std::string("OutputFile::") + call + " after close()");
  }
  // Records a rank-0 CSV or XDMF failure; close() raises the first one on every rank.
  void defer(const std::exception& error) {
    if (deferred_error.empty()) deferred_error = error.what();
  }
  void flush_timeseries();
  // Collective: rank 0 writes rows [first, first + rows) of a time-series column from
  // `values` (the others take part with nothing selected).
  void write_rows(hid_t dataset, hsize_t first, hsize_t rows, const double* values);
  // Creates dataset `name` of shape (total[, components]) in `group` and writes this rank's
  // `rows` rows at row `offset`, collectively. Returns the open dataset.
  H5Id write_column(hid_t group, const std::string& name, const void* data, int components, hsize_t offset,
                    hsize_t rows, hsize_t total, hid_t file_type, hid_t memory_type);
  // Collective: makes /xdmf/vertex_index at least `rows` long (created on first use).
  void extend_vertex_index(hsize_t rows);
  void write_xdmf();
  void close();
  H5Id file_access() const;  // parallel (MPI-IO) access on comm
  void make_properties();    // transfer, contiguous, ordered
  void reopen_timeseries(const OutputProgress& at);
  void reopen_snapshots(const OutputProgress& at);

  MPI_Comm comm;
  int rank = 0;
  int size = 1;
  H5Id file;
  H5Id transfer;    // dataset transfer: collective MPI-IO
  H5Id contiguous;  // dataset creation: contiguous, no fill
  H5Id ordered;     // group creation: links listed in creation order
  H5Id timeseries_group;
  H5Id snapshots_group;
  H5Id vertex_index;        // /xdmf/vertex_index, once made
  hsize_t vertex_rows = 0;  // its length

  bool timeseries_defined = false;
  std::vector<H5Id> timeseries;              // one dataset per column
  std::vector<std::vector<double>> pending;  // pending[c]: buffered rows of column c
  std::size_t pending_rows = 0;
  hsize_t written_rows = 0;  // rows already in the datasets
  // Their length. It only grows while the file is open (a reopened file's may hold rows
  // beyond written_rows, which are written again) and is cut to written_rows at close:
  // HDF5 fills the part of a chunk a shrink cuts off, and in parallel mode that fill
  // may land after rows written into the same chunk since.
  hsize_t extent = 0;
  std::vector<std::string> names, units;      // of the time-series columns
  std::vector<std::vector<double>> all_rows;  // rank 0: all_rows[c], every row of column c so far

  std::map<std::string, std::int64_t> snapshot_counts;  // entity → snapshots written

  std::string xdmf_path;
  std::string csv_path;
  XdmfWriter xdmf;    // rank 0
  TimeseriesCsv csv;  // rank 0
  bool xdmf_failed = false;
  std::string deferred_error;  // rank 0
  bool closed = false;
};

OutputFile::Impl::Impl(MPI_Comm comm_in, const std::string& path, std::string xdmf_file, std::string csv_file,
                       const RunMetadata& meta_in)
    : comm(comm_in),
      xdmf_path(std::move(xdmf_file)),
      csv_path(std::move(csv_file)),
      xdmf(std::filesystem::path(path).filename().string()) {
  GEOSPAR_MPI(MPI_Comm_rank(comm, &rank));
  GEOSPAR_MPI(MPI_Comm_size(comm, &size));
  const RunMetadata meta = bcast_metadata(comm, meta_in);
  validate_extra(meta);

  const H5Id access = file_access();
  file = H5Id{GEOSPAR_H5(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get())), H5Fclose};
  make_properties();

  const hid_t root = file.get();
  write_string_attribute(root, "deck_path", meta.deck_path);
  write_string_attribute(root, "resolved_deck", meta.resolved_deck);
  write_string_attribute(root, "command_line", meta.command_line);
  write_string_attribute(root, "kind", meta.kind);
  write_string_attribute(root, "version", meta.version);
  write_string_attribute(root, "git_sha", meta.git_sha);
  write_scalar_attribute(root, "ranks", H5T_STD_I32LE, H5T_NATIVE_INT, meta.ranks);
  write_scalar_attribute(root, "threads", H5T_STD_I32LE, H5T_NATIVE_INT, meta.threads);
  for (const auto& [key, value] : meta.extra) write_string_attribute(root, key, value);

  {  // /deck/resolved: one string, written by rank 0 inside a collective write
    H5Id deck{GEOSPAR_H5(H5Gcreate2(root, "deck", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)), H5Gclose};
    H5Id type = string_type(meta.resolved_deck.size());
    H5Id space{GEOSPAR_H5(H5Screate(H5S_SCALAR)), H5Sclose};
    H5Id dataset{
        GEOSPAR_H5(H5Dcreate2(deck.get(), "resolved", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)),
        H5Dclose};
    H5Id memory_space{GEOSPAR_H5(H5Screate(H5S_SCALAR)), H5Sclose};
    if (rank != 0) {
      GEOSPAR_H5(H5Sselect_none(space.get()));
      GEOSPAR_H5(H5Sselect_none(memory_space.get()));
    }
    GEOSPAR_H5(H5Dwrite(dataset.get(), type.get(), memory_space.get(), space.get(), transfer.get(),
                        meta.resolved_deck.c_str()));
  }

  timeseries_group =
      H5Id{GEOSPAR_H5(H5Gcreate2(root, "timeseries", H5P_DEFAULT, ordered.get(), H5P_DEFAULT)), H5Gclose};
  snapshots_group = H5Id{GEOSPAR_H5(H5Gcreate2(root, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)), H5Gclose};
}

H5Id OutputFile::Impl::file_access() const {
  H5Id access{GEOSPAR_H5(H5Pcreate(H5P_FILE_ACCESS)), H5Pclose};
  GEOSPAR_H5(H5Pset_fapl_mpio(access.get(), comm, MPI_INFO_NULL));
  // 1.8 object headers: attributes beyond 64 KiB go to dense storage; readable by HDF5 >= 1.8.
  GEOSPAR_H5(H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_V18));
  GEOSPAR_H5(H5Pset_all_coll_metadata_ops(access.get(), true));
  GEOSPAR_H5(H5Pset_coll_metadata_write(access.get(), true));
  return access;
}

void OutputFile::Impl::make_properties() {
  transfer = H5Id{GEOSPAR_H5(H5Pcreate(H5P_DATASET_XFER)), H5Pclose};
  GEOSPAR_H5(H5Pset_dxpl_mpio(transfer.get(), H5FD_MPIO_COLLECTIVE));
  contiguous = H5Id{GEOSPAR_H5(H5Pcreate(H5P_DATASET_CREATE)), H5Pclose};
  GEOSPAR_H5(H5Pset_fill_time(contiguous.get(), H5D_FILL_TIME_NEVER));
  ordered = H5Id{GEOSPAR_H5(H5Pcreate(H5P_GROUP_CREATE)), H5Pclose};
  GEOSPAR_H5(H5Pset_link_creation_order(ordered.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED));
}

OutputFile::Impl::Impl(MPI_Comm comm_in, const OutputProgress& at, const std::string& resolved_deck,
                       std::string xdmf_file, std::string csv_file)
    : comm(comm_in),
      xdmf_path(std::move(xdmf_file)),
      csv_path(std::move(csv_file)),
      xdmf(std::filesystem::path(at.path).filename().string()) {
  GEOSPAR_MPI(MPI_Comm_rank(comm, &rank));
  GEOSPAR_MPI(MPI_Comm_size(comm, &size));
  const H5Id access = file_access();
  {  // a missing or damaged file: HDF5's own error stack would only repeat the message
    H5E_auto2_t handler = nullptr;
    void* data = nullptr;
    H5Eget_auto2(H5E_DEFAULT, &handler, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    file = H5Id{H5Fopen(at.path.c_str(), H5F_ACC_RDWR, access.get()), H5Fclose};
    H5Eset_auto2(H5E_DEFAULT, handler, data);
  }
  if (!file.valid()) throw std::runtime_error("cannot open the run's output " + at.path + " (missing or damaged)");
  if (read_string_attribute(file.get(), "resolved_deck") != resolved_deck)
    throw std::runtime_error(at.path + " is the output of another deck");
  make_properties();
  timeseries_group = H5Id{GEOSPAR_H5(H5Gopen2(file.get(), "timeseries", H5P_DEFAULT)), H5Gclose};
  snapshots_group = H5Id{GEOSPAR_H5(H5Gopen2(file.get(), "snapshots", H5P_DEFAULT)), H5Gclose};
  reopen_timeseries(at);
  reopen_snapshots(at);
  // The vertex index as the file has it: at least as long as the checkpoint's snapshots
  // need (it never shrinks); absent from the output of a geospar before it.
  if (GEOSPAR_H5(H5Lexists(file.get(), "xdmf", H5P_DEFAULT)) > 0 &&
      GEOSPAR_H5(H5Lexists(file.get(), XdmfWriter::vertex_index_dataset, H5P_DEFAULT)) > 0) {
    vertex_index = H5Id{GEOSPAR_H5(H5Dopen2(file.get(), XdmfWriter::vertex_index_dataset, H5P_DEFAULT)), H5Dclose};
    H5Id space{GEOSPAR_H5(H5Dget_space(vertex_index.get())), H5Sclose};
    GEOSPAR_H5(H5Sget_simple_extent_dims(space.get(), &vertex_rows, nullptr));
  }
  if (rank == 0) {
    core::ByteReader grids(at.xdmf, "XDMF index");
    xdmf.restore(grids);
    grids.expect_end();
    xdmf.set_vertex_index_rows(static_cast<std::int64_t>(vertex_rows));
    write_xdmf();
    try {
      csv.open(csv_path, names, units);
      csv.append(at.rows, static_cast<std::size_t>(written_rows));
    } catch (const std::exception& error) {
      defer(error);
      csv.abandon();
    }
  }
}

void OutputFile::Impl::reopen_timeseries(const OutputProgress& at) {
  names = at.names;
  units = at.units;
  const hsize_t rows = at.rows.empty() ? 0 : at.rows.front().size();
  for (const std::string& name : names) {
    if (GEOSPAR_H5(H5Lexists(timeseries_group.get(), name.c_str(), H5P_DEFAULT)) <= 0)
      throw std::runtime_error(at.path + " has no time-series column '" + name + "'");
    timeseries.emplace_back(GEOSPAR_H5(H5Dopen2(timeseries_group.get(), name.c_str(), H5P_DEFAULT)), H5Dclose);
    H5Id space{GEOSPAR_H5(H5Dget_space(timeseries.back().get())), H5Sclose};
    hsize_t length = 0;
    GEOSPAR_H5(H5Sget_simple_extent_dims(space.get(), &length, nullptr));
    extent = std::max(extent, std::max(length, rows));
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    const hid_t dataset = timeseries[c].get();
    GEOSPAR_H5(H5Dset_extent(dataset, &extent));
    if (rows == 0) continue;
    write_rows(dataset, 0, rows, at.rows[c].data());
  }
  written_rows = rows;
  pending.assign(names.size(), {});
  if (rank == 0) all_rows = at.rows;
  timeseries_defined = true;
}

void OutputFile::Impl::reopen_snapshots(const OutputProgress& at) {
  for (const auto& [entity, count] : at.snapshots) {
    if (GEOSPAR_H5(H5Lexists(snapshots_group.get(), entity.c_str(), H5P_DEFAULT)) <= 0)
      throw std::runtime_error(at.path + " has no snapshots of '" + entity + "'");
    H5Id group{GEOSPAR_H5(H5Gopen2(snapshots_group.get(), entity.c_str(), H5P_DEFAULT)), H5Gclose};
    H5G_info_t info;
    GEOSPAR_H5(H5Gget_info(group.get(), &info));
    if (info.nlinks < static_cast<hsize_t>(count))
      throw std::runtime_error(at.path + " holds fewer snapshots of '" + entity + "' than the checkpoint");
    // The snapshots taken after the checkpoint are taken again.
    for (auto index = static_cast<hsize_t>(count); index < info.nlinks; ++index) {
      char name[24];
      std::snprintf(name, sizeof name, "%06llu", static_cast<unsigned long long>(index));
      GEOSPAR_H5(H5Ldelete(group.get(), name, H5P_DEFAULT));
    }
    snapshot_counts[entity] = count;
  }
}

void OutputFile::Impl::write_rows(hid_t dataset, hsize_t first, hsize_t rows, const double* values) {
  H5Id file_space{GEOSPAR_H5(H5Dget_space(dataset)), H5Sclose};
  H5Id memory_space{GEOSPAR_H5(H5Screate_simple(1, &rows, nullptr)), H5Sclose};
  if (rank == 0) {
    GEOSPAR_H5(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &first, nullptr, &rows, nullptr));
  } else {
    GEOSPAR_H5(H5Sselect_none(file_space.get()));
    GEOSPAR_H5(H5Sselect_none(memory_space.get()));
  }
  GEOSPAR_H5(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), transfer.get(), values));
}

void OutputFile::Impl::flush_timeseries() {
  if (pending_rows == 0) return;
  const hsize_t rows = pending_rows;
  const hsize_t new_size = written_rows + rows;
  if (new_size > extent) {
    for (const H5Id& dataset : timeseries) GEOSPAR_H5(H5Dset_extent(dataset.get(), &new_size));
    extent = new_size;
  }
  for (std::size_t c = 0; c < timeseries.size(); ++c) {
    const hid_t dataset = timeseries[c].get();
    write_rows(dataset, written_rows, rows, pending[c].data());
  }
  written_rows = new_size;
  if (rank == 0 && csv.is_open()) {
    try {
      csv.append(pending, pending_rows);
    } catch (const std::exception& error) {
      defer(error);
      csv.abandon();
    }
  }
  for (std::vector<double>& column : pending) column.clear();
  pending_rows = 0;
}

H5Id OutputFile::Impl::write_column(hid_t group, const std::string& name, const void* data, int components,
                                    hsize_t offset, hsize_t rows, hsize_t total, hid_t file_type, hid_t memory_type) {
  const int dims = components == 1 ? 1 : 2;
  const std::array<hsize_t, 2> total_shape{total, static_cast<hsize_t>(components)};
  const std::array<hsize_t, 2> local_shape{rows, static_cast<hsize_t>(components)};
  const std::array<hsize_t, 2> start{offset, 0};
  H5Id file_space{GEOSPAR_H5(H5Screate_simple(dims, total_shape.data(), nullptr)), H5Sclose};
  H5Id dataset{GEOSPAR_H5(H5Dcreate2(group, name.c_str(), file_type, file_space.get(), H5P_DEFAULT, contiguous.get(),
                                     H5P_DEFAULT)),
               H5Dclose};
  if (total == 0) return dataset;  // nothing to write, and no storage to write to
  H5Id memory_space{GEOSPAR_H5(H5Screate_simple(dims, local_shape.data(), nullptr)), H5Sclose};
  if (rows == 0) {  // still part of the collective write, with nothing selected
    GEOSPAR_H5(H5Sselect_none(file_space.get()));
    GEOSPAR_H5(H5Sselect_none(memory_space.get()));
  } else {
    GEOSPAR_H5(
        H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, local_shape.data(), nullptr));
  }
  const std::int64_t placeholder = 0;  // an empty span may have no data pointer
  GEOSPAR_H5(H5Dwrite(dataset.get(), memory_type, memory_space.get(), file_space.get(), transfer.get(),
                      data != nullptr ? data : &placeholder));
  return dataset;
}

void OutputFile::Impl::extend_vertex_index(hsize_t rows) {
  if (rows <= vertex_rows) return;
  if (!vertex_index.valid()) {
    const bool exists = GEOSPAR_H5(H5Lexists(file.get(), "xdmf", H5P_DEFAULT)) > 0;  // a reopened file's
    H5Id group{exists ? GEOSPAR_H5(H5Gopen2(file.get(), "xdmf", H5P_DEFAULT))
                      : GEOSPAR_H5(H5Gcreate2(file.get(), "xdmf", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)),
               H5Gclose};
    const hsize_t empty = 0;
    const hsize_t unlimited = H5S_UNLIMITED;
    const hsize_t chunk = std::clamp(rows, vertex_index_chunk_min, vertex_index_chunk_max);
    H5Id space{GEOSPAR_H5(H5Screate_simple(1, &empty, &unlimited)), H5Sclose};
    H5Id creation{GEOSPAR_H5(H5Pcreate(H5P_DATASET_CREATE)), H5Pclose};
    GEOSPAR_H5(H5Pset_chunk(creation.get(), 1, &chunk));
    GEOSPAR_H5(H5Pset_fill_time(creation.get(), H5D_FILL_TIME_NEVER));
    vertex_index = H5Id{GEOSPAR_H5(H5Dcreate2(group.get(), "vertex_index", H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                                              creation.get(), H5P_DEFAULT)),
                        H5Dclose};
  }
  GEOSPAR_H5(H5Dset_extent(vertex_index.get(), &rows));
  // Rank 0 writes the new rows vertex_rows..rows-1, the others take part with none.
  const hsize_t added = rows - vertex_rows;
  std::vector<std::int64_t> values(rank == 0 ? static_cast<std::size_t>(added) : 0);
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = static_cast<std::int64_t>(vertex_rows + k);
  H5Id file_space{GEOSPAR_H5(H5Dget_space(vertex_index.get())), H5Sclose};
  H5Id memory_space{GEOSPAR_H5(H5Screate_simple(1, &added, nullptr)), H5Sclose};
  if (rank == 0) {
    GEOSPAR_H5(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &vertex_rows, nullptr, &added, nullptr));
  } else {
    GEOSPAR_H5(H5Sselect_none(file_space.get()));
    GEOSPAR_H5(H5Sselect_none(memory_space.get()));
  }
  const std::int64_t placeholder = 0;  // the other ranks' empty vector may have no data pointer
  GEOSPAR_H5(H5Dwrite(vertex_index.get(), H5T_NATIVE_INT64, memory_space.get(), file_space.get(), transfer.get(),
                      values.empty() ? &placeholder : values.data()));
  vertex_rows = rows;
  if (rank == 0) xdmf.set_vertex_index_rows(static_cast<std::int64_t>(rows));
}

void OutputFile::Impl::write_xdmf() {
  if (rank != 0 || xdmf_failed) return;
  try {
    xdmf.write(xdmf_path);
  } catch (const std::exception& error) {
    defer(error);
    xdmf_failed = true;
  }
}

void OutputFile::Impl::close() {
  if (closed) return;
  closed = true;
  flush_timeseries();
  if (extent != written_rows)
    for (const H5Id& dataset : timeseries) GEOSPAR_H5(H5Dset_extent(dataset.get(), &written_rows));
  for (H5Id& dataset : timeseries) dataset.close("H5Dclose(time-series dataset)");
  timeseries.clear();
  vertex_index.close("H5Dclose(/xdmf/vertex_index)");
  timeseries_group.close("H5Gclose(/timeseries)");
  snapshots_group.close("H5Gclose(/snapshots)");
  ordered.close("H5Pclose(group creation)");
  contiguous.close("H5Pclose(dataset creation)");
  transfer.close("H5Pclose(dataset transfer)");
  file.close("H5Fclose");
  if (rank == 0) {
    try {
      csv.close();
    } catch (const std::exception& error) {
      defer(error);
    }
    write_xdmf();
  }
  if (parallel::broadcast_flag(comm, rank == 0 && !deferred_error.empty())) {
    parallel::broadcast_text(comm, deferred_error);
    throw std::runtime_error("OutputFile: " + deferred_error);
  }
}

void write_progress(core::ByteWriter& out, const OutputProgress& p) {
  out.put(p.path);
  out.put(static_cast<std::uint64_t>(p.names.size()));
  for (std::size_t c = 0; c < p.names.size(); ++c) {
    out.put(p.names[c]);
    out.put(p.units[c]);
    out.put(c < p.rows.size() ? p.rows[c] : std::vector<double>{});
  }
  out.put(static_cast<std::uint64_t>(p.snapshots.size()));
  for (const auto& [entity, count] : p.snapshots) {
    out.put(entity);
    out.put(count);
  }
  out.put(p.xdmf);
}

OutputProgress read_progress(core::ByteReader& in) {
  OutputProgress p;
  in.get(p.path);
  const auto columns = in.get<std::uint64_t>();
  if (columns > in.left()) in.fail("more columns than bytes");
  p.names.resize(columns);
  p.units.resize(columns);
  p.rows.resize(columns);
  for (std::size_t c = 0; c < columns; ++c) {
    in.get(p.names[c]);
    in.get(p.units[c]);
    in.get(p.rows[c]);
    if (p.rows[c].size() != p.rows.front().size()) in.fail("time-series columns of different lengths");
  }
  const auto entities = in.get<std::uint64_t>();
  if (entities > in.left()) in.fail("more snapshot entities than bytes");
  p.snapshots.resize(entities);
  for (auto& [entity, count] : p.snapshots) {
    in.get(entity);
    in.get(count);
  }
  in.get(p.xdmf);
  return p;
}

OutputFile::OutputFile(MPI_Comm comm, const std::string& path, const RunMetadata& meta) : impl_(nullptr), path_(path) {
  auto impl = std::make_unique<Impl>(comm, path, xdmf_path(), csv_path(), meta);
  impl_ = impl.release();
}

OutputFile::~OutputFile() {
  if (impl_ != nullptr && !impl_->closed) {
    try {
      impl_->close();
    } catch (const std::exception& error) {
      std::fprintf(stderr, "geospar: closing %s failed: %s\n", path_.c_str(), error.what());
    }
  }
  delete impl_;
}

void OutputFile::define_timeseries(const std::vector<std::string>& names, const std::vector<std::string>& units) {
  Impl& m = *impl_;
  m.require_open("define_timeseries");
  if (m.timeseries_defined) throw std::logic_error("OutputFile::define_timeseries called twice");
  if (names.empty() || names.size() != units.size()) {
    throw std::invalid_argument(
        "define_timeseries: needs one unit per name and at least one "
        "column; got " +
        std::to_string(names.size()) + " names and " + std::to_string(units.size()) + " units");
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (!valid_name(names[c]) || std::find(names.begin(), names.begin() + static_cast<long>(c), names[c]) !=
                                     names.begin() + static_cast<long>(c)) {
      throw std::invalid_argument("define_timeseries: column name '" + names[c] + "' is invalid or repeated");
    }
  }

  const hsize_t empty = 0;
  const hsize_t unlimited = H5S_UNLIMITED;
  H5Id space{GEOSPAR_H5(H5Screate_simple(1, &empty, &unlimited)), H5Sclose};
  H5Id creation{GEOSPAR_H5(H5Pcreate(H5P_DATASET_CREATE)), H5Pclose};
  GEOSPAR_H5(H5Pset_chunk(creation.get(), 1, &timeseries_chunk_rows));
  GEOSPAR_H5(H5Pset_fill_time(creation.get(), H5D_FILL_TIME_NEVER));
  m.timeseries.reserve(names.size());
  for (std::size_t c = 0; c < names.size(); ++c) {
    H5Id dataset{GEOSPAR_H5(H5Dcreate2(m.timeseries_group.get(), names[c].c_str(), H5T_IEEE_F64LE, space.get(),
                                       H5P_DEFAULT, creation.get(), H5P_DEFAULT)),
                 H5Dclose};
    write_string_attribute(dataset.get(), "unit", units[c]);
    m.timeseries.push_back(std::move(dataset));
  }
  m.pending.assign(names.size(), {});
  for (std::vector<double>& column : m.pending) column.reserve(timeseries_block_rows);
  m.names = names;
  m.units = units;
  if (m.rank == 0) m.all_rows.assign(names.size(), {});
  m.timeseries_defined = true;

  if (m.rank == 0) {
    try {
      m.csv.open(m.csv_path, names, units);
    } catch (const std::exception& error) {
      m.defer(error);
      m.csv.abandon();
    }
  }
}

void OutputFile::append_timeseries(std::span<const double> values) {
  Impl& m = *impl_;
  m.require_open("append_timeseries");
  if (!m.timeseries_defined) {
    throw std::logic_error("OutputFile::append_timeseries before define_timeseries");
  }
  if (values.size() != m.pending.size()) {
    throw std::invalid_argument("append_timeseries: " + std::to_string(values.size()) + " values for " +
                                std::to_string(m.pending.size()) + " columns");
  }
  for (std::size_t c = 0; c < values.size(); ++c) m.pending[c].push_back(values[c]);
  if (m.rank == 0)
    for (std::size_t c = 0; c < values.size(); ++c) m.all_rows[c].push_back(values[c]);
  if (++m.pending_rows == timeseries_block_rows) m.flush_timeseries();
}

void OutputFile::write_snapshot(std::int64_t step, double time, const SnapshotTable& table) {
  Impl& m = *impl_;
  m.require_open("write_snapshot");

  // Every rank checks its own table, then all agree: a bad or differing table on any rank
  // makes every rank throw, so no rank is left waiting in a collective call.
  std::size_t local_rows = 0;
  const std::string problem = table_problem(table, local_rows);
  const unsigned long long hash = schema_hash(table);
  // The 4th: whether any rank has segments (a Polyline grid, else a Polyvertex one).
  std::array<unsigned long long, 4> agreement{problem.empty() ? 0ULL : 1ULL, hash, ~hash,
                                              table.segments.empty() ? 0ULL : 1ULL};
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, agreement.data(), 4, MPI_UNSIGNED_LONG_LONG, MPI_MAX, m.comm));
  const bool polyvertex = agreement[3] == 0;
  if (agreement[0] != 0) {
    throw std::invalid_argument(
        "write_snapshot: " +
        (problem.empty() ? "the table of entity '" + table.entity + "' is invalid on another rank" : problem));
  }
  if (agreement[1] != ~agreement[2]) {
    throw std::invalid_argument(
        "write_snapshot: ranks passed different columns (names, "
        "components or units) for entity '" +
        table.entity + "'");
  }

  m.flush_timeseries();  // the file is then consistent up to this snapshot

  const std::int64_t rows = static_cast<std::int64_t>(local_rows);
  std::int64_t offset = 0;
  std::int64_t total = 0;
  GEOSPAR_MPI(MPI_Exscan(&rows, &offset, 1, MPI_INT64_T, MPI_SUM, m.comm));
  if (m.rank == 0) offset = 0;  // MPI_Exscan leaves rank 0's result undefined
  GEOSPAR_MPI(MPI_Allreduce(&rows, &total, 1, MPI_INT64_T, MPI_SUM, m.comm));

  const auto counted = m.snapshot_counts.find(table.entity);
  const std::int64_t index = counted == m.snapshot_counts.end() ? 0 : counted->second;
  const hid_t snapshots = m.snapshots_group.get();
  H5Id entity_group{index == 0
                        ? GEOSPAR_H5(H5Gcreate2(snapshots, table.entity.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT))
                        : GEOSPAR_H5(H5Gopen2(snapshots, table.entity.c_str(), H5P_DEFAULT)),
                    H5Gclose};
  char index_name[24];
  std::snprintf(index_name, sizeof index_name, "%06lld", static_cast<long long>(index));
  H5Id group{GEOSPAR_H5(H5Gcreate2(entity_group.get(), index_name, H5P_DEFAULT, m.ordered.get(), H5P_DEFAULT)),
             H5Gclose};
  write_scalar_attribute(group.get(), "step", H5T_STD_I64LE, H5T_NATIVE_INT64, step);
  write_scalar_attribute(group.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, time);

  const auto h_offset = static_cast<hsize_t>(offset);
  const auto h_rows = static_cast<hsize_t>(rows);
  const auto h_total = static_cast<hsize_t>(total);
  for (const RealColumn& column : table.real) {
    H5Id dataset = m.write_column(group.get(), column.name, column.values.data(), column.components, h_offset, h_rows,
                                  h_total, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
    write_string_attribute(dataset.get(), "unit", column.unit);
  }
  for (const IntColumn& column : table.integer) {
    m.write_column(group.get(), column.name, column.values.data(), 1, h_offset, h_rows, h_total, H5T_STD_I64LE,
                   H5T_NATIVE_INT64);
  }
  group.close("H5Gclose(snapshot group)");
  entity_group.close("H5Gclose(entity group)");
  m.snapshot_counts[table.entity] = index + 1;
  if (polyvertex) m.extend_vertex_index(h_total);       // before the XDMF refers to it
  GEOSPAR_H5(H5Fflush(m.file.get(), H5F_SCOPE_LOCAL));  // an interrupted run keeps this snapshot

  // Segments: this rank's row indices made global, gathered on rank 0 in rank order
  // (the order in which the cell entity's rows are written too).
  std::vector<std::int64_t> local_segments(table.segments.begin(), table.segments.end());
  for (std::int64_t& row : local_segments) row += offset;
  const int sent = static_cast<int>(local_segments.size());
  std::vector<int> counts(m.rank == 0 ? static_cast<std::size_t>(m.size) : 0);
  GEOSPAR_MPI(MPI_Gather(&sent, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, m.comm));
  std::vector<int> displacements(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) displacements[r] = displacements[r - 1] + counts[r - 1];
  std::vector<std::int64_t> segments(counts.empty() ? 0
                                                    : static_cast<std::size_t>(displacements.back() + counts.back()));
  GEOSPAR_MPI(MPI_Gatherv(local_segments.data(), sent, MPI_INT64_T, segments.data(), counts.data(),
                          displacements.data(), MPI_INT64_T, 0, m.comm));

  if (m.rank == 0) {
    XdmfSnapshot snapshot;
    snapshot.entity = table.entity;
    snapshot.group = "/snapshots/" + table.entity + "/" + index_name;
    snapshot.step = step;
    snapshot.time = time;
    snapshot.rows = total;
    snapshot.position_column = table.position_column;
    snapshot.columns.reserve(table.real.size() + table.integer.size());
    for (const RealColumn& column : table.real) {
      snapshot.columns.push_back({column.name, column.components, false});
    }
    for (const IntColumn& column : table.integer) snapshot.columns.push_back({column.name, 1, true});
    snapshot.segments = std::move(segments);
    if (!snapshot.segments.empty() && !table.cell_entity.empty()) {
      snapshot.cell_group = "/snapshots/" + table.cell_entity + "/" + index_name;
      snapshot.cell_columns = table.cell_columns;
    }
    m.xdmf.add(snapshot);
    m.write_xdmf();
  }
}

OutputFile::OutputFile(MPI_Comm comm, const OutputProgress& at, const std::string& resolved_deck)
    : impl_(nullptr), path_(at.path) {
  auto impl = std::make_unique<Impl>(comm, at, resolved_deck, xdmf_path(), csv_path());
  impl_ = impl.release();
}

void OutputFile::write_results(const std::vector<std::pair<std::string, std::string>>& results) {
  Impl& m = *impl_;
  m.require_open("write_results");
  const hid_t root = m.file.get();
  for (const auto& [key, value] : results) {
    if (GEOSPAR_H5(H5Aexists(root, key.c_str())) > 0) GEOSPAR_H5(H5Adelete(root, key.c_str()));
    write_string_attribute(root, key, value);
  }
}

OutputProgress OutputFile::progress() {
  Impl& m = *impl_;
  m.require_open("progress");
  m.flush_timeseries();
  GEOSPAR_H5(H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL));
  OutputProgress p;
  p.path = std::filesystem::absolute(path_).string();  // a restart may start elsewhere
  p.names = m.names;
  p.units = m.units;
  p.rows = m.all_rows;
  p.snapshots.assign(m.snapshot_counts.begin(), m.snapshot_counts.end());
  if (m.rank == 0) {
    core::ByteWriter grids;
    m.xdmf.save(grids);
    p.xdmf = grids.take();
  }
  return p;
}

void OutputFile::close() { impl_->close(); }

MPI_Comm OutputFile::comm() const { return impl_->comm; }

std::string OutputFile::xdmf_path() const { return std::filesystem::path(path_).replace_extension(".xdmf").string(); }

std::string OutputFile::csv_path() const { return std::filesystem::path(path_).replace_extension(".csv").string(); }

}  // namespace geospar::io
