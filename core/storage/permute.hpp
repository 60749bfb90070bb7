// Applies a permutation to one field array through a reusable byte buffer; the gather
// runs on the OpenMP team from min_parallel_items() entries.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "core/storage/threading.hpp"

namespace geospar::core {

// field_new[k] = field_old[order[k]]. `scratch` grows once and is reused.
template <class T>
void permute_field(std::vector<T>& field, std::span<const std::int32_t> order, std::vector<char>& scratch) {
  const std::size_t bytes = field.size() * sizeof(T);
  if (bytes == 0) return;  // memcpy from a null data() is undefined even for 0 bytes
  if (scratch.size() < bytes) scratch.resize(bytes);
  T* tmp = reinterpret_cast<T*>(scratch.data());
  const auto n = static_cast<std::ptrdiff_t>(order.size());
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::ptrdiff_t k = 0; k < n; ++k) tmp[k] = field[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
  std::memcpy(static_cast<void*>(field.data()), tmp, bytes);
}

}  // namespace geospar::core
