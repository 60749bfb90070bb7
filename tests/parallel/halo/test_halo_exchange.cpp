// The verbs on a METIS decomposition: a body walked across the ranks is owned by
// exactly the owner of its cell and ghosted on exactly the ranks next to it; halo
// values tagged with the sending rank arrive forward. (Bodies have no reverse: a disc
// pair with an owned disc is computed on every rank holding it, halo_exchange.hpp.)
#include <set>

#include <catch2/catch.hpp>

#include "core/bodies/add_body.hpp"
#include "parallel/halo/halo_exchange.hpp"
#include "tests/mpi_world.hpp"

using namespace geospar;
using core::Vec2;

namespace {

core::SystemState make_system() {
  core::SystemState s;
  const int m = s.table.add_material("grain", 1000.0);
  s.table.set_pair(m, m, core::ContactParams{1e5, 5e4, 0.5, 0.0, 0.0});
  s.params.skin = 0.005;
  s.params.dt = 1e-5;
  return s;
}

void add_disc(core::SystemState& s, std::int64_t gid, const Vec2& x) {
  const core::DiscSpec spec{gid, x, 0.01, 0};
  core::add_body(s.bodies, s.discs, gid, std::span(&spec, 1), s.table);
}

// Ranks other than the owner that hold a cell 8-adjacent to (or equal to) cell `c`.
std::set<int> ghost_ranks(const parallel::DecompositionGrid& grid, const parallel::CellPartition& part, int c) {
  std::set<int> ranks;
  const int cx = c % grid.nx;
  const int cy = c / grid.nx;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = cx + dx;
      const int y = cy + dy;
      if (x >= 0 && y >= 0 && x < grid.nx && y < grid.ny) ranks.insert(part.owner(y * grid.nx + x));
    }
  ranks.erase(part.owner(c));
  return ranks;
}

struct Decomposition {
  parallel::DecompositionGrid grid;
  parallel::CellPartition partition;
};

Decomposition uniform_decomposition() {
  auto grid = parallel::make_decomposition_grid(Vec2(0.0, 0.0), Vec2(1.0, 1.0), 0.1);
  std::vector<std::int64_t> loads(static_cast<std::size_t>(grid.cells()), 4);
  auto partition = parallel::CellPartition::compute(MPI_COMM_WORLD, grid, loads);
  return {grid, partition};
}

}  // namespace

TEST_CASE("a body walked across the decomposition has exactly the expected copies", "[parallel][halo]") {
  const int rank = test::comm_rank();
  auto [grid, partition] = uniform_decomposition();
  parallel::HaloExchange halo(MPI_COMM_WORLD, grid, partition);
  core::SystemState s = make_system();
  add_disc(s, 7, Vec2(0.05, 0.05));
  s.owned_bodies = 1;
  halo.keep_owned(s);
  // A serpentine walk through every row of cells (so through every rank's cells),
  // then diagonally back: steps shorter than a cell.
  std::vector<Vec2> path;
  for (int row = 0; row < 10; ++row) {
    const double y = 0.05 + 0.1 * row;
    for (int i = 0; i <= 30; ++i) path.emplace_back(row % 2 == 0 ? 0.05 + 0.03 * i : 0.95 - 0.03 * i, y);
    path.emplace_back(path.back().x(), y + 0.05);
  }
  for (double t = 0.95; t >= 0.05; t -= 0.03) path.emplace_back(t, t);
  int visited_owners = 0;
  std::set<int> owners;
  for (const Vec2& p : path) {
    s.drop_ghosts();
    if (s.owned_bodies == 1) {  // the owner moves it
      s.bodies.x[0] = p;
      s.discs.x[0] = p;
    }
    s.remember_contacts();
    halo.migrate(s);
    s.sort_owned_bodies();
    halo.build_halo(s);
    const int cell = grid.cell_of(p);
    const int owner = partition.owner(cell);
    owners.insert(owner);
    const bool ghost_expected = ghost_ranks(grid, partition, cell).count(rank) > 0;
    REQUIRE(s.owned_bodies == (rank == owner ? 1u : 0u));
    REQUIRE(s.bodies.size() - s.owned_bodies == (ghost_expected ? 1u : 0u));
    if (s.bodies.size() == 1) {
      CHECK(s.bodies.gid[0] == 7);
      CHECK(s.bodies.x[0] == p);
      CHECK(s.discs.x[0] == p);
    }
    ++visited_owners;
  }
  CHECK(static_cast<int>(owners.size()) == test::comm_size());  // the walk crossed every rank
  CHECK(visited_owners == static_cast<int>(path.size()));
}

TEST_CASE("halo values tagged by rank arrive forward", "[parallel][halo]") {
  const int rank = test::comm_rank();
  auto [grid, partition] = uniform_decomposition();
  parallel::HaloExchange halo(MPI_COMM_WORLD, grid, partition);
  core::SystemState s = make_system();
  std::int64_t gid = 1;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) add_disc(s, gid++, Vec2(0.025 + 0.05 * i, 0.025 + 0.05 * j));
  s.owned_bodies = s.bodies.size();
  halo.keep_owned(s);
  for (std::size_t k = 0; k < s.owned_bodies; ++k)
    s.bodies.omega[k] = 1000.0 * rank + static_cast<double>(s.bodies.gid[k]);
  s.remember_contacts();
  s.sort_owned_bodies();
  halo.build_halo(s);

  // Ghost creation: exactly the bodies next to this rank's cells, with the owner's tag.
  std::size_t expected_ghosts = 0;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const int cell = grid.cell_of(Vec2(0.025 + 0.05 * i, 0.025 + 0.05 * j));
      if (ghost_ranks(grid, partition, cell).count(rank)) ++expected_ghosts;
    }
  REQUIRE(s.bodies.size() - s.owned_bodies == expected_ghosts);
  for (std::size_t k = s.owned_bodies; k < s.bodies.size(); ++k) {
    const int owner = halo.owner_of(s.bodies.x[k]);
    CHECK(owner != rank);
    CHECK(s.bodies.omega[k] == 1000.0 * owner + static_cast<double>(s.bodies.gid[k]));
  }

  // Forward: new owner values reach every ghost.
  for (std::size_t k = 0; k < s.owned_bodies; ++k) {
    s.bodies.v[k] = Vec2(rank + 0.5, static_cast<double>(s.bodies.gid[k]));
    s.bodies.omega[k] = -1.0 - rank;
  }
  halo.update_halo(s);
  for (std::size_t k = s.owned_bodies; k < s.bodies.size(); ++k) {
    const int owner = halo.owner_of(s.bodies.x[k]);
    CHECK(s.bodies.v[k] == Vec2(owner + 0.5, static_cast<double>(s.bodies.gid[k])));
    CHECK(s.bodies.omega[k] == -1.0 - owner);
  }
}
