// Bodies are stored in the row-major order of their cells (DESIGN §4, locality), and a
// store that is nearly in that order is left as it is: a list build moves every body
// when many sit far from their sorted place, and none when a few do.
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

constexpr int side = 40;  // a side × side lattice, two cells apart: one disc per cell

// The lattice's discs added in `order` (lattice index iy·side + ix, gid = index + 1),
// then the engine's first list build; returns the gids in storage order.
std::vector<std::int64_t> stored_after_build(const std::vector<int>& order) {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 4.0e5, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  for (const int index : order)
    test::add_disc(s, index + 1, Vec2(0.02 * (index % side), 0.02 * (index / side)), 0.004, m.grain);
  s.params.skin = 0.002;  // cells of 2·r + skin = 0.01 m
  s.params.dt = 1e-6;
  const core::Engine engine = core::serial_engine(std::move(s));
  return engine.state().bodies.gid;
}

std::vector<std::int64_t> gids_of(const std::vector<int>& order) {
  std::vector<std::int64_t> gids;
  for (const int index : order) gids.push_back(index + 1);
  return gids;
}

}  // namespace

TEST_CASE("a shuffled store is sorted by cell at the list build") {
  std::vector<int> order(side * side);
  std::iota(order.begin(), order.end(), 0);
  const std::vector<std::int64_t> sorted = gids_of(order);
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  CHECK(stored_after_build(order) == sorted);
}

TEST_CASE("a store nearly in cell order is not permuted") {
  std::vector<int> order(side * side);
  std::iota(order.begin(), order.end(), 0);
  // Ten neighbours swapped (one place off) and one body stored last instead of first:
  // 1 of 1 600 bodies far from its place, under the 1/64 that pays for a permutation.
  for (int k = 100; k < 1100; k += 100)
    std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(k + 1)]);
  std::rotate(order.begin(), order.begin() + 1, order.end());
  CHECK(stored_after_build(order) == gids_of(order));
}
