// RAII for MPI itself: MPI_Init_thread (FUNNELED: only the main thread calls MPI,
// OpenMP threads never do) on construction, MPI_Finalize on destruction. The
// communicators to run on: communicator.hpp.
#pragma once

#include <mpi.h>

namespace geospar::parallel {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

}  // namespace geospar::parallel
