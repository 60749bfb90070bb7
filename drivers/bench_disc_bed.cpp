// geospar bench disc-bed: the scenario of the LAMMPS peer deck
// (shared/peers/lammps-disc-bed.in), in its reduced (LJ) units:
//   discs on a square lattice of spacing 1.3 at (1.3·i, 1.3·j), i = 1..NX−1, j = 1..NY
//   (LAMMPS's `lattice sq 0.591716` points inside its fill region), x jittered by
//   U[−0.05, 0.05], diameters U[0.8, 1.2], areal density 4/π, disc inertia;
//   gran/hooke/history kn = 2000, kt = 2/7·kn, γn = 50, no tangential damping
//   (the peer's dampflag 0), friction 0.5; walls x = 0, x = W, y = 0 with the same
//   law; gravity 1 along −y; dt = 0.001.
// Settles S steps, then times K steps: particles × K / wall time = particle-steps/s.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/bodies/lattice_fill.hpp"
#include "core/system/system_state.hpp"
#include "drivers/commands.hpp"
#include "drivers/performance_report.hpp"
#include "drivers/run_loop.hpp"
#include "parallel/domain/mpi_domain.hpp"

namespace geospar::drivers {

int bench_disc_bed(const DiscBedOptions& o, const parallel::Communicator& mpi) {
  // ---- materials and contact table ----
  core::SystemState s;
  const int grain = s.table.add_material("disc", 4.0 / std::numbers::pi);
  const int wall = s.table.add_material("wall", 0.0);
  const double kn = 2000.0;
  const core::ContactParams law{kn, 2.0 / 7.0 * kn, 0.5, 50.0, 0.0};
  s.table.set_pair(grain, grain, law);
  s.table.set_pair(grain, wall, law);

  // ---- geometry ----
  const double spacing = 1.3;
  const double width = o.nx * spacing;
  s.walls.push_back(core::line_wall(1, "left", {0.0, 0.0}, {1.0, 0.0}, wall));
  s.walls.push_back(core::line_wall(2, "right", {width, 0.0}, {-1.0, 0.0}, wall));
  s.walls.push_back(core::line_wall(3, "floor", {0.0, 0.0}, {0.0, 1.0}, wall));
  {  // every rank builds the whole bed; the decomposition keeps each rank's cells
    core::LatticeFill fill;
    fill.lower = {spacing, spacing};
    fill.upper = {width - 0.6, o.ny * spacing + 0.6};
    fill.spacing = spacing;
    fill.radius_min = 0.4;
    fill.radius_max = 0.6;
    fill.jitter_x = 0.05;
    fill.seed = 4321;
    fill.material = grain;
    core::lattice_fill(fill, 10, s.table, s.bodies, s.discs);
  }
  s.params.gravity = {0.0, -1.0};
  s.params.skin = o.skin;
  s.params.dt = 0.001;

  // ---- solver ----
  const double dt = s.params.dt;
  core::Engine engine = parallel::mpi_engine(mpi.comm(), std::move(s));
  engine.prepare();
  const double dt_critical = engine.critical_time_step();
  const auto n = static_cast<std::size_t>(engine.total_bodies());
  if (mpi.rank() == 0)
    std::printf("disc bed: %zu discs, %d × %d lattice, dt = %g (critical estimate %.4g), skin %g, %d rank(s)\n", n,
                o.nx - 1, o.ny, dt, dt_critical, o.skin, mpi.size());

  // ---- run: settle, then time ----
  const auto t0 = std::chrono::steady_clock::now();
  run_stage(engine, {.max_steps = o.settle});
  MPI_Barrier(mpi.comm());
  const auto t1 = std::chrono::steady_clock::now();
  engine.reset_profile();
  // Ten equal segments: the spread shows how noisy the machine was.
  std::vector<double> segment_rates;
  const std::int64_t segment = std::max<std::int64_t>(1, o.steps / 10);
  for (std::int64_t done = 0; done < o.steps;) {
    const std::int64_t count = std::min(segment, o.steps - done);
    const auto start = std::chrono::steady_clock::now();
    run_stage(engine, {.max_steps = count});
    MPI_Barrier(mpi.comm());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    segment_rates.push_back(static_cast<double>(n) * static_cast<double>(count) / seconds);
    done += count;
  }
  const auto t2 = std::chrono::steady_clock::now();
  std::sort(segment_rates.begin(), segment_rates.end());

  // ---- report ----
  const double timed_s = std::chrono::duration<double>(t2 - t1).count();
  const Performance p = measure_performance(engine, timed_s, 0.0);
  const double imbalance = engine.imbalance();
  if (mpi.rank() != 0) return 0;
  std::printf("settled %lld steps in %.1f s; timed %lld steps in %.2f s\n", static_cast<long long>(o.settle),
              std::chrono::duration<double>(t1 - t0).count(), static_cast<long long>(o.steps), timed_s);
  std::printf("segments of %lld steps: particle-steps/s min %.4g median %.4g max %.4g\n",
              static_cast<long long>(segment), segment_rates.front(), segment_rates[segment_rates.size() / 2],
              segment_rates.back());
  std::printf("load_imbalance=%.3f repartitions=%d\n", imbalance, engine.domain().repartitions());
  print_performance("disc bed", p);
  return 0;
}

}  // namespace geospar::drivers
