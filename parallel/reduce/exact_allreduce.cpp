// Integer all-reduce of exact-sum limbs.
#include "parallel/reduce/exact_allreduce.hpp"

#include <vector>

#include "parallel/mpi/mpi_check.hpp"

namespace geospar::parallel {

void exact_allreduce(MPI_Comm comm, std::span<core::ExactSum> sums) {
  constexpr int limbs = core::ExactSum::limbs;
  std::vector<std::int64_t> buffer(sums.size() * limbs);
  for (std::size_t k = 0; k < sums.size(); ++k) {
    const auto l = sums[k].normalised();
    std::copy(l.begin(), l.end(), buffer.begin() + static_cast<std::ptrdiff_t>(k * limbs));
  }
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, buffer.data(), static_cast<int>(buffer.size()), MPI_INT64_T, MPI_SUM, comm));
  for (std::size_t k = 0; k < sums.size(); ++k) {
    std::array<std::int64_t, limbs> l{};
    std::copy(buffer.begin() + static_cast<std::ptrdiff_t>(k * limbs),
              buffer.begin() + static_cast<std::ptrdiff_t>((k + 1) * limbs), l.begin());
    sums[k] = core::ExactSum::from_limbs(l);
  }
}

double exact_allreduce(MPI_Comm comm, double local_value) {
  core::ExactSum s;
  s.add(local_value);
  exact_allreduce(comm, std::span(&s, 1));
  return s.value();
}

}  // namespace geospar::parallel
