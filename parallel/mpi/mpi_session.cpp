// MPI start-up and shut-down.
#include "parallel/mpi/mpi_session.hpp"

#include <cstdio>
#include <cstdlib>

#include "parallel/mpi/mpi_check.hpp"

namespace geospar::parallel {

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  GEOSPAR_MPI(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided));
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "geospar: this MPI library does not support MPI_THREAD_FUNNELED\n");
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
}

MpiSession::~MpiSession() { MPI_Finalize(); }

}  // namespace geospar::parallel
