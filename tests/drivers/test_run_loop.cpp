// The shared run loop (drivers/run_loop.hpp) on a small bed of discs falling onto a
// floor, on one rank and on two: run_stage's step limits, the points where it
// evaluates its stop criterion (before the first step, every check_every steps, after
// the last), min_steps, the hooks before and after each step; run_loop's time-series
// rows (every series_every steps and a closing one) and snapshots. References: the
// contracts of run_loop.hpp, counted here.
#include <catch2/catch.hpp>

#include <filesystem>
#include <vector>

#include "core/bodies/lattice_fill.hpp"
#include "drivers/run_loop.hpp"
#include "parallel/domain/mpi_domain.hpp"
#include "parallel/mpi/communicator.hpp"
#include "tests/drivers/timeseries_column.hpp"

using namespace geospar;

namespace {

// 7 × 4 discs of radius 0.4–0.6 on a lattice of spacing 1.3, under gravity, over a floor.
core::Engine disc_bed() {
  core::SystemState s;
  const int grain = s.table.add_material("disc", 1.0);
  const int wall = s.table.add_material("wall", 0.0);
  const core::ContactParams law{2000.0, 500.0, 0.5, 50.0, 0.0};
  s.table.set_pair(grain, grain, law);
  s.table.set_pair(grain, wall, law);
  s.walls.push_back(core::line_wall(1, "floor", {0.0, 0.0}, {0.0, 1.0}, wall));
  core::LatticeFill fill;
  fill.lower = {1.3, 1.3};
  fill.upper = {10.0, 6.0};
  fill.spacing = 1.3;
  fill.radius_min = 0.4;
  fill.radius_max = 0.6;
  fill.seed = 7;
  fill.material = grain;
  core::lattice_fill(fill, 1, s.table, s.bodies, s.discs);
  s.params.gravity = {0.0, -1.0};
  s.params.skin = 0.2;
  s.params.dt = 0.001;
  core::Engine engine = parallel::mpi_engine(MPI_COMM_WORLD, std::move(s));
  engine.prepare();
  return engine;
}

}  // namespace

TEST_CASE("run_stage steps to its limit", "[run_loop]") {
  core::Engine engine = disc_bed();
  const drivers::StageResult r = drivers::run_stage(engine, {.max_steps = 25});
  CHECK(r.steps == 25);
  CHECK_FALSE(r.met);
  CHECK(engine.step_index() == 25);
}

TEST_CASE("run_stage evaluates its criterion before, every check_every steps and at the limit", "[run_loop]") {
  core::Engine engine = disc_bed();
  std::vector<std::int64_t> evaluated;
  drivers::Stage stage{.max_steps = 100, .check_every = 5};

  SECTION("it stops at the first evaluation that holds") {
    stage.until = [&] {
      evaluated.push_back(engine.step_index());
      return engine.step_index() >= 7;
    };
    const drivers::StageResult r = drivers::run_stage(engine, stage);
    CHECK(evaluated == std::vector<std::int64_t>{0, 5, 10});
    CHECK(r.steps == 10);
    CHECK(r.met);
  }
  SECTION("not before min_steps") {
    stage.min_steps = 12;
    stage.until = [&] {
      evaluated.push_back(engine.step_index());
      return true;
    };
    const drivers::StageResult r = drivers::run_stage(engine, stage);
    CHECK(evaluated == std::vector<std::int64_t>{0, 5, 10, 15});
    CHECK(r.steps == 15);
    CHECK(r.met);
  }
  SECTION("and after the last step when the limit is not a multiple of check_every") {
    stage.max_steps = 12;
    stage.until = [&] {
      evaluated.push_back(engine.step_index());
      return false;
    };
    const drivers::StageResult r = drivers::run_stage(engine, stage);
    CHECK(evaluated == std::vector<std::int64_t>{0, 5, 10, 12});
    CHECK(r.steps == 12);
    CHECK_FALSE(r.met);
  }
}

TEST_CASE("run_stage calls its hooks around each step", "[run_loop]") {
  core::Engine engine = disc_bed();
  std::vector<std::int64_t> before, after;
  drivers::Stage stage{.max_steps = 10};
  stage.before_step = [&](std::int64_t done) {
    CHECK(engine.step_index() == done);
    before.push_back(done);
  };
  stage.after_step = [&] {
    after.push_back(engine.step_index());
    return engine.step_index() == 3;
  };
  const drivers::StageResult r = drivers::run_stage(engine, stage);
  CHECK(r.steps == 3);
  CHECK(before == std::vector<std::int64_t>{0, 1, 2});
  CHECK(after == std::vector<std::int64_t>{1, 2, 3});
}

TEST_CASE("run_loop writes a row every series_every steps, a closing row and its snapshots", "[run_loop]") {
  const parallel::Communicator mpi = parallel::Communicator::world();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "geospar-test-run-loop";
  const std::filesystem::path h5 = dir / ("loop-" + std::to_string(mpi.size()) + ".h5");
  if (mpi.rank() == 0) std::filesystem::create_directories(dir);
  MPI_Barrier(mpi.comm());
  core::Engine engine = disc_bed();
  io::RunMetadata meta;
  meta.kind = "simulation";
  io::OutputFile out(mpi.comm(), h5.string(), meta);
  drivers::LoopSettings settings;
  settings.last_step = 10;
  settings.series_every = 4;
  settings.snapshot_every = 3;
  int rows = 0;
  drivers::LoopHooks hooks;
  hooks.extra_columns.push_back(
      {"row", "1", [&](const core::SystemState&, const core::Diagnostics&) { return static_cast<double>(rows); }});
  hooks.on_row = [&](const core::Diagnostics&) {
    ++rows;
    return drivers::RowAction{};
  };
  const drivers::LoopSummary summary = drivers::run_loop(engine, out, settings, hooks);
  CHECK(engine.step_index() == 10);
  // Snapshots: the first, steps 3, 6, 9 (periodic, before the last step), the closing one.
  CHECK(summary.snapshots == 5);
  MPI_Barrier(mpi.comm());
  if (mpi.rank() == 0) {
    CHECK(test::timeseries_column(h5, "step") == std::vector<double>{0.0, 4.0, 8.0, 10.0});
    CHECK(test::timeseries_column(h5, "row") == std::vector<double>{0.0, 1.0, 2.0, 3.0});
  }
}

TEST_CASE("a diverging run stops on every rank with a StepFault, the state it reached in a snapshot", "[run_loop]") {
  const parallel::Communicator mpi = parallel::Communicator::world();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "geospar-test-run-loop";
  const std::filesystem::path h5 = dir / ("diverging-" + std::to_string(mpi.size()) + ".h5");
  if (mpi.rank() == 0) std::filesystem::create_directories(dir);
  MPI_Barrier(mpi.comm());
  core::Engine engine = disc_bed();
  // dt = 0.5 s: after one step under g = 1 m/s² every disc moves at 0.5 m/s, 0.25 m a step,
  // above the ceiling's speed skin/(2·dt) = 0.2 m/s.
  engine.set_time_step(0.5);
  io::RunMetadata meta;
  meta.kind = "simulation";
  io::OutputFile out(mpi.comm(), h5.string(), meta);
  drivers::LoopSettings settings;
  settings.last_step = 10;
  std::string what;
  std::int64_t step = -1;
  try {
    drivers::run_loop(engine, out, settings);
  } catch (const core::StepFault& fault) {
    what = fault.what();
    step = fault.step();
  }
  CHECK_THAT(what, Catch::Matchers::Contains("the kinetic energy"));
  CHECK(step == 1);
  MPI_Barrier(mpi.comm());
  if (mpi.rank() == 0) {  // the first snapshot and the fault's
    CHECK(test::timeseries_column(h5, "step") == std::vector<double>{0.0, 1.0});
    const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    CHECK(H5Lexists(file, "/snapshots/discs/000001", H5P_DEFAULT) > 0);
    CHECK(H5Lexists(file, "/snapshots/discs/000002", H5P_DEFAULT) == 0);
    H5Fclose(file);
  }
}
