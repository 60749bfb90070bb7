// OutputFile at 1 and 2 ranks: written collectively, then reread serially on rank 0 and
// compared value by value (attributes, time series, snapshots by gid, XDMF and CSV text).
#include <mpi.h>
#include <catch2/catch.hpp>

#include "tests/mpi_world.hpp"

#include "io/output/h5_check.hpp"
#include "io/output/output_file.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

using geospar::io::H5Id;
using geospar::io::IntColumn;
using geospar::io::OutputFile;
using geospar::io::OutputProgress;
using geospar::io::RealColumn;
using geospar::io::RunMetadata;
using geospar::io::SnapshotTable;

namespace {

using geospar::test::comm_rank;
using geospar::test::comm_size;

// Same path on every rank: rank 0's temporary directory (or $GEOSPAR_TEST_OUTPUT_DIR, whose
// files are kept), named after the test, the rank count and rank 0's pid.
std::string test_path(const std::string& tag) {
  std::string path;
  if (comm_rank() == 0) {
    const char* keep_dir = std::getenv("GEOSPAR_TEST_OUTPUT_DIR");
    const std::filesystem::path dir =
        keep_dir != nullptr ? std::filesystem::path(keep_dir) : std::filesystem::temp_directory_path();
    path = (dir / ("geospar_" + tag + "_r" + std::to_string(comm_size()) + "_" + std::to_string(::getpid()) + ".h5"))
               .string();
  }
  unsigned long size = path.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG, 0, MPI_COMM_WORLD);
  path.resize(size);
  MPI_Bcast(path.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
  return path;
}

void remove_outputs(const OutputFile& out) {
  if (std::getenv("GEOSPAR_TEST_OUTPUT_DIR") != nullptr) return;
  std::filesystem::remove(out.path());
  std::filesystem::remove(out.xdmf_path());
  std::filesystem::remove(out.csv_path());
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<double> split_doubles(const std::string& line) {
  std::vector<double> values;
  std::stringstream fields(line);
  for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
  return values;
}

// ---- serial reading ------------------------------------------------------------------

H5Id open_read_only(const std::string& path) {
  return H5Id{GEOSPAR_H5(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)), H5Fclose};
}

std::string read_string(hid_t object, hid_t type, bool attribute) {
  REQUIRE(H5Tget_class(type) == H5T_STRING);
  REQUIRE(H5Tis_variable_str(type) == 0);
  std::vector<char> text(H5Tget_size(type) + 1, '\0');
  if (attribute) {
    GEOSPAR_H5(H5Aread(object, type, text.data()));
  } else {
    GEOSPAR_H5(H5Dread(object, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()));
  }
  return std::string(text.data());
}

std::string read_string_attribute(hid_t object, const char* name) {
  H5Id attribute{GEOSPAR_H5(H5Aopen(object, name, H5P_DEFAULT)), H5Aclose};
  H5Id type{GEOSPAR_H5(H5Aget_type(attribute.get())), H5Tclose};
  return read_string(attribute.get(), type.get(), true);
}

std::string read_string_attribute(hid_t file, const std::string& path, const char* name) {
  H5Id object{GEOSPAR_H5(H5Oopen(file, path.c_str(), H5P_DEFAULT)), H5Oclose};
  return read_string_attribute(object.get(), name);
}

template <class T>
T read_scalar_attribute(hid_t file, const std::string& path, const char* name, hid_t type) {
  H5Id object{GEOSPAR_H5(H5Oopen(file, path.c_str(), H5P_DEFAULT)), H5Oclose};
  H5Id attribute{GEOSPAR_H5(H5Aopen(object.get(), name, H5P_DEFAULT)), H5Aclose};
  T value{};
  GEOSPAR_H5(H5Aread(attribute.get(), type, &value));
  return value;
}

std::string read_string_dataset(hid_t file, const std::string& path) {
  H5Id dataset{GEOSPAR_H5(H5Dopen2(file, path.c_str(), H5P_DEFAULT)), H5Dclose};
  H5Id type{GEOSPAR_H5(H5Dget_type(dataset.get())), H5Tclose};
  return read_string(dataset.get(), type.get(), false);
}

// Whole dataset, with its shape in `shape`.
template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, hid_t type, std::vector<hsize_t>& shape) {
  H5Id dataset{GEOSPAR_H5(H5Dopen2(file, path.c_str(), H5P_DEFAULT)), H5Dclose};
  H5Id space{GEOSPAR_H5(H5Dget_space(dataset.get())), H5Sclose};
  const int dims = GEOSPAR_H5(H5Sget_simple_extent_ndims(space.get()));
  shape.assign(static_cast<std::size_t>(dims), 0);
  GEOSPAR_H5(H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr));
  hsize_t count = 1;
  for (hsize_t extent : shape) count *= extent;
  std::vector<T> values(count);
  if (count > 0) {
    GEOSPAR_H5(H5Dread(dataset.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()));
  }
  return values;
}

// Absolute paths of every dataset in the file.
std::vector<std::string> dataset_paths(hid_t file) {
  struct Visit {
    static herr_t link(hid_t group, const char* name, const H5L_info_t*, void* data) {
      const hid_t object = H5Oopen(group, name, H5P_DEFAULT);
      if (object < 0) return -1;
      if (H5Iget_type(object) == H5I_DATASET) {
        static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
      }
      H5Oclose(object);
      return 0;
    }
  };
  std::vector<std::string> paths;
  GEOSPAR_H5(H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, &Visit::link, &paths));
  return paths;
}

// ---- the run written by every rank ---------------------------------------------------

// Rows rank `rank` owns in snapshot `snapshot` (rank 1 owns none in snapshot 1).
int row_count(int rank, int snapshot) {
  if (snapshot == 0) return rank + 2;
  return rank == 1 ? 0 : 4 - rank;
}

std::int64_t gid_of(int rank, int snapshot, int row) { return 1000 * rank + 100 * snapshot + row; }

// Every column value is a function of the gid, so a row read back identifies itself.
struct DiscRows {
  std::vector<double> position, velocity, radius, stress;
  std::vector<std::int64_t> gid, body;

  DiscRows(int rank, int snapshot) {
    for (int k = 0; k < row_count(rank, snapshot); ++k) add(gid_of(rank, snapshot, k));
  }
  DiscRows() = default;
  void add(std::int64_t g) {
    const double x = static_cast<double>(g);
    position.insert(position.end(), {x, -0.5 * x});
    velocity.insert(velocity.end(), {x + 0.25, x - 0.75});
    radius.push_back(1e-3 * x);
    stress.insert(stress.end(), {x, 2 * x, 3 * x});
    gid.push_back(g);
    body.push_back(g % 7);
  }
  SnapshotTable table() const {
    SnapshotTable t;
    t.entity = "discs";
    t.real = {RealColumn{"position", position, 2, "m"}, RealColumn{"velocity", velocity, 2, "m/s"},
              RealColumn{"radius", radius, 1, "m"}, RealColumn{"stress", stress, 3, "Pa"}};
    t.integer = {IntColumn{"gid", gid}, IntColumn{"body", body}};
    return t;
  }
};

// The rows of a snapshot in file order: rank 0's first, then rank 1's, ...
DiscRows expected_rows(int snapshot) {
  DiscRows rows;
  for (int r = 0; r < comm_size(); ++r) {
    for (int k = 0; k < row_count(r, snapshot); ++k) rows.add(gid_of(r, snapshot, k));
  }
  return rows;
}

RunMetadata test_metadata() {
  RunMetadata meta;
  meta.deck_path = "decks/biaxial.toml";
  std::string deck = "[run]\nkind = \"biaxial\"\n";
  for (int i = 0; deck.size() < std::size_t{100} * 1024; ++i) deck += "value_" + std::to_string(i) + " = 1.5\n";
  meta.resolved_deck = deck;  // beyond the 64 KiB of a compact attribute
  meta.command_line = "geospar biaxial decks/biaxial.toml";
  meta.kind = "biaxial";
  meta.version = "0.1.0";
  meta.git_sha = "0123456789ab";
  meta.ranks = comm_size();
  meta.threads = 3;
  meta.extra = {{"host", "node-01"}, {"note", "δ = 30°, \"quoted\""}};
  if (comm_rank() != 0) meta.command_line = "not rank 0's";  // rank 0's is written
  return meta;
}

// The XDMF text of grid `name` (from its <Grid Name=...> to its </Grid>).
std::string grid_text(const std::string& xdmf, const std::string& name) {
  const auto begin = xdmf.find("<Grid Name=\"" + name + "\"");
  if (begin == std::string::npos) return "";
  return xdmf.substr(begin, xdmf.find("</Grid>", begin) - begin);
}

// The XDMF item naming the shared vertex index of `rows` rows (inside a Polyvertex topology).
std::string vertex_index_item(const std::string& h5_name, std::size_t rows) {
  return "<DataItem Dimensions=\"" + std::to_string(rows) + "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" +
         h5_name + ":/xdmf/vertex_index</DataItem>";
}

// Checks that `grid` is a Polyvertex of `rows` elements whose connectivity is the first
// `rows` of a vertex index of `index_rows` (a HyperSlab: start 0, stride 1, count rows).
void check_polyvertex(const std::string& grid, const std::string& h5_name, std::size_t rows, std::size_t index_rows) {
  const std::string n = std::to_string(rows);
  CHECK(grid.find("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\">") !=
        std::string::npos);
  CHECK(grid.find("<DataItem ItemType=\"HyperSlab\" Type=\"HyperSlab\" Dimensions=\"" + n + "\"") != std::string::npos);
  CHECK(grid.find("<DataItem Dimensions=\"3 1\" NumberType=\"Int\" Format=\"XML\">0 1 " + n + "</DataItem>") !=
        std::string::npos);
  CHECK(grid.find(vertex_index_item(h5_name, index_rows)) != std::string::npos);
}

std::size_t occurrences(const std::string& text, const std::string& pattern) {
  std::size_t count = 0;
  for (auto at = text.find(pattern); at != std::string::npos; at = text.find(pattern, at + 1)) {
    ++count;
  }
  return count;
}

}  // namespace

TEST_CASE("OutputFile writes metadata, time series, snapshots, XDMF and CSV", "[io][mpi]") {
  const int rank = comm_rank();
  OutputFile out(MPI_COMM_WORLD, test_path("output"), test_metadata());
  const std::string h5_name = std::filesystem::path(out.path()).filename().string();
  CHECK(out.xdmf_path().ends_with(".xdmf"));
  CHECK(out.csv_path().ends_with(".csv"));

  out.define_timeseries({"time", "kinetic_energy", "ratio"}, {"s", "J", ""});
  const auto row = [](int i) { return std::vector<double>{0.1 * i, 1e3 + 0.3 * i, 1.0 / (i + 3)}; };
  for (int i = 0; i < 3; ++i) out.append_timeseries(row(i));

  const DiscRows first(rank, 0);
  out.write_snapshot(10, 0.5, first.table());
  if (rank == 0) {  // the XDMF already describes the first snapshot (an interrupted run opens)
    const std::string xdmf = read_text(out.xdmf_path());
    CHECK(xdmf.find(h5_name + ":/snapshots/discs/000000/position") != std::string::npos);
    CHECK(xdmf.find("000001") == std::string::npos);
    // the vertex index so far: as long as this snapshot (it grows with the next on 1 rank)
    CHECK(xdmf.find(vertex_index_item(h5_name, expected_rows(0).gid.size())) != std::string::npos);
  }
  const DiscRows second(rank, 1);
  out.write_snapshot(20, 1.25, second.table());

  std::vector<double> node_position{static_cast<double>(rank), 2.0};
  std::vector<std::int64_t> node_gid{5000 + rank};
  SnapshotTable nodes;
  nodes.entity = "nodes";
  nodes.real = {RealColumn{"position", node_position, 2, "m"}};
  nodes.integer = {IntColumn{"gid", node_gid}};
  out.write_snapshot(20, 1.25, nodes);
  out.close();

  // Rank 0 rereads. No collective call follows, and no SECTION: Catch would rerun the
  // collective part above on rank 0 alone.
  if (rank != 0) return;
  H5Id file = open_read_only(out.path());
  const hid_t f = file.get();

  {  // root attributes and the resolved deck
    const RunMetadata meta = test_metadata();
    CHECK(read_string_attribute(f, "deck_path") == meta.deck_path);
    CHECK(read_string_attribute(f, "resolved_deck") == meta.resolved_deck);
    CHECK(read_string_attribute(f, "command_line") == meta.command_line);
    CHECK(read_string_attribute(f, "kind") == meta.kind);
    CHECK(read_string_attribute(f, "version") == meta.version);
    CHECK(read_string_attribute(f, "git_sha") == meta.git_sha);
    CHECK(read_scalar_attribute<int>(f, "/", "ranks", H5T_NATIVE_INT) == comm_size());
    CHECK(read_scalar_attribute<int>(f, "/", "threads", H5T_NATIVE_INT) == 3);
    CHECK(read_string_attribute(f, "host") == "node-01");
    CHECK(read_string_attribute(f, "note") == "δ = 30°, \"quoted\"");
    CHECK(read_string_dataset(f, "/deck/resolved") == meta.resolved_deck);
  }

  {  // time series datasets and units
    const std::vector<std::string> names{"time", "kinetic_energy", "ratio"};
    const std::vector<std::string> units{"s", "J", ""};
    for (std::size_t c = 0; c < names.size(); ++c) {
      std::vector<hsize_t> shape;
      const auto values = read_dataset<double>(f, "/timeseries/" + names[c], H5T_NATIVE_DOUBLE, shape);
      REQUIRE(shape == std::vector<hsize_t>{3});
      for (int i = 0; i < 3; ++i) CHECK(values[static_cast<std::size_t>(i)] == row(i)[c]);
      CHECK(read_string_attribute(f, "/timeseries/" + names[c], "unit") == units[c]);
    }
  }

  {  // snapshot values by gid, row counts, step and time
    for (int s = 0; s < 2; ++s) {
      const std::string group = s == 0 ? "/snapshots/discs/000000" : "/snapshots/discs/000001";
      const DiscRows expected = expected_rows(s);
      const auto rows = static_cast<hsize_t>(expected.gid.size());
      CHECK(read_scalar_attribute<std::int64_t>(f, group, "step", H5T_NATIVE_INT64) == (s == 0 ? 10 : 20));
      CHECK(read_scalar_attribute<double>(f, group, "time", H5T_NATIVE_DOUBLE) == (s == 0 ? 0.5 : 1.25));
      std::vector<hsize_t> shape;
      CHECK(read_dataset<double>(f, group + "/position", H5T_NATIVE_DOUBLE, shape) == expected.position);
      CHECK(shape == std::vector<hsize_t>{rows, 2});
      CHECK(read_dataset<double>(f, group + "/velocity", H5T_NATIVE_DOUBLE, shape) == expected.velocity);
      CHECK(shape == std::vector<hsize_t>{rows, 2});
      CHECK(read_dataset<double>(f, group + "/radius", H5T_NATIVE_DOUBLE, shape) == expected.radius);
      CHECK(shape == std::vector<hsize_t>{rows});
      CHECK(read_dataset<double>(f, group + "/stress", H5T_NATIVE_DOUBLE, shape) == expected.stress);
      CHECK(shape == std::vector<hsize_t>{rows, 3});
      CHECK(read_dataset<std::int64_t>(f, group + "/gid", H5T_NATIVE_INT64, shape) == expected.gid);
      CHECK(shape == std::vector<hsize_t>{rows});
      CHECK(read_dataset<std::int64_t>(f, group + "/body", H5T_NATIVE_INT64, shape) == expected.body);
      CHECK(read_string_attribute(f, group + "/position", "unit") == "m");
      CHECK(read_string_attribute(f, group + "/velocity", "unit") == "m/s");
    }
    std::vector<hsize_t> shape;
    std::vector<std::int64_t> node_gids;
    node_gids.reserve(static_cast<std::size_t>(comm_size()));
    for (int r = 0; r < comm_size(); ++r) node_gids.push_back(5000 + r);
    CHECK(read_dataset<std::int64_t>(f, "/snapshots/nodes/000000/gid", H5T_NATIVE_INT64, shape) == node_gids);
  }

  {  // XDMF names every snapshot dataset, relative to the file, with the row counts
    const std::string xdmf = read_text(out.xdmf_path());
    CHECK(xdmf.find("CollectionType=\"Temporal\"") != std::string::npos);
    CHECK(xdmf.find(std::filesystem::path(out.path()).parent_path().string() + "/") == std::string::npos);
    int snapshot_datasets = 0;
    for (const std::string& path : dataset_paths(f)) {
      if (!path.starts_with("/snapshots/")) continue;
      ++snapshot_datasets;
      INFO(path);
      std::string reference = ">" + h5_name;
      reference += ":" + path;
      reference += "<";
      CHECK(xdmf.find(reference) != std::string::npos);
    }
    CHECK(snapshot_datasets == 2 * 6 + 2);
    CHECK(occurrences(xdmf, "<Grid Name=\"discs_") == 2);
    CHECK(occurrences(xdmf, "<Grid Name=\"nodes_") == 1);
    // The vertex index: 0..n-1, n the most rows of a snapshot (1 rank: the second's 4; 2: the first's 5).
    const std::size_t index_rows =
        std::max({expected_rows(0).gid.size(), expected_rows(1).gid.size(), static_cast<std::size_t>(comm_size())});
    std::vector<std::int64_t> indices(index_rows);
    std::iota(indices.begin(), indices.end(), std::int64_t{0});
    std::vector<hsize_t> shape;
    CHECK(read_dataset<std::int64_t>(f, "/xdmf/vertex_index", H5T_NATIVE_INT64, shape) == indices);
    CHECK(occurrences(xdmf, ":/xdmf/vertex_index<") == 3);  // every Polyvertex grid names it
    for (int s = 0; s < 2; ++s) {
      const std::string grid = grid_text(xdmf, s == 0 ? "discs_000000" : "discs_000001");
      const std::string rows = std::to_string(expected_rows(s).gid.size());
      REQUIRE(!grid.empty());
      CHECK(grid.find("<Time Value=\"" + std::string(s == 0 ? "0.5" : "1.25") + "\"/>") != std::string::npos);
      check_polyvertex(grid, h5_name, expected_rows(s).gid.size(), index_rows);
      CHECK(grid.find("GeometryType=\"XY\"") != std::string::npos);
      CHECK(grid.find("Dimensions=\"" + rows + " 2\"") != std::string::npos);
      CHECK(grid.find("Dimensions=\"" + rows + "\"") != std::string::npos);
      CHECK(grid.find("Dimensions=\"" + rows + " 3\"") != std::string::npos);
      CHECK(grid.find(R"(<Attribute Name="velocity" AttributeType="Vector")") != std::string::npos);
      CHECK(grid.find(R"(<Attribute Name="stress" AttributeType="Matrix")") != std::string::npos);
      for (const char* attribute : {"radius", "gid", "body"}) {
        CHECK(grid.find("<Attribute Name=\"" + std::string(attribute) + "\" AttributeType=\"Scalar\"") !=
              std::string::npos);
      }
      CHECK(grid.find("<Attribute Name=\"position") == std::string::npos);
    }
    const std::string node_grid = grid_text(xdmf, "nodes_000000");
    check_polyvertex(node_grid, h5_name, static_cast<std::size_t>(comm_size()), index_rows);
  }

  {  // CSV holds the header with units and every row
    const std::vector<std::string> lines = read_lines(out.csv_path());
    REQUIRE(lines.size() == 4);
    CHECK(lines[0] == "time[s],kinetic_energy[J],ratio");
    for (int i = 0; i < 3; ++i) CHECK(split_doubles(lines[static_cast<std::size_t>(i) + 1]) == row(i));
  }

  file.close("H5Fclose");
  remove_outputs(out);
}

TEST_CASE("OutputFile flushes the time series in blocks and at close", "[io][mpi]") {
  const int rank = comm_rank();
  OutputFile out(MPI_COMM_WORLD, test_path("blocks"), RunMetadata{});
  out.define_timeseries({"step", "energy"}, {"1", "J"});
  const int rows = 700;  // full blocks of 256, early flushes by snapshots, the rest at close
  for (int i = 0; i < rows; ++i) {
    out.append_timeseries(std::vector<double>{static_cast<double>(i), 0.5 * i * i});
    if (i == 300) {  // a snapshot in between also flushes the buffered rows
      const DiscRows discs(rank, 0);
      out.write_snapshot(i, 1.0, discs.table());
    }
    if (i == 600) {  // no rank owns a row: zero-length datasets; rows 601.. wait for close
      out.write_snapshot(i, 2.0, DiscRows().table());
    }
  }
  out.close();
  out.close();  // a second close does nothing
  CHECK_THROWS_AS(out.append_timeseries(std::vector<double>{1.0, 2.0}), std::logic_error);

  if (rank != 0) return;
  {
    H5Id file = open_read_only(out.path());
    std::vector<hsize_t> shape;
    const auto step = read_dataset<double>(file.get(), "/timeseries/step", H5T_NATIVE_DOUBLE, shape);
    REQUIRE(shape == std::vector<hsize_t>{rows});
    const auto energy = read_dataset<double>(file.get(), "/timeseries/energy", H5T_NATIVE_DOUBLE, shape);
    REQUIRE(shape == std::vector<hsize_t>{rows});
    int wrong = 0;
    for (int i = 0; i < rows; ++i) {
      const auto at = static_cast<std::size_t>(i);
      if (step[at] != i || energy[at] != 0.5 * i * i) ++wrong;
    }
    CHECK(wrong == 0);
    CHECK(read_string_attribute(file.get(), "kind") == "");
    CHECK(read_dataset<double>(file.get(), "/snapshots/discs/000001/velocity", H5T_NATIVE_DOUBLE, shape).empty());
    CHECK(shape == std::vector<hsize_t>{0, 2});
  }
  const std::string xdmf = read_text(out.xdmf_path());  // the empty snapshot is left out
  CHECK(xdmf.find("/snapshots/discs/000000/position") != std::string::npos);
  CHECK(xdmf.find("/snapshots/discs/000001/") == std::string::npos);
  const std::vector<std::string> lines = read_lines(out.csv_path());
  REQUIRE(lines.size() == static_cast<std::size_t>(rows) + 1);
  CHECK(lines[0] == "step[1],energy[J]");
  CHECK(split_doubles(lines[rows]) == std::vector<double>{rows - 1.0, 0.5 * (rows - 1) * (rows - 1)});
  remove_outputs(out);
}

TEST_CASE("OutputFile rejects a bad snapshot table on every rank", "[io][mpi]") {
  const int rank = comm_rank();
  const int last = comm_size() - 1;
  OutputFile out(MPI_COMM_WORLD, test_path("reject"), RunMetadata{});
  DiscRows discs(rank, 0);

  SnapshotTable short_column = discs.table();  // the last rank's radius misses a row
  if (rank == last) short_column.real[2].values = short_column.real[2].values.first(1);
  CHECK_THROWS_AS(out.write_snapshot(1, 0.1, short_column), std::invalid_argument);

  SnapshotTable other_unit = discs.table();  // the last rank disagrees on a unit
  if (rank == last && last > 0) other_unit.real[1].unit = "km/h";
  if (last > 0) CHECK_THROWS_AS(out.write_snapshot(1, 0.1, other_unit), std::invalid_argument);

  SnapshotTable no_position = discs.table();
  no_position.position_column = "centre";
  CHECK_THROWS_AS(out.write_snapshot(1, 0.1, no_position), std::invalid_argument);

  out.write_snapshot(2, 0.2, discs.table());  // still usable: this becomes snapshot 000000
  out.close();

  if (rank != 0) return;
  {
    H5Id file = open_read_only(out.path());
    CHECK(read_scalar_attribute<std::int64_t>(file.get(), "/snapshots/discs/000000", "step", H5T_NATIVE_INT64) == 2);
    CHECK(H5Lexists(file.get(), "/snapshots/discs/000001", H5P_DEFAULT) == 0);
  }
  const std::string xdmf = read_text(out.xdmf_path());
  CHECK(occurrences(xdmf, "<Grid Name=\"discs_") == 1);
  CHECK(!std::filesystem::exists(out.csv_path()));  // no time series defined, no CSV
  remove_outputs(out);
}

TEST_CASE("a snapshot with segments is an XDMF polyline with cell data of another entity", "[io][mpi]") {
  // Three nodes in a row written by rank 0 (the others give no rows), two segments.
  const bool writer = comm_rank() == 0;
  const std::vector<double> position =
      writer ? std::vector<double>{0.0, 0.0, 1.0, 0.0, 2.0, 0.5} : std::vector<double>{};
  const std::vector<std::int64_t> gid = writer ? std::vector<std::int64_t>{7, 8, 9} : std::vector<std::int64_t>{};
  const std::vector<double> midpoints = writer ? std::vector<double>{0.5, 0.0, 1.5, 0.25} : std::vector<double>{};
  const std::vector<double> tension = writer ? std::vector<double>{10.0, 20.0} : std::vector<double>{};
  const std::vector<std::int64_t> element_gid = writer ? std::vector<std::int64_t>{7, 8} : std::vector<std::int64_t>{};
  OutputFile out(MPI_COMM_WORLD, test_path("polyline"), RunMetadata{});
  SnapshotTable nodes;
  nodes.entity = "sheet_nodes";
  nodes.real = {{"position", position, 2, "m"}};
  nodes.integer = {{"gid", gid}};
  if (writer) nodes.segments = {0, 1, 1, 2};
  nodes.cell_entity = "sheet_elements";
  nodes.cell_columns = {"tension"};
  out.write_snapshot(3, 0.25, nodes);
  SnapshotTable elements;
  elements.entity = "sheet_elements";
  elements.real = {{"position", midpoints, 2, "m"}, {"tension", tension, 1, "N/m"}};
  elements.integer = {{"gid", element_gid}};
  out.write_snapshot(3, 0.25, elements);
  out.close();
  if (comm_rank() == 0) {
    const std::string xdmf = read_text(out.xdmf_path());
    const std::string grid = grid_text(xdmf, "sheet_nodes_000000");
    REQUIRE(!grid.empty());
    CHECK(grid.find(R"(TopologyType="Polyline" NumberOfElements="2" NodesPerElement="2")") != std::string::npos);
    CHECK(grid.find(R"(Format="XML">0 1 1 2</DataItem>)") != std::string::npos);
    CHECK(grid.find(R"(<Attribute Name="tension" AttributeType="Scalar" Center="Cell">)") != std::string::npos);
    const std::string h5_name = std::filesystem::path(out.path()).filename().string();
    CHECK(grid.find(h5_name + ":/snapshots/sheet_elements/000000/tension") != std::string::npos);
    CHECK(grid.find("vertex_index") == std::string::npos);  // its own connectivity
    check_polyvertex(grid_text(xdmf, "sheet_elements_000000"), h5_name, 2, 2);
    H5Id file = open_read_only(out.path());  // the index as long as the elements: polylines need none
    std::vector<hsize_t> shape;
    CHECK(read_dataset<std::int64_t>(file.get(), "/xdmf/vertex_index", H5T_NATIVE_INT64, shape) ==
          std::vector<std::int64_t>{0, 1});
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (comm_rank() == 0) remove_outputs(out);
}

TEST_CASE("a reopened output keeps its vertex index, which never shrinks", "[io][mpi]") {
  // Every rank owns `per_rank` rows of a snapshot.
  const auto discs = [](int per_rank, int snapshot) {
    DiscRows rows;
    for (int k = 0; k < per_rank; ++k) rows.add(gid_of(comm_rank(), snapshot, k));
    return rows;
  };
  const auto size = static_cast<std::size_t>(comm_size());
  OutputProgress at;
  {  // a checkpoint after a snapshot of 1 row per rank, then one of 3 (taken again after the restart)
    OutputFile out(MPI_COMM_WORLD, test_path("reopen"), test_metadata());
    out.define_timeseries({"time"}, {"s"});  // no rows: the checkpoint's rows are rank 0's, not broadcast here
    out.write_snapshot(1, 0.1, discs(1, 0).table());
    at = out.progress();
    out.write_snapshot(2, 0.2, discs(3, 1).table());
    out.close();
  }
  OutputFile out(MPI_COMM_WORLD, at, test_metadata().resolved_deck);
  const std::string h5_name = std::filesystem::path(out.path()).filename().string();
  if (comm_rank() == 0) {  // rewritten at the reopening: the first grid, the index as the file holds it
    const std::string xdmf = read_text(out.xdmf_path());
    CHECK(occurrences(xdmf, "<Grid Name=\"discs_") == 1);
    check_polyvertex(grid_text(xdmf, "discs_000000"), h5_name, size, 3 * size);
  }
  out.write_snapshot(2, 0.2, discs(2, 1).table());
  out.close();
  if (comm_rank() == 0) {
    const std::string xdmf = read_text(out.xdmf_path());
    check_polyvertex(grid_text(xdmf, "discs_000000"), h5_name, size, 3 * size);
    check_polyvertex(grid_text(xdmf, "discs_000001"), h5_name, 2 * size, 3 * size);
    H5Id file = open_read_only(out.path());
    std::vector<std::int64_t> indices(3 * size);
    std::iota(indices.begin(), indices.end(), std::int64_t{0});
    std::vector<hsize_t> shape;
    CHECK(read_dataset<std::int64_t>(file.get(), "/xdmf/vertex_index", H5T_NATIVE_INT64, shape) == indices);
    CHECK(read_dataset<std::int64_t>(file.get(), "/snapshots/discs/000001/gid", H5T_NATIVE_INT64, shape).size() ==
          2 * size);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (comm_rank() == 0) remove_outputs(out);
}
