// Where a sample's clusters go: the first insertion of every sample when the set-up is
// built (all clusters, loose before a radius growth, or a deposition's first layer),
// and the band each deposition layer is inserted into (sample_deck.hpp reads the
// samples; drivers/sample_preparation.hpp prepares them).
#pragma once

#include <cstdint>
#include <vector>

#include "core/system/system_state.hpp"
#include "io/deck/sample_deck.hpp"

namespace geospar::io {

// Reserves the samples' gids from next_gid and inserts their first clusters (all of
// them, or the first layer of a deposition; a deposition after the first sample inserts
// its first layer when its preparation starts, on what is prepared before it). Throws
// DeckError (at sample.where) when they do not fit.
void place_samples(std::vector<SampleSpec>& samples, core::SystemState& system, std::int64_t& next_gid);

// Clusters of deposition layer `layer` (of samples.layers): an even split of count.
std::int64_t layer_count(const SampleSpec& sample, int layer);

// Inserts deposition layer `layer` (clusters from index first_index on, gids from
// gid_first + 2·first_index) into the band of the region from `bottom` up whose area
// holds them at the insertion solid fraction; when random insertion finds no room
// the band doubles in height, up to the region's top.
struct LayerFill {
  std::int64_t placed = 0;
  double band_top = 0.0;  // m: grains fall from at most this height onto the deposit
};
LayerFill fill_layer(const SampleSpec& sample, int layer, double bottom, std::int64_t first_index,
                     const core::ContactTable& table, core::BodyStore& bodies, core::DiscStore& discs);

}  // namespace geospar::io
