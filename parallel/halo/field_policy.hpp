// Which body and disc fields travel when (MESA-PD's sync modes), as one table that
// pack and unpack iterate:
//
//   field        migrate  ghost  forward  reverse
//   gid             x       x
//   x, theta        x       x       x
//   v, omega        x       x       x
//   mass, inertia   x       x
//   disc_count      x       x               (disc_begin, disc.body are rebuilt on unpack)
//   force, torque                             x   (ghost contributions summed into owners)
//   disc gid, offset, radius, material   x  x
//   disc x: never (derived from its body on unpack)
#pragma once

#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::parallel {

enum Sync : unsigned { on_migrate = 1u, on_ghost = 2u, on_forward = 4u, on_reverse = 8u };

template <class Store>
struct Field {
  const char* name;
  unsigned modes;        // Sync bits
  std::size_t bytes;     // per entry
  char* (*data)(Store&); // start of the field's array
};

namespace detail {
template <class Store, class T, std::vector<T> Store::*member>
char* data_of(Store& s) {
  return reinterpret_cast<char*>((s.*member).data());
}
}  // namespace detail

#define GEOSPAR_FIELD(Store, T, name, modes) \
  Field<Store> { #name, modes, sizeof(T), &detail::data_of<Store, T, &Store::name> }

inline constexpr unsigned all_copies = on_migrate | on_ghost;

inline const Field<core::BodyStore> body_fields[] = {
    GEOSPAR_FIELD(core::BodyStore, std::int64_t, gid, all_copies),
    GEOSPAR_FIELD(core::BodyStore, core::Vec2, x, all_copies | on_forward),
    GEOSPAR_FIELD(core::BodyStore, double, theta, all_copies | on_forward),
    GEOSPAR_FIELD(core::BodyStore, core::Vec2, v, all_copies | on_forward),
    GEOSPAR_FIELD(core::BodyStore, double, omega, all_copies | on_forward),
    GEOSPAR_FIELD(core::BodyStore, double, mass, all_copies),
    GEOSPAR_FIELD(core::BodyStore, double, inertia, all_copies),
    GEOSPAR_FIELD(core::BodyStore, std::int32_t, disc_count, all_copies),
    GEOSPAR_FIELD(core::BodyStore, core::Vec2, force, on_reverse),
    GEOSPAR_FIELD(core::BodyStore, double, torque, on_reverse),
};

inline const Field<core::DiscStore> disc_fields[] = {
    GEOSPAR_FIELD(core::DiscStore, std::int64_t, gid, all_copies),
    GEOSPAR_FIELD(core::DiscStore, core::Vec2, offset, all_copies),
    GEOSPAR_FIELD(core::DiscStore, double, radius, all_copies),
    GEOSPAR_FIELD(core::DiscStore, std::int32_t, material, all_copies),
};

#undef GEOSPAR_FIELD

// Bytes one entry takes in a message of this mode.
template <class Store, std::size_t N>
std::size_t entry_bytes(const Field<Store> (&fields)[N], Sync mode) {
  std::size_t bytes = 0;
  for (const auto& f : fields)
    if (f.modes & mode) bytes += f.bytes;
  return bytes;
}

// Appends entry `index` of `store` (fields of `mode`) to `buffer`.
template <class Store, std::size_t N>
void pack(const Field<Store> (&fields)[N], Sync mode, Store& store, std::size_t index, std::vector<char>& buffer) {
  for (const auto& f : fields) {
    if (!(f.modes & mode)) continue;
    const char* src = f.data(store) + index * f.bytes;
    buffer.insert(buffer.end(), src, src + f.bytes);
  }
}

// Reads one entry at `cursor` into entry `index` of `store` (already sized); returns the new cursor.
template <class Store, std::size_t N>
const char* unpack(const Field<Store> (&fields)[N], Sync mode, Store& store, std::size_t index, const char* cursor) {
  for (const auto& f : fields) {
    if (!(f.modes & mode)) continue;
    std::memcpy(f.data(store) + index * f.bytes, cursor, f.bytes);
    cursor += f.bytes;
  }
  return cursor;
}

}  // namespace geospar::parallel
