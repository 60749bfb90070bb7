// Global exact sums are bitwise independent of the rank count: every rank adds its
// share of one fixed list of values, and the total equals the serial exact sum.
#include <random>

#include <catch2/catch.hpp>

#include "parallel/reduce/exact_allreduce.hpp"

TEST_CASE("exact all-reduce gives the serial exact sum on any rank count", "[parallel]") {
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> values(10000);
  for (double& v : values) v = std::ldexp(u(rng), static_cast<int>(rng() % 80) - 40);
  geospar::core::ExactSum serial;
  for (const double v : values) serial.add(v);
  geospar::core::ExactSum mine;
  for (std::size_t k = static_cast<std::size_t>(rank); k < values.size(); k += static_cast<std::size_t>(size))
    mine.add(values[k]);
  geospar::parallel::exact_allreduce(MPI_COMM_WORLD, std::span(&mine, 1));
  CHECK(mine.value() == serial.value());
  CHECK(mine.normalised() == serial.normalised());
}
