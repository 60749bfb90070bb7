// Rank 0's values on every rank of `comm` (MPI_Bcast from rank 0): what one rank read or
// decided (a file's bytes, a problem's message, a verdict), made every rank's. Each is
// collective over `comm`; the other ranks' arguments are replaced.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

namespace geospar::parallel {

// Any size: its length first, then the bytes in pieces an int count holds.
void broadcast_bytes(MPI_Comm comm, std::vector<char>& bytes);
void broadcast_text(MPI_Comm comm, std::string& text);
int broadcast_int(MPI_Comm comm, int value);
bool broadcast_flag(MPI_Comm comm, bool flag);

}  // namespace geospar::parallel
