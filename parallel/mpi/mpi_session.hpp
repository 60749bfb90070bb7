// RAII for MPI itself: MPI_Init_thread (FUNNELED: only the main thread calls MPI,
// OpenMP threads never do) on construction, MPI_Finalize on destruction.
#pragma once

#include <mpi.h>

namespace geospar::parallel {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  MPI_Comm world() const { return MPI_COMM_WORLD; }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace geospar::parallel
