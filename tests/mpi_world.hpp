// Rank and size of MPI_COMM_WORLD for MPI tests.
#pragma once

#include <mpi.h>

namespace geospar::test {

inline int comm_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

inline int comm_size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

}  // namespace geospar::test
