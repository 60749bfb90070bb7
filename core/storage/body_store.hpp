// Structure-of-arrays storage of rigid bodies (one array per field), owned
// entries first and ghosts after. A body owns a contiguous range of discs.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/storage/vec2.hpp"

namespace geospar::core {

struct BodyStore {
  std::vector<std::int64_t> gid;         // global id, never changes
  std::vector<Vec2> x;                   // centroid, m
  std::vector<double> theta;             // rotation from the reference configuration, rad
  std::vector<Vec2> v;                   // velocity at t − dt/2, m/s
  std::vector<double> omega;             // angular velocity at t − dt/2, rad/s
  std::vector<double> mass;              // kg per metre depth
  std::vector<double> inertia;           // kg·m²/m about the centroid
  std::vector<Vec2> force;               // summed this step, N/m
  std::vector<double> torque;            // summed this step, N·m/m
  std::vector<std::int32_t> disc_begin;  // first disc index
  std::vector<std::int32_t> disc_count;  // number of discs

  std::size_t size() const { return gid.size(); }
  void resize(std::size_t n);
  void reserve(std::size_t n);

  // Reorders every field so that new entry k is old entry order[k].
  // `scratch` avoids allocation on repeated calls.
  void permute(std::span<const std::int32_t> order, std::vector<char>& scratch);
};

}  // namespace geospar::core
