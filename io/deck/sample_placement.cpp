// The first insertion of the samples and the bands of the deposition layers.
#include "io/deck/sample_placement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace geospar::io {

std::int64_t layer_count(const SampleSpec& sample, int layer) {
  const std::int64_t base = sample.count / sample.layers;
  return base + (layer < sample.count % sample.layers ? 1 : 0);
}

namespace {

// The band [y_min, y_max] of the region from `bottom` up whose area is `needed` (or up
// to the region's top).
void band_of_area(const core::Polygon& region, double bottom, double needed, double& y_min, double& y_max) {
  core::Vec2 lo, hi;
  core::polygon_bounds(region, lo, hi);
  y_min = std::max(bottom, lo.y());
  double below = y_min;
  double above = hi.y();
  if (core::band_area(region, y_min, above) > needed)
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (below + above);
      (core::band_area(region, y_min, mid) < needed ? below : above) = mid;
    }
  y_max = above;
}

}  // namespace

LayerFill fill_layer(const SampleSpec& sample, int layer, double bottom, std::int64_t first_index,
                     const core::ContactTable& table, core::BodyStore& bodies, core::DiscStore& discs) {
  core::ClusterFill f = sample.fill;
  f.first_index = first_index;
  f.count = layer_count(sample, layer);
  f.seed = sample.fill.seed + static_cast<std::uint64_t>(layer) * 0x9E3779B97F4A7C15ull;
  const std::size_t bodies_before = bodies.size();
  const std::size_t discs_before = discs.size();
  double needed =
      core::expected_solid_area(f.mix, f.first_index, f.count) * f.scale * f.scale / sample.insertion_solid_fraction;
  core::Vec2 lo, hi;
  core::polygon_bounds(f.region, lo, hi);
  for (;;) {
    band_of_area(f.region, bottom, needed, f.y_min, f.y_max);
    const core::ClusterFillResult r = core::cluster_fill(f, sample.gid_first + 2 * first_index, table, bodies, discs);
    if (r.placed == f.count || f.y_max >= hi.y()) return {r.placed, f.y_max};
    bodies.resize(bodies_before);  // try again in a band twice as tall
    discs.resize(discs_before);
    needed *= 2.0;
  }
}

void place_samples(std::vector<SampleSpec>& samples, core::SystemState& s, std::int64_t& next_gid) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    SampleSpec& sample = samples[i];
    core::ClusterFill& f = sample.fill;
    sample.gid_first = next_gid;
    sample.gid_last = next_gid + 2 * sample.count;
    next_gid = sample.gid_last;
    const double region_area = core::polygon_area(f.region);
    const double solid_area = core::expected_solid_area(f.mix, 0, sample.count);
    double final_scale = 1.0;
    f.first_index = 0;
    f.count = sample.count;
    if (sample.method == PreparationMethod::radius_growth) {
      // Inserted loose, then grown to the porosity (the exact factor follows from the
      // placed area when the growth starts).
      final_scale = std::sqrt((1.0 - sample.porosity) * region_area / solid_area);
      f.scale = final_scale * std::sqrt(sample.insertion_solid_fraction / (1.0 - sample.porosity));
    }
    const core::ClusterShape largest = core::cluster_shape(f.mix, true, final_scale * (1.0 + f.mix.spread));
    sample.largest_reach = largest.distance + largest.r1;  // the centroid lies between the centres
    sample.largest_radius = largest.r1;
    const bool deposition = sample.method == PreparationMethod::deposition;
    if (deposition && i > 0) {  // its first layer goes in when the samples before it are prepared
      sample.first_layer_placed = false;
      continue;
    }
    if (deposition) f.count = layer_count(sample, 0);
    const std::int64_t placed =
        deposition
            ? fill_layer(sample, 0, -std::numeric_limits<double>::infinity(), 0, s.table, s.bodies, s.discs).placed
            : core::cluster_fill(f, sample.gid_first, s.table, s.bodies, s.discs).placed;
    if (placed < f.count) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "only %lld of %lld clusters found room in the region at solid fraction %.2f: lower "
                    "preparation.insertion_solid_fraction, the count or the cluster radius, or enlarge the region",
                    static_cast<long long>(placed), static_cast<long long>(f.count), sample.insertion_solid_fraction);
      throw DeckError(sample.where + ": " + msg);
    }
  }
}

}  // namespace geospar::io
