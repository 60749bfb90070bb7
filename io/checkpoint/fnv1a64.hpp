// FNV-1a, 64 bits: h ← (h ⊕ byte)·(2⁴⁰ + 2⁸ + 0xb3) over the bytes, from the offset basis;
// a running hash goes on from the value it returned. A checksum and a short key, not a
// cryptographic hash.
#pragma once

#include <cstdint>
#include <string_view>

namespace geospar::io {

inline constexpr std::uint64_t fnv1a64_basis = 0xcbf29ce484222325ull;

inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = fnv1a64_basis) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace geospar::io
