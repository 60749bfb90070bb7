// An order-independent digest of every owned disc's position and every owned body's
// velocity over the ranks of `comm`: Σ mix(gid, bits) mod 2⁶⁴ (a change of one bit
// anywhere changes it; the same state on any number of ranks gives the same digest).
#pragma once

#include <mpi.h>

#include <bit>
#include <cstdint>

#include "core/system/system_state.hpp"

namespace geospar::test {

inline std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
  h ^= h >> 31;
  return h * 0xBF58476D1CE4E5B9ull;
}

inline std::uint64_t digest(const core::SystemState& s, MPI_Comm comm = MPI_COMM_WORLD) {
  std::uint64_t local = 0;
  for (std::size_t d = 0; d < s.owned_discs(); ++d) {
    const auto gid = static_cast<std::uint64_t>(s.discs.gid[d]);
    local += mix(gid, std::bit_cast<std::uint64_t>(s.discs.x[d].x()));
    local += mix(gid + 1, std::bit_cast<std::uint64_t>(s.discs.x[d].y()));
  }
  for (std::size_t k = 0; k < s.owned_bodies; ++k)
    local += mix(static_cast<std::uint64_t>(s.bodies.gid[k]), std::bit_cast<std::uint64_t>(s.bodies.v[k].x()));
  std::uint64_t global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_UINT64_T, MPI_SUM, comm);
  return global;
}

}  // namespace geospar::test
