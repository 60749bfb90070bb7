// Resizing and reordering of the body arrays.
#include "core/storage/body_store.hpp"

#include "core/storage/permute.hpp"

namespace geospar::core {

void BodyStore::resize(std::size_t n) {
  gid.resize(n);
  x.resize(n, Vec2::Zero());
  theta.resize(n, 0.0);
  v.resize(n, Vec2::Zero());
  omega.resize(n, 0.0);
  mass.resize(n, 0.0);
  inertia.resize(n, 0.0);
  force.resize(n, Vec2::Zero());
  torque.resize(n, 0.0);
  disc_begin.resize(n, 0);
  disc_count.resize(n, 0);
}

void BodyStore::reserve(std::size_t n) {
  gid.reserve(n);
  x.reserve(n);
  theta.reserve(n);
  v.reserve(n);
  omega.reserve(n);
  mass.reserve(n);
  inertia.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  disc_begin.reserve(n);
  disc_count.reserve(n);
}

void BodyStore::permute(std::span<const std::int32_t> order, std::vector<char>& scratch) {
  permute_field(gid, order, scratch);
  permute_field(x, order, scratch);
  permute_field(theta, order, scratch);
  permute_field(v, order, scratch);
  permute_field(omega, order, scratch);
  permute_field(mass, order, scratch);
  permute_field(inertia, order, scratch);
  permute_field(force, order, scratch);
  permute_field(torque, order, scratch);
  permute_field(disc_begin, order, scratch);
  permute_field(disc_count, order, scratch);
}

}  // namespace geospar::core
