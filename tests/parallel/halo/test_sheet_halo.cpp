// The sheet ghosts on a METIS decomposition (sheet_halo.hpp): a chain laid across
// the domain's diagonal (so across every rank) has one owner, which holds it whole; every other rank holds exactly the
// elements whose reach box meets one of its cells, with their neighbours; reverse
// adds each rank's contact sums of a node into its owner's, forward copies the
// owner's nodes onto every ghost.
#include <algorithm>
#include <cmath>
#include <set>

#include <catch2/catch.hpp>

#include "core/system/system_state.hpp"
#include "parallel/halo/sheet_halo.hpp"
#include "tests/mpi_world.hpp"

using namespace geospar;
using core::Vec2;

namespace {

constexpr double margin = 0.03;     // m
constexpr std::int64_t nodes = 41;  // gids 100–140 on the diagonal from (0.02, 0.02) to (0.98, 0.98)

core::SheetStore crossing_chain() {
  core::SheetStore s;
  core::SheetSpec spec;
  spec.name = "crossing";
  spec.stiffness = 1e5;
  spec.areal_mass = 1.0;
  spec.thickness = 0.004;
  spec.element_length = 0.034;  // 40 elements
  core::add_sheet(s, {Vec2(0.02, 0.02), Vec2(0.98, 0.98)}, spec, 0, 100);
  REQUIRE(s.nodes() == static_cast<std::size_t>(nodes));
  return s;
}

parallel::CellPartition uniform_partition() {
  auto grid = parallel::make_decomposition_grid(Vec2(0.0, 0.0), Vec2(1.0, 1.0), 0.1);
  std::vector<std::int64_t> loads(static_cast<std::size_t>(grid.cells()), 4);
  return parallel::CellPartition::compute(MPI_COMM_WORLD, grid, loads);
}

// The node gids rank `r` should hold of the whole chain `whole` as a ghost.
std::set<std::int64_t> expected_ghosts(const core::SheetStore& whole, const parallel::CellPartition& part, int r) {
  const parallel::DecompositionGrid& grid = part.grid();
  const double box = margin + whole.chains[0].half_thickness;
  std::set<std::int64_t> held;
  for (std::size_t e = 0; e < whole.elements(); ++e) {
    const Vec2 a = whole.x[e], b = whole.x[e + 1];
    bool meets = false;
    for (int c = 0; c < grid.cells() && !meets; ++c) {
      if (part.owner(c) != r) continue;
      const Vec2 lo = grid.origin + grid.side * Vec2(grid.ix(c), grid.iy(c));
      const Vec2 hi = lo + Vec2(grid.side, grid.side);
      meets = std::min(a.x(), b.x()) - box < hi.x() && std::max(a.x(), b.x()) + box >= lo.x() &&
              std::min(a.y(), b.y()) - box < hi.y() && std::max(a.y(), b.y()) + box >= lo.y();
    }
    if (!meets) continue;
    for (std::int64_t k = -1; k <= 2; ++k) {  // the element's nodes and its neighbours'
      const std::int64_t gid = 100 + static_cast<std::int64_t>(e) + k;
      if (gid >= 100 && gid < 100 + nodes) held.insert(gid);
    }
  }
  return held;
}

}  // namespace

TEST_CASE("a chain across the ranks has one owner and ghost pieces where its reach meets their cells",
          "[parallel][sheets]") {
  const core::SheetStore whole = crossing_chain();
  const parallel::CellPartition part = uniform_partition();
  core::SheetStore s = whole;
  parallel::SheetHalo halo(MPI_COMM_WORLD);
  halo.assign_owners(s, part);
  halo.build(s, part, margin);
  const int rank = test::comm_rank();
  const int owner = halo.owner(0);
  CHECK(owner == part.owner(part.grid().cell_of(whole.x[20])));  // the middle node's cell
  int owners = s.chains[0].owned ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &owners, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  CHECK(owners == 1);
  std::set<std::int64_t> held(s.node_gid.begin(), s.node_gid.end());
  if (rank == owner) {
    CHECK(held.size() == static_cast<std::size_t>(nodes));
    CHECK(halo.ghost_nodes() == 0);
  } else {
    CHECK(held == expected_ghosts(whole, part, rank));
    CHECK(halo.ghost_nodes() == held.size());
  }
  std::int64_t ghosts = static_cast<std::int64_t>(halo.ghost_nodes());
  MPI_Allreduce(MPI_IN_PLACE, &ghosts, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  if (test::comm_size() > 1) CHECK(ghosts > 0);  // the chain crosses rank boundaries
}

TEST_CASE("reverse sums every rank's share into the owner, forward copies the owner's nodes", "[parallel][sheets]") {
  const parallel::CellPartition part = uniform_partition();
  core::SheetStore s = crossing_chain();
  parallel::SheetHalo halo(MPI_COMM_WORLD);
  halo.assign_owners(s, part);
  halo.build(s, part, margin);
  const int rank = test::comm_rank();
  // Every rank adds rank + 1 (and, to the stiffness sum, a tiny 2^-60·(rank + 1)) to each node it holds.
  constexpr std::size_t per_node = core::SystemState::node_sum_count;
  std::vector<core::ExactSum> sums(per_node * s.nodes());
  std::vector<double> expected(static_cast<std::size_t>(nodes), 0.0);  // Σ (r + 1) over ranks holding the gid
  for (std::size_t q = 0; q < s.nodes(); ++q) {
    sums[per_node * q].add(rank + 1.0);
    sums[per_node * q + 2].add(std::ldexp(rank + 1.0, -60));
    expected[static_cast<std::size_t>(s.node_gid[q] - 100)] = rank + 1.0;
  }
  MPI_Allreduce(MPI_IN_PLACE, expected.data(), static_cast<int>(nodes), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  halo.reverse(sums);
  if (s.chains[0].owned)
    for (std::size_t q = 0; q < s.nodes(); ++q) {
      const double want = expected[static_cast<std::size_t>(s.node_gid[q] - 100)];
      CHECK(sums[per_node * q].value() == want);
      CHECK(sums[per_node * q + 2].value() == std::ldexp(want, -60));
    }
  // The owner moves its nodes; every ghost sees the same bits.
  if (s.chains[0].owned)
    for (std::size_t q = 0; q < s.nodes(); ++q) {
      s.x[q] += Vec2(1e-3 / 3.0, 0.1 * static_cast<double>(s.node_gid[q]));
      s.v[q] = Vec2(0.7, -static_cast<double>(q));
    }
  halo.forward(s);
  std::vector<double> owner_x(2 * static_cast<std::size_t>(nodes), -1e300);
  if (s.chains[0].owned)
    for (std::size_t q = 0; q < s.nodes(); ++q) {
      owner_x[2 * static_cast<std::size_t>(s.node_gid[q] - 100)] = s.x[q].x();
      owner_x[2 * static_cast<std::size_t>(s.node_gid[q] - 100) + 1] = s.v[q].y();
    }
  MPI_Allreduce(MPI_IN_PLACE, owner_x.data(), static_cast<int>(owner_x.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  for (std::size_t q = 0; q < s.nodes(); ++q) {
    CHECK(s.x[q].x() == owner_x[2 * static_cast<std::size_t>(s.node_gid[q] - 100)]);
    CHECK(s.v[q].y() == owner_x[2 * static_cast<std::size_t>(s.node_gid[q] - 100) + 1]);
  }
}
