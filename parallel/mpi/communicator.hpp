// The communicator a driver runs on, with this process's rank and the group size.
// `world()` is the whole job; `split(group)` makes the sub-communicators on which
// independent runs (the tests of a calibration) proceed side by side. A split
// communicator is freed when its Communicator goes (before MPI_Finalize).
#pragma once

#include <mpi.h>

namespace geospar::parallel {

class Communicator {
 public:
  static Communicator world();

  // Collective over this communicator: the ranks passing the same `group` form one
  // new communicator, ordered as here.
  Communicator split(int group) const;

  Communicator(Communicator&& other) noexcept;
  Communicator& operator=(Communicator&&) = delete;
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;
  ~Communicator();

  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  Communicator(MPI_Comm comm, bool owned);

  MPI_Comm comm_ = MPI_COMM_NULL;
  bool owned_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace geospar::parallel
