// Rank 0's bytes, text, int and flag reach every rank whatever the others held: a
// longer or shorter buffer, an empty one.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "parallel/mpi/root_broadcast.hpp"

namespace {

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

}  // namespace

TEST_CASE("rank 0's bytes and text replace every other rank's, whatever their size", "[parallel]") {
  const int rank = world_rank();
  for (const std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{70000}}) {
    std::vector<char> root(size);
    for (std::size_t k = 0; k < size; ++k) root[k] = static_cast<char>((k * 7 + 3) % 251);
    std::vector<char> bytes = rank == 0 ? root : std::vector<char>(static_cast<std::size_t>(5 + 9 * rank), 'x');
    geospar::parallel::broadcast_bytes(MPI_COMM_WORLD, bytes);
    INFO("size " << size);
    CHECK(bytes == root);

    const std::string root_text(root.begin(), root.end());
    std::string text = rank == 0 ? root_text : std::string(static_cast<std::size_t>(3 * rank), 'y');
    geospar::parallel::broadcast_text(MPI_COMM_WORLD, text);
    CHECK(text == root_text);
  }
}

TEST_CASE("rank 0's int and flag are every rank's", "[parallel]") {
  const int rank = world_rank();
  CHECK(geospar::parallel::broadcast_int(MPI_COMM_WORLD, rank == 0 ? -17 : rank) == -17);
  CHECK(geospar::parallel::broadcast_flag(MPI_COMM_WORLD, rank == 0) == true);
  CHECK(geospar::parallel::broadcast_flag(MPI_COMM_WORLD, rank != 0) == false);
}
