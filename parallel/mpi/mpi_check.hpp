// The one checking wrapper for MPI return codes: a failed call becomes a local
// fatal error naming the call, the rank and the MPI error string.
#pragma once

#include <mpi.h>

namespace geospar::parallel {

// Prints "geospar: rank R: MPI call `what` failed: <MPI error string>" and aborts.
[[noreturn]] void mpi_fail(const char* what, int code);

inline void mpi_check(int code, const char* what) {
  if (code != MPI_SUCCESS) mpi_fail(what, code);
}

}  // namespace geospar::parallel

// GEOSPAR_MPI(MPI_Allreduce(...)) checks the call and names it on failure.
#define GEOSPAR_MPI(call) ::geospar::parallel::mpi_check((call), #call)
