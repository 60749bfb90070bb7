// Decomposition grid sizing, global cell loads, and the METIS cell → rank partition:
// balance on a trench-like load, agreement of all ranks, symmetric neighbour ranks.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/mpi_world.hpp"

#include "parallel/decomposition/cell_partition.hpp"
#include "parallel/decomposition/decomposition_grid.hpp"

using geospar::core::Vec2;
using geospar::parallel::CellPartition;
using geospar::parallel::DecompositionGrid;

namespace {

using geospar::test::comm_rank;
using geospar::test::comm_size;

DecompositionGrid unit_grid(int nx, int ny) {
  DecompositionGrid grid;
  grid.origin = Vec2::Zero();
  grid.side = 1.0;
  grid.nx = nx;
  grid.ny = ny;
  return grid;
}

// 40 × 40 cells: load 20 below the surface y = 20, 0 above, and an empty trench
// 8 cells wide and 10 deep cut down from the surface.
std::vector<std::int64_t> trench_loads(const DecompositionGrid& grid) {
  std::vector<std::int64_t> loads(static_cast<std::size_t>(grid.cells()), 0);
  for (int c = 0; c < grid.cells(); ++c) {
    const int x = grid.ix(c);
    const int y = grid.iy(c);
    const bool below_surface = y < 20;
    const bool in_trench = x >= 16 && x < 24 && y >= 10 && y < 20;
    loads[static_cast<std::size_t>(c)] = below_surface && !in_trench ? 20 : 0;
  }
  return loads;
}

// True when every rank holds the same owners, entry by entry (min and max over ranks agree).
bool owners_agree(std::span<const int> owners) {
  std::vector<int> lo(owners.begin(), owners.end());
  std::vector<int> hi(owners.begin(), owners.end());
  MPI_Allreduce(MPI_IN_PLACE, lo.data(), static_cast<int>(lo.size()), MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, hi.data(), static_cast<int>(hi.size()), MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return std::equal(lo.begin(), lo.end(), owners.begin()) && std::equal(hi.begin(), hi.end(), owners.begin());
}

// Neighbour ranks by brute force over all pairs of cells, from cell coordinates alone.
std::vector<std::set<int>> brute_force_neighbours(const CellPartition& partition) {
  const auto& grid = partition.grid();
  std::vector<std::set<int>> out(static_cast<std::size_t>(partition.parts()));
  for (int a = 0; a < grid.cells(); ++a)
    for (int b = 0; b < grid.cells(); ++b) {
      const int dx = std::abs(grid.ix(a) - grid.ix(b));
      const int dy = std::abs(grid.iy(a) - grid.iy(b));
      if (std::max(dx, dy) == 1 && partition.owner(a) != partition.owner(b))
        out[static_cast<std::size_t>(partition.owner(a))].insert(partition.owner(b));
    }
  return out;
}

void check_neighbour_ranks(const CellPartition& partition) {
  const auto expected = brute_force_neighbours(partition);
  for (int r = 0; r < partition.parts(); ++r) {
    const auto got = partition.neighbour_ranks(r);
    CHECK(std::is_sorted(got.begin(), got.end()));
    CHECK(std::vector<int>(expected[static_cast<std::size_t>(r)].begin(),
                           expected[static_cast<std::size_t>(r)].end()) == got);
    for (const int q : got) {
      CHECK(q != r);
      const auto back = partition.neighbour_ranks(q);
      CHECK(std::binary_search(back.begin(), back.end(), r));
    }
  }
}

}  // namespace

TEST_CASE("make_decomposition_grid covers the box with cells no smaller than min_side", "[parallel][decomposition]") {
  struct Box {
    Vec2 lo, hi;
    double min_side;
  };
  const std::vector<Box> boxes = {
      {{-1.3, 2.0}, {4.1, 3.05}, 0.37},  // uneven extents
      {{0.0, 0.0}, {1.0, 1.0}, 0.1},     // extent a multiple of min_side, up to rounding
      {{0.0, 0.0}, {0.3, 0.7}, 0.1},     // 0.3 / 0.1 rounds below 3
      {{2.0, 2.0}, {2.0, 2.0}, 0.5},     // a point
      {{0.0, 0.0}, {0.2, 5.0}, 1.0},     // thinner than one cell
  };
  for (const auto& box : boxes) {
    const auto grid = geospar::parallel::make_decomposition_grid(box.lo, box.hi, box.min_side);
    INFO("box (" << box.lo.x() << ", " << box.lo.y() << ") – (" << box.hi.x() << ", " << box.hi.y() << "), min_side "
                 << box.min_side << ": nx " << grid.nx << ", ny " << grid.ny << ", side " << grid.side);
    CHECK(grid.side >= box.min_side);
    CHECK(grid.nx >= 1);
    CHECK(grid.ny >= 1);
    CHECK(grid.origin == box.lo);
    CHECK(grid.origin.x() + grid.nx * grid.side >= box.hi.x());
    CHECK(grid.origin.y() + grid.ny * grid.side >= box.hi.y());
    // No cell more than needed: dropping a column or row would leave the box uncovered.
    CHECK((grid.nx == 1 || grid.origin.x() + (grid.nx - 1) * grid.side < box.hi.x()));
    CHECK((grid.ny == 1 || grid.origin.y() + (grid.ny - 1) * grid.side < box.hi.y()));
    CHECK(grid.cell_of(box.lo) == 0);
    CHECK(grid.cell_of(box.hi) == grid.cells() - 1);
  }

  SECTION("max_cells bounds the grid by growing the side") {
    const auto grid = geospar::parallel::make_decomposition_grid({0.0, 0.0}, {100.0, 100.0}, 0.01, 1000);
    CHECK(grid.cells() <= 1000);
    CHECK(grid.side >= 0.01);
    CHECK(grid.nx * grid.side >= 100.0);
    CHECK(grid.ny * grid.side >= 100.0);
  }

  SECTION("bad boxes and sides are refused") {
    using geospar::parallel::make_decomposition_grid;
    CHECK_THROWS_AS(make_decomposition_grid({0.0, 0.0}, {1.0, 1.0}, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(make_decomposition_grid({0.0, 0.0}, {1.0, 1.0}, -1.0), std::invalid_argument);
    CHECK_THROWS_AS(make_decomposition_grid({0.0, 0.0}, {-1.0, 1.0}, 0.1), std::invalid_argument);
    CHECK_THROWS_AS(make_decomposition_grid({0.0, 0.0}, {1.0, std::nan("")}, 0.1), std::invalid_argument);
  }
}

TEST_CASE("decomposition grid numbers cells row-major, clamps points and lists 8-neighbours",
          "[parallel][decomposition]") {
  DecompositionGrid grid;
  grid.origin = Vec2(-2.0, 1.0);
  grid.side = 0.5;
  grid.nx = 4;
  grid.ny = 3;
  REQUIRE(grid.cells() == 12);
  for (int c = 0; c < grid.cells(); ++c) {
    const Vec2 centre = grid.origin + grid.side * Vec2(grid.ix(c) + 0.5, grid.iy(c) + 0.5);
    CHECK(grid.cell_of(centre) == c);
    CHECK(grid.cell_at(grid.ix(c), grid.iy(c)) == c);
  }
  CHECK(grid.cell_of(grid.origin + Vec2(0.75, 0.25)) == 1);  // x fastest
  CHECK(grid.cell_of(grid.origin + Vec2(0.25, 0.75)) == 4);
  CHECK(grid.cell_of(Vec2(-100.0, -100.0)) == 0);
  CHECK(grid.cell_of(Vec2(100.0, 100.0)) == 11);
  CHECK(grid.cell_of(Vec2(100.0, -100.0)) == 3);
  CHECK(grid.cell_of(Vec2(std::nan(""), 100.0)) == 8);

  CHECK(grid.neighbours(0) == std::vector<int>{1, 4, 5});
  CHECK(grid.neighbours(1) == std::vector<int>{0, 2, 4, 5, 6});
  CHECK(grid.neighbours(5) == std::vector<int>{0, 1, 2, 4, 6, 8, 9, 10});
  CHECK(grid.neighbours(11) == std::vector<int>{6, 7, 10});
  CHECK(unit_grid(1, 1).neighbours(0).empty());
  CHECK(unit_grid(1, 3).neighbours(1) == std::vector<int>{0, 2});
}

TEST_CASE("global_cell_loads sums the contributions of all ranks", "[parallel][decomposition]") {
  const int rank = comm_rank();
  const int size = comm_size();
  const auto grid = unit_grid(5, 3);
  // Rank r holds r + 1 entries in cells (7r + k) mod 15, and one in cell 0.
  auto cells_of_rank = [&grid](int r) {
    std::vector<std::int32_t> cells{0};
    for (int k = 0; k <= r; ++k) cells.push_back((7 * r + k) % grid.cells());
    return cells;
  };
  std::vector<std::int64_t> expected(static_cast<std::size_t>(grid.cells()), 0);
  for (int r = 0; r < size; ++r)
    for (const auto c : cells_of_rank(r)) ++expected[static_cast<std::size_t>(c)];

  const auto mine = cells_of_rank(rank);
  const auto loads = geospar::parallel::global_cell_loads(MPI_COMM_WORLD, grid, mine);
  CHECK(loads == expected);
  CHECK(loads[0] >= size);

  SECTION("a cell outside the grid on one rank is an error on every rank") {
    std::vector<std::int32_t> bad = mine;
    if (rank == size - 1) bad.push_back(grid.cells());
    CHECK_THROWS_AS(geospar::parallel::global_cell_loads(MPI_COMM_WORLD, grid, bad), std::invalid_argument);
  }
}

TEST_CASE("global_part_loads sums the entries of all ranks per owning part", "[parallel][decomposition]") {
  const int rank = comm_rank();
  const int size = comm_size();
  const auto grid = unit_grid(40, 40);
  const auto cell_loads = trench_loads(grid);
  std::vector<std::int32_t> local_cells;  // entry k of a cell lives on rank k mod size
  for (int c = 0; c < grid.cells(); ++c)
    for (std::int64_t k = 0; k < cell_loads[static_cast<std::size_t>(c)]; ++k)
      if (k % size == rank) local_cells.push_back(c);
  const auto partition = CellPartition::compute(MPI_COMM_WORLD, grid, cell_loads);

  // Independent check: the per-part sums of the cell loads through the owner table.
  std::vector<std::int64_t> expected(static_cast<std::size_t>(size), 0);
  for (int c = 0; c < grid.cells(); ++c)
    expected[static_cast<std::size_t>(partition.owner(c))] += cell_loads[static_cast<std::size_t>(c)];
  const auto part_loads = partition.global_part_loads(MPI_COMM_WORLD, local_cells);
  CHECK(part_loads == expected);
  CHECK(geospar::parallel::load_imbalance(part_loads) == partition.imbalance(cell_loads));

  SECTION("a cell outside the grid on one rank is an error on every rank") {
    std::vector<std::int32_t> bad = local_cells;
    if (rank == size - 1) bad.push_back(-1);
    CHECK_THROWS_AS(partition.global_part_loads(MPI_COMM_WORLD, bad), std::invalid_argument);
  }
}

TEST_CASE("load_imbalance is the largest part over the mean part", "[parallel][decomposition]") {
  CHECK(geospar::parallel::load_imbalance(std::vector<std::int64_t>{3, 1}) == 1.5);
  CHECK(geospar::parallel::load_imbalance(std::vector<std::int64_t>{2, 2, 2}) == 1.0);
  CHECK(geospar::parallel::load_imbalance(std::vector<std::int64_t>{0, 0}) == 1.0);
}

TEST_CASE("METIS balances a trench-like load over the ranks", "[parallel][decomposition]") {
  const int rank = comm_rank();
  const int size = comm_size();
  const auto grid = unit_grid(40, 40);
  const auto expected_loads = trench_loads(grid);

  // The loads come from entries spread over all ranks: entry k of a cell lives on rank k mod size.
  std::vector<std::int32_t> local_cells;
  for (int c = 0; c < grid.cells(); ++c)
    for (std::int64_t k = 0; k < expected_loads[static_cast<std::size_t>(c)]; ++k)
      if (k % size == rank) local_cells.push_back(c);
  const auto loads = geospar::parallel::global_cell_loads(MPI_COMM_WORLD, grid, local_cells);
  REQUIRE(loads == expected_loads);

  const auto partition = CellPartition::compute(MPI_COMM_WORLD, grid, loads);
  REQUIRE(partition.parts() == size);
  REQUIRE(partition.owners().size() == static_cast<std::size_t>(grid.cells()));
  SECTION("the summed load per rank is within 10% of the mean, and every rank owns loaded cells") {
    const double imbalance = partition.imbalance(loads);
    if (rank == 0) std::printf("trench 40x40 on %d ranks: imbalance %.4f\n", size, imbalance);
    if (size == 1)
      CHECK(imbalance == 1.0);
    else
      CHECK(imbalance <= 1.1);

    std::vector<int> loaded_cells(static_cast<std::size_t>(size), 0);
    for (int c = 0; c < grid.cells(); ++c) {
      const int owner = partition.owner(c);
      REQUIRE(owner >= 0);
      REQUIRE(owner < size);
      if (loads[static_cast<std::size_t>(c)] > 0) ++loaded_cells[static_cast<std::size_t>(owner)];
    }
    for (int r = 0; r < size; ++r) {
      INFO("rank " << r);
      CHECK(loaded_cells[static_cast<std::size_t>(r)] > 0);
    }
  }

  SECTION("every rank holds the same owners, and a second call gives them again") {
    CHECK(owners_agree(partition.owners()));
    const auto again = CellPartition::compute(MPI_COMM_WORLD, grid, loads);
    CHECK(
        std::equal(again.owners().begin(), again.owners().end(), partition.owners().begin(), partition.owners().end()));
  }

  SECTION("neighbour ranks are symmetric and match a brute-force search") {
    check_neighbour_ranks(partition);
    if (size == 1) CHECK(partition.neighbour_ranks(0).empty());
    if (size == 2) {
      CHECK(partition.neighbour_ranks(0) == std::vector<int>{1});
      CHECK(partition.neighbour_ranks(1) == std::vector<int>{0});
    }
  }

  SECTION("bad loads are refused on every rank") {
    std::vector<std::int64_t> short_loads(loads.begin(), loads.end() - 1);
    CHECK_THROWS_AS(CellPartition::compute(MPI_COMM_WORLD, grid, short_loads), std::invalid_argument);
    std::vector<std::int64_t> negative = loads;
    negative[7] = -1;
    CHECK_THROWS_AS(CellPartition::compute(MPI_COMM_WORLD, grid, negative), std::invalid_argument);
  }
}

TEST_CASE("tiny grids, down to fewer cells than ranks, give every cell an owner", "[parallel][decomposition]") {
  const int size = comm_size();
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{1, 1}, {2, 1}, {1, 3}, {2, 2}, {3, 2}, {5, 1}}) {
    const auto grid = unit_grid(nx, ny);
    INFO(nx << " x " << ny << " cells on " << size << " ranks");
    std::vector<std::int64_t> loads(static_cast<std::size_t>(grid.cells()));
    for (std::size_t c = 0; c < loads.size(); ++c) loads[c] = static_cast<std::int64_t>(c % 3);
    const auto partition = CellPartition::compute(MPI_COMM_WORLD, grid, loads);
    for (const int owner : partition.owners()) {
      CHECK(owner >= 0);
      CHECK(owner < size);
    }
    CHECK(owners_agree(partition.owners()));
    check_neighbour_ranks(partition);
    if (grid.cells() < size) {
      // Fallback split: one cell per rank, in row-major order; the last ranks own none.
      for (int c = 0; c < grid.cells(); ++c) CHECK(partition.owner(c) == c);
    } else {
      std::vector<int> owned(static_cast<std::size_t>(size), 0);
      for (const int owner : partition.owners())
        if (owner >= 0 && owner < size) ++owned[static_cast<std::size_t>(owner)];
      CHECK(std::count(owned.begin(), owned.end(), 0) == 0);
    }
  }
}

TEST_CASE("split_row_major cuts the row-major order into runs of equal weight", "[parallel][decomposition]") {
  using geospar::parallel::split_row_major;
  using W = std::vector<std::int64_t>;
  CHECK(split_row_major(W{5, 5, 5, 5}, 2) == std::vector<int>{0, 0, 1, 1});
  CHECK(split_row_major(W{1, 1, 1, 100}, 2) == std::vector<int>{0, 0, 0, 1});
  CHECK(split_row_major(W{100, 1, 1, 1}, 2) == std::vector<int>{0, 1, 1, 1});
  CHECK(split_row_major(W{0, 0, 0, 0}, 2) == std::vector<int>{0, 0, 1, 1});
  CHECK(split_row_major(W{7, 0, 3}, 5) == std::vector<int>{0, 1, 2});
  CHECK(split_row_major(W{1, 2, 3, 4}, 4) == std::vector<int>{0, 1, 2, 3});
  CHECK(split_row_major(W{100, 0, 0, 0, 0}, 3) == std::vector<int>{0, 1, 2, 2, 2});
  CHECK_THROWS_AS(split_row_major(W{1, -1}, 2), std::invalid_argument);
  CHECK_THROWS_AS(split_row_major(W{1, 1}, 0), std::invalid_argument);

  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int parts = 1 + static_cast<int>(rng() % 6);
    const std::size_t n = static_cast<std::size_t>(parts) + rng() % 30;
    W weights(n);
    for (auto& w : weights) w = static_cast<std::int64_t>(rng() % 50);
    const auto owners = split_row_major(weights, parts);
    REQUIRE(owners.size() == n);
    CHECK(owners.front() == 0);
    CHECK(owners.back() == parts - 1);
    for (std::size_t i = 1; i < n; ++i) {
      CHECK(owners[i] >= owners[i - 1]);
      CHECK(owners[i] <= owners[i - 1] + 1);
    }
  }
}

TEST_CASE("a partition from known owners checks them and measures its imbalance", "[parallel][decomposition]") {
  const auto grid = unit_grid(7, 5);
  std::vector<int> owners(static_cast<std::size_t>(grid.cells()));
  for (int c = 0; c < grid.cells(); ++c)
    owners[static_cast<std::size_t>(c)] = (grid.ix(c) / 3 + 2 * (grid.iy(c) / 2)) % 5;
  const CellPartition partition(grid, owners, 5);
  check_neighbour_ranks(partition);

  const CellPartition halves(unit_grid(2, 1), {0, 1}, 2);
  CHECK(halves.imbalance(std::vector<std::int64_t>{3, 1}) == 1.5);
  CHECK(halves.imbalance(std::vector<std::int64_t>{0, 0}) == 1.0);
  CHECK(halves.neighbour_ranks(0) == std::vector<int>{1});
  CHECK_THROWS_AS(halves.imbalance(std::vector<std::int64_t>{1}), std::invalid_argument);
  CHECK_THROWS_AS(halves.neighbour_ranks(2), std::invalid_argument);
  CHECK_THROWS_AS(CellPartition(unit_grid(2, 1), {0, 2}, 2), std::invalid_argument);
  CHECK_THROWS_AS(CellPartition(unit_grid(2, 1), {0}, 2), std::invalid_argument);
}
