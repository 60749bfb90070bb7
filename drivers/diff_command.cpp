// geospar diff A.h5 B.h5 [--tol X]: rank 0 compares two output files and prints the
// result; under mpirun every other rank waits for rank 0's exit status and returns it.
#include <cstdio>
#include <exception>

#include "drivers/commands.hpp"
#include "io/diff/h5_diff.hpp"
#include "parallel/mpi/root_broadcast.hpp"

namespace geospar::drivers {

namespace {

// One line per compared item, then the summary line on stdout; a structural difference or
// unreadable file as one sentence on stderr. Returns the exit status.
int compare_and_print(const DiffOptions& options) {
  int status = 2;
  try {
    const io::DiffReport report = io::diff_outputs(options.a, options.b, options.tol);
    for (const io::DiffEntry& entry : report.entries) std::printf("%s\n", io::format_entry(entry).c_str());
    std::printf("%s\n", io::format_summary(report).c_str());
    status = report.within_tol() ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "geospar diff: %s\n", error.what());
  }
  std::fflush(stdout);  // before MPI_Finalize, so that mpirun forwards all of it
  std::fflush(stderr);
  return status;
}

}  // namespace

int diff_files(const DiffOptions& options, const parallel::Communicator& mpi) {
  return parallel::broadcast_int(mpi.comm(), mpi.rank() == 0 ? compare_and_print(options) : 0);
}

}  // namespace geospar::drivers
