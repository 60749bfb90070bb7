// An index from a key of two integers (a contact's gid pair) to a position in a
// caller's array: open addressing with linear probing over a power-of-two table at
// most half full, whose slots hold positions only (4 bytes; the keys stay in the
// caller's array, read through key_of). Building it is O(n), a lookup O(1) expected;
// lookups are read-only and may run on many threads at once. The build runs on the
// OpenMP team from min_parallel_items() keys: each slot is claimed by compare-and-swap,
// and of a repeated key the lowest position wins, so the index does not depend on the
// thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/storage/threading.hpp"

namespace geospar::core {

class PairKeyIndex {
 public:
  static constexpr std::int32_t absent = -1;

  // Indexes positions [0, count) of the array whose keys key_of(k) returns (as a
  // std::pair-like {first, second}). A key seen again keeps its first position.
  template <class KeyOf>
  void build(std::size_t count, KeyOf key_of) {
    std::size_t capacity = 16;
    while (capacity < 2 * count) capacity *= 2;
    mask_ = capacity - 1;
    slots_.assign(capacity, absent);
    const auto n = static_cast<std::ptrdiff_t>(count);
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
    for (std::ptrdiff_t k = 0; k < n; ++k) insert(static_cast<std::int32_t>(k), key_of);
  }

  // Loads the cache line that find(first, second) will probe first; a loop of lookups
  // calls it some iterations ahead.
  void prefetch(std::int64_t first, std::int64_t second) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[hash(first, second) & mask_]);
  }

  // The position indexed under {first, second}, or `absent`; key_of as in build().
  template <class KeyOf>
  std::int32_t find(std::int64_t first, std::int64_t second, KeyOf key_of) const {
    if (slots_.empty()) return absent;
    for (std::size_t s = hash(first, second) & mask_;; s = (s + 1) & mask_) {
      const std::int32_t k = slots_[s];
      if (k == absent) return absent;
      const auto [f, g] = key_of(static_cast<std::size_t>(k));
      if (f == first && g == second) return k;
    }
  }

 private:
  // Claims the first slot that is free or holds the same key at a higher position.
  // A slot only ever changes from absent to a position, or to a lower position of its
  // key, so a thread that loses a race re-reads the slot and decides again.
  template <class KeyOf>
  void insert(std::int32_t k, KeyOf key_of) {
    const auto [first, second] = key_of(static_cast<std::size_t>(k));
    for (std::size_t s = hash(first, second) & mask_;; s = (s + 1) & mask_) {
      std::atomic_ref<std::int32_t> slot(slots_[s]);
      std::int32_t held = slot.load(std::memory_order_relaxed);
      for (;;) {
        if (held != absent) {
          const auto [f, g] = key_of(static_cast<std::size_t>(held));
          if (f != first || g != second) break;  // another key: probe on
          if (held <= k) return;                 // a lower position of this key stays
        }
        if (slot.compare_exchange_weak(held, k, std::memory_order_relaxed)) return;
      }
    }
  }

  // Multiplicative mixing of both halves, folded so that the low bits depend on all of them.
  static std::size_t hash(std::int64_t first, std::int64_t second) {
    const std::uint64_t h = static_cast<std::uint64_t>(first) * 0x9E3779B97F4A7C15ULL ^
                            static_cast<std::uint64_t>(second) * 0xC2B2AE3D27D4EB4FULL;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }

  std::vector<std::int32_t> slots_;  // a position, or absent
  std::size_t mask_ = 0;
};

}  // namespace geospar::core
