// What travels between ranks, and when (MESA-PD's sync modes), as tables that pack
// and unpack iterate. Bodies and discs (structure of arrays):
//
//   field        migrate  ghost  forward
//   gid             x       x
//   x, theta        x       x       x
//   v, omega        x       x       x
//   mass, inertia   x       x
//   disc_count      x       x               (disc_begin, disc.body are rebuilt on unpack)
//   disc gid, offset, radius, material   x  x
//   force, torque, disc x, v, omega: never (forces are computed where the body is
//                  owned; a disc's position and velocity are derived from its body on unpack)
//
// Records that travel whole (record_fields below):
//   disc contact history  migrate, with the disc whose row holds it: key, shear, bond
//   disc–sheet history    migrate, with its disc: key, shear, bond, side, touching
//   ghost sheet node      sheet ghost build (sheet_halo.hpp): gid, chain, x, v, mass,
//                         rest length of the element after it
// Sheet nodes every step (sheet_halo.hpp): forward x and v of the owned nodes to their
// ghosts; reverse the ghosts' exact contact sums (fx, fy, Σξ·kn) into their owners.
#pragma once

#include <cstddef>
#include <cstring>
#include <span>
#include <utility>
#include <vector>

#include "core/grid/contact_pairs.hpp"
#include "core/sheets/sheet_pairs.hpp"
#include "core/sheets/sheet_store.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::parallel {

enum Sync : unsigned { on_migrate = 1u, on_ghost = 2u, on_forward = 4u };

template <class Store>
struct Field {
  const char* name;
  unsigned modes;         // Sync bits
  std::size_t bytes;      // per entry
  char* (*data)(Store&);  // start of the field's array
};

namespace detail {
template <class Store, class T, std::vector<T> Store::*member>
char* data_of(Store& s) {
  return reinterpret_cast<char*>((s.*member).data());
}
}  // namespace detail

#define GEOSPAR_FIELD(Store, T, name, modes) \
  Field<Store> { #name, modes, sizeof(T), &detail::data_of < Store, T, &Store::name> }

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

// A field of a record (a struct that travels whole), reached by a path of members.
template <class Record>
struct RecordField {
  const char* name;
  std::size_t bytes;
  char* (*data)(Record&);
};

#define GEOSPAR_RECORD_FIELD(Record, path)                                                                    \
  RecordField<Record> {                                                                                       \
#path, sizeof(std::declval <Record&>().path), [](Record & r) { return reinterpret_cast<char*>(&r.path); } \
  }

inline const RecordField<core::KeyedHistory> history_fields[] = {
    GEOSPAR_RECORD_FIELD(core::KeyedHistory, first),
    GEOSPAR_RECORD_FIELD(core::KeyedHistory, second),
    GEOSPAR_RECORD_FIELD(core::KeyedHistory, history.shear),
    GEOSPAR_RECORD_FIELD(core::KeyedHistory, history.bond),
};

inline const RecordField<core::KeyedSheetHistory> sheet_history_fields[] = {
    GEOSPAR_RECORD_FIELD(core::KeyedSheetHistory, disc_gid),
    GEOSPAR_RECORD_FIELD(core::KeyedSheetHistory, element_gid),
    GEOSPAR_RECORD_FIELD(core::KeyedSheetHistory, history.shear),
    GEOSPAR_RECORD_FIELD(core::KeyedSheetHistory, history.bond),
    GEOSPAR_RECORD_FIELD(core::KeyedSheetHistory, side),
    GEOSPAR_RECORD_FIELD(core::KeyedSheetHistory, touching),
};

inline const RecordField<core::GhostSheetNode> ghost_node_fields[] = {
    GEOSPAR_RECORD_FIELD(core::GhostSheetNode, gid),  GEOSPAR_RECORD_FIELD(core::GhostSheetNode, chain),
    GEOSPAR_RECORD_FIELD(core::GhostSheetNode, x),    GEOSPAR_RECORD_FIELD(core::GhostSheetNode, v),
    GEOSPAR_RECORD_FIELD(core::GhostSheetNode, mass), GEOSPAR_RECORD_FIELD(core::GhostSheetNode, next_rest_length),
};

#undef GEOSPAR_RECORD_FIELD

// Bytes one record takes on the wire.
template <class Record, std::size_t N>
constexpr std::size_t record_bytes(const RecordField<Record> (&fields)[N]) {
  std::size_t bytes = 0;
  for (const auto& f : fields) bytes += f.bytes;
  return bytes;
}

// Appends `record` (its fields in table order, no padding) to `buffer`.
template <class Record, std::size_t N>
void pack_record(const RecordField<Record> (&fields)[N], Record record, std::vector<char>& buffer) {
  for (const auto& f : fields) {
    const char* src = f.data(record);
    buffer.insert(buffer.end(), src, src + f.bytes);
  }
}

// Reads one record at `cursor`; advances the cursor.
template <class Record, std::size_t N>
Record unpack_record(const RecordField<Record> (&fields)[N], const char*& cursor) {
  Record record;
  for (const auto& f : fields) {
    std::memcpy(f.data(record), cursor, f.bytes);
    cursor += f.bytes;
  }
  return record;
}

}  // namespace geospar::parallel
