#include "parallel/mpi/root_broadcast.hpp"

#include <algorithm>
#include <climits>

#include "parallel/mpi/mpi_check.hpp"

namespace geospar::parallel {

namespace {

template <class Bytes>
void broadcast_sized(MPI_Comm comm, Bytes& bytes) {
  unsigned long long size = bytes.size();
  GEOSPAR_MPI(MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, comm));
  bytes.resize(size);
  for (unsigned long long at = 0; at < size; at += INT_MAX) {
    const auto count = static_cast<int>(std::min<unsigned long long>(INT_MAX, size - at));
    GEOSPAR_MPI(MPI_Bcast(bytes.data() + at, count, MPI_CHAR, 0, comm));
  }
}

}  // namespace

void broadcast_bytes(MPI_Comm comm, std::vector<char>& bytes) { broadcast_sized(comm, bytes); }

void broadcast_text(MPI_Comm comm, std::string& text) { broadcast_sized(comm, text); }

int broadcast_int(MPI_Comm comm, int value) {
  GEOSPAR_MPI(MPI_Bcast(&value, 1, MPI_INT, 0, comm));
  return value;
}

bool broadcast_flag(MPI_Comm comm, bool flag) { return broadcast_int(comm, flag ? 1 : 0) != 0; }

}  // namespace geospar::parallel
