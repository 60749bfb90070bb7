// Failure path of the MPI checking wrapper.
#include "parallel/mpi/mpi_check.hpp"

#include <cstdio>

namespace geospar::parallel {

void mpi_fail(const char* what, int code) {
  int rank = -1;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  char text[MPI_MAX_ERROR_STRING] = {0};
  int length = 0;
  MPI_Error_string(code, text, &length);
  std::fprintf(stderr, "geospar: rank %d: MPI call `%s` failed: %s\n", rank, what, text);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 3);
  std::abort();
}

}  // namespace geospar::parallel
