// Communicators: the world and its splits.
#include "parallel/mpi/communicator.hpp"

#include "parallel/mpi/mpi_check.hpp"

namespace geospar::parallel {

Communicator::Communicator(MPI_Comm comm, bool owned) : comm_(comm), owned_(owned) {
  GEOSPAR_MPI(MPI_Comm_rank(comm_, &rank_));
  GEOSPAR_MPI(MPI_Comm_size(comm_, &size_));
}

Communicator Communicator::world() { return Communicator(MPI_COMM_WORLD, false); }

Communicator Communicator::split(int group) const {
  MPI_Comm part = MPI_COMM_NULL;
  GEOSPAR_MPI(MPI_Comm_split(comm_, group, rank_, &part));
  return Communicator(part, true);
}

Communicator::Communicator(Communicator&& other) noexcept
    : comm_(other.comm_), owned_(other.owned_), rank_(other.rank_), size_(other.size_) {
  other.comm_ = MPI_COMM_NULL;
  other.owned_ = false;
}

Communicator::~Communicator() {
  if (owned_) MPI_Comm_free(&comm_);
}

}  // namespace geospar::parallel
