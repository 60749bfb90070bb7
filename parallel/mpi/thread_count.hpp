// OpenMP threads per rank with no manual tuning: when OMP_NUM_THREADS is not set,
// the cores of a node are shared evenly between the ranks on it (so two ranks on a
// two-core machine run one thread each instead of oversubscribing).
#pragma once

#include <mpi.h>

namespace geospar::parallel {

// Sets the OpenMP thread count as above and returns it. Collective over `comm`.
int configure_threads(MPI_Comm comm);

}  // namespace geospar::parallel
