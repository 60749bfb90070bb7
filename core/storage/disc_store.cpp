// Resizing and reordering of the disc arrays.
#include "core/storage/disc_store.hpp"

#include "core/storage/permute.hpp"

namespace geospar::core {

void DiscStore::resize(std::size_t n) {
  gid.resize(n);
  body.resize(n, 0);
  offset.resize(n, Vec2::Zero());
  radius.resize(n, 0.0);
  material.resize(n, 0);
  x.resize(n, Vec2::Zero());
  v.resize(n, Vec2::Zero());
  omega.resize(n, 0.0);
}

void DiscStore::reserve(std::size_t n) {
  gid.reserve(n);
  body.reserve(n);
  offset.reserve(n);
  radius.reserve(n);
  material.reserve(n);
  x.reserve(n);
  v.reserve(n);
  omega.reserve(n);
}

void DiscStore::permute(std::span<const std::int32_t> order, std::vector<char>& scratch) {
  permute_field(gid, order, scratch);
  permute_field(body, order, scratch);
  permute_field(offset, order, scratch);
  permute_field(radius, order, scratch);
  permute_field(material, order, scratch);
  permute_field(x, order, scratch);
  permute_field(v, order, scratch);
  permute_field(omega, order, scratch);
}

}  // namespace geospar::core
