// Structure-of-arrays storage of discs: the contact geometry of bodies.
// Discs of one body are contiguous; a disc's world position and velocity are derived
// from its body's every step (rigid_layout.hpp), so a contact kernel reads disc arrays only.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/storage/vec2.hpp"

namespace geospar::core {

struct DiscStore {
  std::vector<std::int64_t> gid;       // global id, never changes
  std::vector<std::int32_t> body;      // index of the owning body
  std::vector<Vec2> offset;            // centre relative to the body centroid at θ = 0, m
  std::vector<double> radius;          // m
  std::vector<std::int32_t> material;  // row of the contact table
  std::vector<Vec2> x;                 // world position of the centre, m (derived)
  std::vector<Vec2> v;                 // velocity of the centre, v_body + ω×(x − x_body), m/s (derived)
  std::vector<double> omega;           // angular velocity, the body's, rad/s (derived)

  std::size_t size() const { return gid.size(); }
  void resize(std::size_t n);
  void reserve(std::size_t n);
  void permute(std::span<const std::int32_t> order, std::vector<char>& scratch);
};

}  // namespace geospar::core
