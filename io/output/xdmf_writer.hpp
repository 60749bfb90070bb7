// XDMF index of the snapshots in one HDF5 file, so ParaView can open the run as a time series.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/storage/byte_archive.hpp"

namespace geospar::io {

// One dataset of a snapshot group, as the XDMF needs to describe it.
struct XdmfColumn {
  std::string name;      // dataset name inside the snapshot group
  int components = 1;    // 1: shape (rows); otherwise shape (rows, components)
  bool integer = false;  // int64 if true, else double
};

// One snapshot of one entity: the group /snapshots/<entity>/<index> and its datasets.
struct XdmfSnapshot {
  std::string entity;  // "discs", "nodes", ...
  std::string group;   // absolute HDF5 path of the snapshot group
  std::int64_t step = 0;
  double time = 0.0;            // s
  std::int64_t rows = 0;        // total rows over all ranks
  std::string position_column;  // the (rows, 2) column used as geometry
  std::vector<XdmfColumn> columns;
  // Polyline topology: 2 row indices per segment (empty: Polyvertex), with cell data
  // from `cell_group`'s 1-component real datasets `cell_columns` (one row per segment).
  std::vector<std::int64_t> segments;
  std::string cell_group;
  std::vector<std::string> cell_columns;
};

// Keeps the rendered <Grid> of every snapshot added so far (one temporal collection per
// entity, in first-seen order) and writes them all as one XDMF file.
//
// Representation (checked with ParaView 5.11: XDMF Reader, Xdmf3 Reader S and T, by
// tests/io/output/test_xdmf_readers.py):
//   - Topology Polyvertex, one element per row. Its connectivity 0..rows-1 is a HyperSlab
//     (start 0, stride 1, count rows) of one dataset shared by every grid of the file,
//     `vertex_index_dataset` (int64 0..n-1, n the most rows of any snapshot so far): without
//     a connectivity item the Xdmf3 readers build no cells (the points are invisible in the
//     default Surface view), and the indices inline would grow the XDMF by the run's size.
//     The XDMF names the shared dataset with its length n at write time (set_vertex_index_rows).
//   - With segments: Topology Polyline, 2 nodes per element, the connectivity inline
//     (XML DataItem) as it is small; cell attributes from another group's datasets.
//   - Geometry "XY" from the position column; the readers add z = 0.
//   - a 1-component column is a Scalar attribute; a 2-component column is a "Vector"
//     attribute on the (rows, 2) dataset as it is: the XDMF Reader turns it into a
//     3-component vector with z = 0 (glyphs work), the Xdmf3 readers into a 2-component
//     array. Columns with more components are "Matrix" attributes (rows, components).
//     Rejected: per-component HyperSlab items and a Function JOIN with a zero z: the XDMF
//     Reader reads both, but the Xdmf3 readers drop such attributes ("unrecognized array
//     type [None]").
class XdmfWriter {
 public:
  // `h5_name`: the HDF5 file as the XDMF refers to it (its basename: the XDMF lives beside it).
  explicit XdmfWriter(std::string h5_name) : h5_name_(std::move(h5_name)) {}

  // The shared connectivity of the Polyvertex grids: int64 0..n-1 in the HDF5 file.
  static constexpr const char* vertex_index_dataset = "/xdmf/vertex_index";
  // Its length n now; a Polyvertex snapshot added must have at most n rows. Not part of
  // save/restore: the file itself holds it (OutputFile sets it on reopening).
  void set_vertex_index_rows(std::int64_t rows) { vertex_index_rows_ = rows; }

  // Renders the snapshot's grid now and keeps the text. A snapshot with no rows is left out
  // (its HDF5 group still exists): the XDMF Reader reports an error on empty heavy data.
  // Throws std::logic_error for a Polyvertex snapshot of more rows than the vertex index.
  void add(const XdmfSnapshot& snapshot);
  // Writes every grid kept so far to `xdmf_path` (through a temporary file and a rename, so a
  // reader never sees a half-written index). Throws std::runtime_error on I/O failure.
  void write(const std::string& xdmf_path) const;
  // The grids kept so far, saved and read back (a restarted run's index goes on from
  // the checkpoint's). restore throws core::ArchiveError for a damaged stream.
  void save(core::ByteWriter& out) const;
  void restore(core::ByteReader& in);

 private:
  std::string h5_name_;
  std::int64_t vertex_index_rows_ = 0;           // length of vertex_index_dataset
  std::vector<std::string> entities_;            // first-seen order
  std::vector<std::vector<std::string>> grids_;  // grids_[e]: rendered grids of entities_[e]
};

}  // namespace geospar::io
