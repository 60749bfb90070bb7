// Printing and propagating collective and local errors.
#include "parallel/mpi/errors.hpp"

#include <cstdio>
#include <cstdlib>

namespace geospar::parallel {

namespace {
std::string last_error;
}

const std::string& last_collective_error() { return last_error; }

void report_collective_error(MPI_Comm comm, const std::string& message) {
  last_error = message;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) {
    std::fprintf(stderr, "geospar: error: %s\n", message.c_str());
    std::fflush(stderr);
  }
}

void report_local_error(const std::string& message, std::int64_t step, std::int64_t gid) {
  int rank = -1;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::fprintf(stderr, "geospar: rank %d, step %lld, gid %lld: %s\n", rank, static_cast<long long>(step),
               static_cast<long long>(gid), message.c_str());
  std::fflush(stderr);
}

void local_fatal(const std::string& message, std::int64_t step, std::int64_t gid) {
  report_local_error(message, step, gid);
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Abort(MPI_COMM_WORLD, 3);
  std::abort();
}

}  // namespace geospar::parallel
