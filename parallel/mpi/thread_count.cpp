// Sharing a node's cores between its ranks.
#include "parallel/mpi/thread_count.hpp"

#include <algorithm>
#include <cstdlib>
#include <thread>

#include <sched.h>

#include "core/storage/threading.hpp"
#include "parallel/mpi/mpi_check.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace geospar::parallel {

int configure_threads(MPI_Comm comm) {
  if (const char* items = std::getenv("GEOSPAR_MIN_PARALLEL_ITEMS")) {
    char* end = nullptr;
    const long long n = std::strtoll(items, &end, 10);
    if (end != items && *end == '\0' && n >= 1) core::set_min_parallel_items(n);
  }
  MPI_Comm node = MPI_COMM_NULL;
  GEOSPAR_MPI(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node));
  int ranks_on_node = 1;
  GEOSPAR_MPI(MPI_Comm_size(node, &ranks_on_node));
  GEOSPAR_MPI(MPI_Comm_free(&node));
#ifdef _OPENMP
  if (std::getenv("OMP_NUM_THREADS") == nullptr) {
    // A launcher that bound this rank to some cores (mpirun binds to a core by
    // default for small runs) decides: one thread per core of the binding. Unbound
    // ranks share the node's cores evenly.
    const int node_cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    cpu_set_t mask;
    CPU_ZERO(&mask);
    const int bound_cores = sched_getaffinity(0, sizeof mask, &mask) == 0 ? CPU_COUNT(&mask) : node_cores;
    const int threads = bound_cores < node_cores ? bound_cores : node_cores / ranks_on_node;
    omp_set_num_threads(std::max(1, threads));
  }
  return omp_get_max_threads();
#else
  (void)ranks_on_node;
  return 1;
#endif
}

}  // namespace geospar::parallel
