// Deterministic global sums over ranks: every rank's ExactSum limbs are summed as
// integers, so the result is bitwise the same whatever the rank count or order.
#pragma once

#include <mpi.h>

#include <span>

#include "core/diagnostics/exact_sum.hpp"

namespace geospar::parallel {

// In place: every rank's sums[k] becomes the global sum over ranks. Collective.
void exact_allreduce(MPI_Comm comm, std::span<core::ExactSum> sums);

// Convenience: global exact sum of one value per rank.
double exact_allreduce(MPI_Comm comm, double local_value);

}  // namespace geospar::parallel
