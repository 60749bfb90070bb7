// PairKeyIndex: every indexed key is found at its position, absent keys are not, a
// repeated key keeps its first position, and colliding keys probe past each other.
#include <catch2/catch.hpp>

#include <cstdint>
#include <utility>
#include <vector>

#include "core/storage/pair_key_index.hpp"

using geospar::core::PairKeyIndex;

TEST_CASE("PairKeyIndex finds what was indexed and nothing else") {
  std::vector<std::pair<std::int64_t, std::int64_t>> keys;
  for (std::int64_t a = 0; a < 300; ++a)
    for (const std::int64_t b : {a + 1, a + 7, -1 - a}) keys.emplace_back(a, b);  // wall keys are negative
  PairKeyIndex index;
  index.build(keys.size(), [&](std::size_t k) { return keys[k]; });
  for (std::size_t k = 0; k < keys.size(); ++k) CHECK(index.find(keys[k].first, keys[k].second) == std::int32_t(k));
  CHECK(index.find(0, 2) == PairKeyIndex::absent);
  CHECK(index.find(1, 0) == PairKeyIndex::absent);  // the order of the two halves matters
  CHECK(index.find(300, 301) == PairKeyIndex::absent);
}

TEST_CASE("PairKeyIndex keeps the first position of a repeated key") {
  const std::vector<std::pair<std::int64_t, std::int64_t>> keys = {{5, 9}, {2, 3}, {5, 9}, {2, 3}, {4, 4}};
  PairKeyIndex index;
  index.build(keys.size(), [&](std::size_t k) { return keys[k]; });
  CHECK(index.find(5, 9) == 0);
  CHECK(index.find(2, 3) == 1);
  CHECK(index.find(4, 4) == 4);
}

TEST_CASE("PairKeyIndex: an empty index finds nothing, a rebuilt one forgets the old keys") {
  PairKeyIndex index;
  CHECK(index.find(1, 2) == PairKeyIndex::absent);
  const std::vector<std::pair<std::int64_t, std::int64_t>> first = {{1, 2}}, second = {{3, 4}};
  index.build(first.size(), [&](std::size_t k) { return first[k]; });
  CHECK(index.find(1, 2) == 0);
  index.build(second.size(), [&](std::size_t k) { return second[k]; });
  CHECK(index.find(1, 2) == PairKeyIndex::absent);
  CHECK(index.find(3, 4) == 0);
  index.build(0, [&](std::size_t k) { return first[k]; });
  CHECK(index.find(3, 4) == PairKeyIndex::absent);
}
