// OpenMP threads per rank with no manual tuning: when OMP_NUM_THREADS is not set, a
// rank bound to cores by its launcher runs one thread per bound core, and unbound
// ranks share the node's cores evenly (two ranks on a two-core machine run one
// thread each instead of oversubscribing).
#pragma once

#include <mpi.h>

namespace geospar::parallel {

// Sets the OpenMP thread count as above and returns it. Collective over `comm`.
int configure_threads(MPI_Comm comm);

}  // namespace geospar::parallel
