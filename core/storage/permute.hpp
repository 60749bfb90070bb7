// Applies a permutation to one field array through a reusable byte buffer.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace geospar::core {

// field_new[k] = field_old[order[k]]. `scratch` grows once and is reused.
template <class T>
void permute_field(std::vector<T>& field, std::span<const std::int32_t> order, std::vector<char>& scratch) {
  const std::size_t bytes = field.size() * sizeof(T);
  if (bytes == 0) return;  // memcpy from a null data() is undefined even for 0 bytes
  if (scratch.size() < bytes) scratch.resize(bytes);
  T* tmp = reinterpret_cast<T*>(scratch.data());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = field[static_cast<std::size_t>(order[k])];
  std::memcpy(static_cast<void*>(field.data()), tmp, bytes);
}

}  // namespace geospar::core
