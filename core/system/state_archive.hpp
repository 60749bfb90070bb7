// A decomposed SystemState saved as byte streams and read back as a set-up on any
// number of ranks (checkpoints): one shared stream (what every rank holds alike: the
// clock, parameters, contact table, walls, the chains' metadata) and one piece per
// rank (its owned bodies and discs, the histories of its listed contacts, the chains it
// owns). Reading joins the pieces into the complete set of bodies and chains that
// Engine::resume decomposes again; results do not depend on how they were split.
#pragma once

#include <vector>

#include "core/grid/contact_pairs.hpp"
#include "core/sheets/sheet_pairs.hpp"
#include "core/storage/byte_archive.hpp"
#include "core/system/system_state.hpp"

namespace geospar::core {

// The contact histories a resumed engine carries into its first lists, by gid pair.
struct RememberedContacts {
  std::vector<KeyedHistory> discs;        // disc–disc and disc–wall, touching
  std::vector<KeyedSheetHistory> sheets;  // disc–element, every listed pair (its side)
};

// Between two steps (the lists as the last step left them).
void write_shared_state(ByteWriter& out, const SystemState& s);
void write_owned_state(ByteWriter& out, const SystemState& s);

struct ResumedState {
  SystemState setup;  // every body and chain, as a set-up (owned_bodies = all)
  RememberedContacts contacts;
};

// Throws ArchiveError for a stream that ends early, is left over, or does not join up
// (a chain held by no piece or by two, a body with no disc).
ResumedState read_state(ByteReader& shared, std::vector<ByteReader>& pieces);

}  // namespace geospar::core
