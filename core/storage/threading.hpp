// When a loop is worth OpenMP threads: below this many items the fork/join costs
// more than the work (and on a loaded machine a sleeping thread costs far more).
#pragma once

#include <cstddef>

namespace geospar::core {

inline constexpr std::ptrdiff_t min_parallel_items = 2048;

}  // namespace geospar::core
