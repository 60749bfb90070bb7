// PairKeyIndex: every indexed key is found at its position, absent keys are not, a
// repeated key keeps its first position, colliding keys probe past each other, and a
// build on the OpenMP team (this test runs on two threads) gives the serial index.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "core/storage/pair_key_index.hpp"
#include "core/storage/threading.hpp"

using geospar::core::PairKeyIndex;
using Keys = std::vector<std::pair<std::int64_t, std::int64_t>>;

namespace {

// An index over `keys`, with a lookup that reads them.
struct IndexedKeys {
  explicit IndexedKeys(Keys k) : keys(std::move(k)) {
    index.build(keys.size(), [this](std::size_t i) { return keys[i]; });
  }
  std::int32_t find(std::int64_t first, std::int64_t second) const {
    return index.find(first, second, [this](std::size_t i) { return keys[i]; });
  }
  Keys keys;
  PairKeyIndex index;
};

}  // namespace

TEST_CASE("PairKeyIndex finds what was indexed and nothing else") {
  Keys keys;
  for (std::int64_t a = 0; a < 300; ++a)
    for (const std::int64_t b : {a + 1, a + 7, -1 - a}) keys.emplace_back(a, b);  // wall keys are negative
  const IndexedKeys indexed(keys);
  for (std::size_t k = 0; k < keys.size(); ++k) CHECK(indexed.find(keys[k].first, keys[k].second) == std::int32_t(k));
  CHECK(indexed.find(0, 2) == PairKeyIndex::absent);
  CHECK(indexed.find(1, 0) == PairKeyIndex::absent);  // the order of the two halves matters
  CHECK(indexed.find(300, 301) == PairKeyIndex::absent);
}

TEST_CASE("PairKeyIndex keeps the first position of a repeated key") {
  const IndexedKeys indexed({{5, 9}, {2, 3}, {5, 9}, {2, 3}, {4, 4}});
  CHECK(indexed.find(5, 9) == 0);
  CHECK(indexed.find(2, 3) == 1);
  CHECK(indexed.find(4, 4) == 4);
}

TEST_CASE("PairKeyIndex: an empty index finds nothing, a rebuilt one forgets the old keys") {
  CHECK(PairKeyIndex().find(1, 2, [](std::size_t) {
    return std::pair<std::int64_t, std::int64_t>{1, 2};
  }) == PairKeyIndex::absent);
  Keys keys = {{1, 2}};
  PairKeyIndex index;
  auto key_of = [&](std::size_t k) { return keys[k]; };
  index.build(keys.size(), key_of);
  CHECK(index.find(1, 2, key_of) == 0);
  keys = {{3, 4}};
  index.build(keys.size(), key_of);
  CHECK(index.find(1, 2, key_of) == PairKeyIndex::absent);
  CHECK(index.find(3, 4, key_of) == 0);
  keys.clear();
  index.build(keys.size(), key_of);
  CHECK(index.find(3, 4, key_of) == PairKeyIndex::absent);
}

TEST_CASE("PairKeyIndex built by threads that race for slots keeps the first position of each key") {
  // 6 000 keys, each at three shuffled positions, in a table where they collide often.
  Keys keys;
  for (std::int64_t a = 0; a < 2000; ++a)
    for (int copy = 0; copy < 3; ++copy) keys.emplace_back(a, a % 7 == 0 ? -1 - a : a + 1);
  std::shuffle(keys.begin(), keys.end(), std::mt19937_64(11));
  std::map<std::pair<std::int64_t, std::int64_t>, std::int32_t> first;
  for (std::size_t k = keys.size(); k-- > 0;) first[keys[k]] = static_cast<std::int32_t>(k);

  const geospar::core::ScopedMinParallelItems threaded(1);
  for (int round = 0; round < 20; ++round) {  // races differ from round to round
    const IndexedKeys indexed(keys);
    for (const auto& [key, position] : first) REQUIRE(indexed.find(key.first, key.second) == position);
    REQUIRE(indexed.find(2000, 2001) == PairKeyIndex::absent);
  }
}
