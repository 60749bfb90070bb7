// diff_outputs on files written by OutputFile: the same rows in another gid order compare
// equal; one perturbed value is found, with its dataset, gid and size; structural
// differences throw with a sentence naming them.
#include <mpi.h>
#include <catch2/catch.hpp>

#include "io/diff/h5_diff.hpp"
#include "io/output/output_file.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using geospar::io::diff_outputs;
using geospar::io::DiffEntry;
using geospar::io::DiffItem;
using geospar::io::DiffReport;

namespace {

// ---- a small run, written with OutputFile ------------------------------------------------

struct Rows {
  std::vector<std::int64_t> gid, body;
  std::vector<double> position, velocity, radius;

  // Every value is a function of the gid, so rows in any order describe the same discs.
  explicit Rows(const std::vector<std::int64_t>& gids) {
    for (std::int64_t g : gids) {
      const double x = static_cast<double>(g);
      gid.push_back(g);
      body.push_back(g % 3);
      position.insert(position.end(), {1.5 + 0.1 * x, -0.5 * x});
      velocity.insert(velocity.end(), {x + 0.25, x - 0.75});
      radius.push_back(1e-3 * x);
    }
  }
  std::size_t row_of(std::int64_t g) const {
    return static_cast<std::size_t>(std::find(gid.begin(), gid.end(), g) - gid.begin());
  }
  void erase_row(std::size_t row) {
    const auto at = static_cast<std::ptrdiff_t>(row);
    gid.erase(gid.begin() + at);
    body.erase(body.begin() + at);
    position.erase(position.begin() + 2 * at, position.begin() + 2 * at + 2);
    velocity.erase(velocity.begin() + 2 * at, velocity.begin() + 2 * at + 2);
    radius.erase(radius.begin() + at);
  }
};

struct Snapshot {
  std::int64_t step;
  double time;
  Rows rows;
};

struct Run {
  geospar::io::RunMetadata meta;
  std::vector<std::string> series = {"time", "kinetic_energy"};
  std::vector<std::vector<double>> series_rows = {{0.0, 1.0}, {5e-4, 0.75}, {1e-3, 0.5}};
  std::vector<Snapshot> snapshots;
  bool velocity_column = true;
};

// The run in the gid order `gids` (both snapshots hold the same discs).
Run make_run(const std::vector<std::int64_t>& gids) {
  Run run;
  run.meta.deck_path = "demo.toml";
  run.meta.command_line = "geospar run demo.toml";
  run.meta.kind = "simulation";
  run.meta.version = "0.1.0";
  run.meta.git_sha = "abc";
  run.meta.extra = {{"dt", "1.0000000000000001e-05"}, {"title", "diff test"}};
  run.snapshots = {{0, 0.0, Rows(gids)}, {100, 1e-3, Rows(gids)}};
  return run;
}

// Per-rank path in the temporary directory; files removed when the object goes.
class TempFiles {
 public:
  ~TempFiles() {
    for (const std::string& path : paths_) {
      for (const char* extension : {".h5", ".xdmf", ".csv"}) {
        std::filesystem::remove(std::filesystem::path(path).replace_extension(extension));
      }
    }
  }
  std::string path(const std::string& tag) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    paths_.push_back((std::filesystem::temp_directory_path() /
                      ("geospar_diff_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(rank) + ".h5"))
                         .string());
    return paths_.back();
  }

 private:
  std::vector<std::string> paths_;
};

geospar::io::SnapshotTable table_of(const Run& run, const Rows& rows) {
  geospar::io::SnapshotTable table;
  table.real = {{"position", rows.position, 2, "m"}, {"radius", rows.radius, 1, "m"}};
  if (run.velocity_column) table.real.push_back({"velocity", rows.velocity, 2, "m/s"});
  table.integer = {{"gid", rows.gid}, {"body", rows.body}};
  return table;
}

std::string write(TempFiles& files, const std::string& tag, const Run& run) {
  geospar::io::OutputFile out(MPI_COMM_SELF, files.path(tag), run.meta);
  out.define_timeseries(run.series, std::vector<std::string>(run.series.size(), ""));
  for (const std::vector<double>& row : run.series_rows) out.append_timeseries(row);
  for (const Snapshot& snapshot : run.snapshots)
    out.write_snapshot(snapshot.step, snapshot.time, table_of(run, snapshot.rows));
  out.close();
  return out.path();
}

const std::vector<std::int64_t> sorted_gids = {10, 11, 12, 13};
const std::vector<std::int64_t> shuffled_gids = {12, 10, 13, 11};

const DiffEntry& entry(const DiffReport& report, const std::string& path) {
  const auto found =
      std::find_if(report.entries.begin(), report.entries.end(), [&](const DiffEntry& e) { return e.path == path; });
  REQUIRE(found != report.entries.end());
  return *found;
}

// Every entry but `path` (none, for "") shows no difference at all.
void only_differs_at(const DiffReport& report, const std::string& path) {
  for (const DiffEntry& e : report.entries) {
    if (e.path == path) continue;
    INFO(e.path);
    CHECK(e.max_abs_diff == 0.0);
    CHECK(e.beyond_tol == 0);
    CHECK_FALSE(e.at.has_value());
  }
}

void check_structural(const std::string& a, const std::string& b, const std::string& sentence) {
  CHECK_THROWS_WITH(diff_outputs(a, b, 0.0),
                    Catch::Matchers::Contains("differ in structure") && Catch::Matchers::Contains(sentence));
}

}  // namespace

TEST_CASE("the same rows in another gid order compare bitwise equal", "[io][diff]") {
  TempFiles files;
  Run shuffled = make_run(shuffled_gids);
  shuffled.meta.command_line = "mpirun -np 2 geospar run demo.toml";  // run-specific: not compared
  shuffled.meta.ranks = 2;
  shuffled.meta.threads = 2;
  shuffled.meta.git_sha = "def";
  shuffled.meta.resolved_deck = "[run]\nsteps = 3\n";
  const std::string a = write(files, "sorted", make_run(sorted_gids));
  const std::string b = write(files, "shuffled", shuffled);

  const DiffReport report = diff_outputs(a, b, 0.0);
  // 2 time series + 2 snapshots × (time attribute + 5 columns)
  REQUIRE(report.entries.size() == 14);
  CHECK(report.datasets() == 12);
  CHECK(report.within_tol());
  CHECK(report.max_abs_diff() == 0.0);
  only_differs_at(report, "");
  const DiffEntry& position = entry(report, "/snapshots/discs/000001/position");
  CHECK(position.item == DiffItem::snapshot_column);
  CHECK(position.values == 8);
  CHECK(entry(report, "/timeseries/kinetic_energy").values == 3);
  CHECK(entry(report, "/snapshots/discs/000000@time").item == DiffItem::attribute);
  CHECK(geospar::io::format_entry(position) == "/snapshots/discs/000001/position max_abs_diff=0 gid=- beyond_tol=0/8");
  CHECK(geospar::io::format_summary(report) == "diff: datasets=12 max_abs_diff=0 within_tol=yes");
}

TEST_CASE("one value perturbed by 1e-9 is found with its dataset and gid", "[io][diff]") {
  TempFiles files;
  Run perturbed = make_run(shuffled_gids);
  Rows& rows = perturbed.snapshots[1].rows;
  rows.position[2 * rows.row_of(12) + 1] += 1e-9;  // the y of gid 12
  const std::string a = write(files, "sorted", make_run(sorted_gids));
  const std::string b = write(files, "perturbed", perturbed);
  const std::string path = "/snapshots/discs/000001/position";

  const DiffReport exact = diff_outputs(a, b, 0.0);
  CHECK_FALSE(exact.within_tol());
  const DiffEntry& position = entry(exact, path);
  CHECK(position.beyond_tol == 1);
  REQUIRE(position.at.has_value());
  CHECK(*position.at == 12);
  CHECK(position.max_abs_diff == Approx(1e-9).epsilon(1e-6));
  CHECK(exact.max_abs_diff() == position.max_abs_diff);
  only_differs_at(exact, path);
  CHECK(geospar::io::format_entry(position) == path + " max_abs_diff=1e-09 gid=12 beyond_tol=1/8");
  CHECK(geospar::io::format_summary(exact) == "diff: datasets=12 max_abs_diff=1e-09 within_tol=no");

  const DiffReport loose = diff_outputs(a, b, 1e-8);
  CHECK(loose.within_tol());
  CHECK(entry(loose, path).beyond_tol == 0);
  CHECK(*entry(loose, path).at == 12);  // still located, though within tol
  CHECK(geospar::io::format_summary(loose) == "diff: datasets=12 max_abs_diff=1e-09 within_tol=yes");
  CHECK_FALSE(diff_outputs(a, b, 1e-10).within_tol());
}

TEST_CASE("time series, integer columns and snapshot times compare element-wise", "[io][diff]") {
  TempFiles files;
  const std::string a = write(files, "base", make_run(sorted_gids));

  Run series = make_run(sorted_gids);
  series.series_rows[2][1] = 0.25;
  const DiffReport by_row = diff_outputs(a, write(files, "series", series), 0.0);
  const DiffEntry& energy = entry(by_row, "/timeseries/kinetic_energy");
  CHECK(energy.item == DiffItem::timeseries_column);
  CHECK(*energy.at == 2);
  CHECK(energy.max_abs_diff == 0.25);
  only_differs_at(by_row, "/timeseries/kinetic_energy");
  CHECK(geospar::io::format_entry(energy) == "/timeseries/kinetic_energy max_abs_diff=0.25 row=2 beyond_tol=1/3");

  Run body = make_run(shuffled_gids);
  body.snapshots[0].rows.body[body.snapshots[0].rows.row_of(13)] += 3;
  const DiffReport by_gid = diff_outputs(a, write(files, "body", body), 2.5);  // 3 > 2.5
  CHECK(*entry(by_gid, "/snapshots/discs/000000/body").at == 13);
  CHECK(entry(by_gid, "/snapshots/discs/000000/body").max_abs_diff == 3.0);
  CHECK_FALSE(by_gid.within_tol());

  Run time = make_run(sorted_gids);
  time.snapshots[1].time = 2e-3;
  const DiffReport by_time = diff_outputs(a, write(files, "time", time), 0.0);
  const DiffEntry& time_entry = entry(by_time, "/snapshots/discs/000001@time");
  CHECK(time_entry.max_abs_diff == Approx(1e-3));
  CHECK_FALSE(time_entry.at.has_value());
  CHECK(geospar::io::format_entry(time_entry) == "/snapshots/discs/000001@time max_abs_diff=0.001 beyond_tol=1/1");
  only_differs_at(by_time, "/snapshots/discs/000001@time");
}

TEST_CASE("NaN matches only a bitwise-identical NaN, and tol 0 is bitwise", "[io][diff]") {
  TempFiles files;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Run with_nan = make_run(sorted_gids);
  with_nan.series_rows[1][1] = nan;
  const std::string a = write(files, "nan_a", with_nan);
  CHECK(diff_outputs(a, write(files, "nan_b", with_nan), 0.0).within_tol());

  const DiffReport against_number = diff_outputs(a, write(files, "number", make_run(sorted_gids)), 1.0);
  CHECK_FALSE(against_number.within_tol());
  CHECK(std::isinf(entry(against_number, "/timeseries/kinetic_energy").max_abs_diff));
  CHECK(*entry(against_number, "/timeseries/kinetic_energy").at == 1);

  Run zero = make_run(sorted_gids);
  zero.series_rows[0][0] = -0.0;  // bitwise different from 0.0, numerically equal
  const std::string negative = write(files, "negative_zero", zero);
  const std::string positive = write(files, "zero", make_run(sorted_gids));
  const DiffReport bitwise = diff_outputs(positive, negative, 0.0);
  CHECK_FALSE(bitwise.within_tol());
  CHECK(bitwise.max_abs_diff() == 0.0);
  CHECK(*entry(bitwise, "/timeseries/time").at == 0);
  CHECK(diff_outputs(positive, negative, 1e-12).within_tol());
}

TEST_CASE("an output without the XDMF's vertex index (an older geospar's) compares equal", "[io][diff]") {
  TempFiles files;
  const std::string a = write(files, "with_index", make_run(sorted_gids));
  const std::string b = write(files, "without_index", make_run(sorted_gids));
  {
    const hid_t file = H5Fopen(b.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    CHECK(H5Lexists(file, "xdmf", H5P_DEFAULT) > 0);
    CHECK(H5Ldelete(file, "xdmf", H5P_DEFAULT) >= 0);
    H5Fclose(file);
  }
  const DiffReport report = diff_outputs(a, b, 0.0);
  CHECK(report.datasets() == 12);  // /xdmf is not compared
  CHECK(report.within_tol());
  only_differs_at(report, "");
}

TEST_CASE("structural differences throw with a sentence saying what differs", "[io][diff]") {
  TempFiles files;
  const std::string a = write(files, "base", make_run(sorted_gids));

  Run missing = make_run(shuffled_gids);
  missing.snapshots[1].rows.erase_row(missing.snapshots[1].rows.row_of(13));
  check_structural(a, write(files, "missing_gid", missing), "snapshot /snapshots/discs/000001 has 4 rows in " + a);

  Run renamed = make_run(shuffled_gids);
  renamed.snapshots[1].rows.gid[renamed.snapshots[1].rows.row_of(13)] = 14;
  check_structural(a, write(files, "other_gid", renamed), "gid 13 is in snapshot /snapshots/discs/000001 of " + a);

  Run repeated = make_run(sorted_gids);
  repeated.snapshots[0].rows.gid[3] = 12;
  check_structural(write(files, "repeated_gid", repeated), a,
                   "gid 12 appears twice in snapshot /snapshots/discs/000000");

  Run fewer = make_run(sorted_gids);
  fewer.snapshots.pop_back();
  check_structural(a, write(files, "one_snapshot", fewer), "/snapshots/discs holds 2 snapshots in " + a);

  Run later = make_run(sorted_gids);
  later.snapshots[1].step = 200;
  check_structural(a, write(files, "later", later), "snapshot /snapshots/discs/000001 is at step 100 in " + a);

  Run shorter = make_run(sorted_gids);
  shorter.series_rows.pop_back();
  check_structural(a, write(files, "short_series", shorter), "/timeseries/time has 3 rows in " + a);

  Run no_velocity = make_run(sorted_gids);
  no_velocity.velocity_column = false;
  check_structural(a, write(files, "no_velocity", no_velocity),
                   "dataset /snapshots/discs/000000/velocity is in " + a + " but not in");

  Run other_dt = make_run(sorted_gids);
  other_dt.meta.extra[0].second = "2.0000000000000002e-05";
  check_structural(a, write(files, "other_dt", other_dt), "root attribute dt is '1.0000000000000001e-05' in " + a);
}

TEST_CASE("unreadable files and a bad tolerance are refused", "[io][diff]") {
  TempFiles files;
  const std::string a = write(files, "base", make_run(sorted_gids));
  const std::string missing = files.path("does_not_exist");
  CHECK_THROWS_WITH(diff_outputs(a, missing, 0.0), "cannot open " + missing + ": no such file");
  const std::string csv = std::filesystem::path(a).replace_extension(".csv").string();
  CHECK_THROWS_WITH(diff_outputs(csv, a, 0.0), "cannot open " + csv + ": not a readable HDF5 file");
  CHECK_THROWS_AS(diff_outputs(a, a, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(diff_outputs(a, a, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}
