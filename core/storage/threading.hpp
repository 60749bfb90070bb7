// When a loop is worth OpenMP threads: below min_parallel_items() items the fork/join
// (a microsecond or two while the team spins between loops, OpenMP's default) costs
// more than the work; on a loaded machine a sleeping thread costs far more.
// The threshold is a run-time value so that tests can send small systems through the
// threaded branch of every loop (ScopedMinParallelItems); runs keep the default.
#pragma once

#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace geospar::core {

inline constexpr std::ptrdiff_t default_min_parallel_items = 512;

namespace detail {
inline std::ptrdiff_t min_parallel_items_value = default_min_parallel_items;
}  // namespace detail

// Items from which a threaded loop runs on the OpenMP team (each loop writes disjoint
// entries, so the result does not depend on it, bit for bit).
inline std::ptrdiff_t min_parallel_items() { return detail::min_parallel_items_value; }

// The threads a parallel region would have (1 without OpenMP).
inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// Sets the threshold for the rest of the run (at start-up, outside parallel regions;
// the executable takes it from GEOSPAR_MIN_PARALLEL_ITEMS, which the invariance test sets
// to 1 so that small decks run every loop threaded).
inline void set_min_parallel_items(std::ptrdiff_t items) { detail::min_parallel_items_value = items; }

// Sets the threshold for its lifetime, then restores the previous one. Not thread-safe:
// construct and destroy it outside parallel regions (tests).
class ScopedMinParallelItems {
 public:
  explicit ScopedMinParallelItems(std::ptrdiff_t items) : previous_(detail::min_parallel_items_value) {
    detail::min_parallel_items_value = items;
  }
  ~ScopedMinParallelItems() { detail::min_parallel_items_value = previous_; }
  ScopedMinParallelItems(const ScopedMinParallelItems&) = delete;
  ScopedMinParallelItems& operator=(const ScopedMinParallelItems&) = delete;

 private:
  std::ptrdiff_t previous_;
};

}  // namespace geospar::core
