// geospar bench biaxial|pullout: the real workloads timed as their drivers run them.
// The preparation runs untimed; the recorded loop (the shear, the pull) is the timed
// stretch, and its Performance is printed (the drivers' own closing lines follow).
#include <filesystem>

#include "drivers/commands.hpp"

namespace geospar::drivers {

namespace {

RunOptions bench_options(RunOptions options) {
  if (options.output.empty()) options.output = "out/bench-" + std::filesystem::path(options.deck).stem().string();
  options.quiet = true;
  options.performance = true;
  return options;
}

}  // namespace

int bench_biaxial(RunOptions options, const parallel::Communicator& mpi) {
  return biaxial_test(bench_options(std::move(options)), mpi);
}

int bench_pullout(RunOptions options, const parallel::Communicator& mpi) {
  return pullout(bench_options(std::move(options)), mpi);
}

}  // namespace geospar::drivers
