// Sharing a node's cores between its ranks.
#include "parallel/mpi/thread_count.hpp"

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "parallel/mpi/mpi_check.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace geospar::parallel {

int configure_threads(MPI_Comm comm) {
  MPI_Comm node = MPI_COMM_NULL;
  GEOSPAR_MPI(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node));
  int ranks_on_node = 1;
  GEOSPAR_MPI(MPI_Comm_size(node, &ranks_on_node));
  GEOSPAR_MPI(MPI_Comm_free(&node));
#ifdef _OPENMP
  if (std::getenv("OMP_NUM_THREADS") == nullptr) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    omp_set_num_threads(std::max(1, cores / ranks_on_node));
  }
  return omp_get_max_threads();
#else
  (void)ranks_on_node;
  return 1;
#endif
}

}  // namespace geospar::parallel
