// Soil of Chareyre & Villard (2005): bodies of two discs (radius ratio 0.9, tangent
// by default) in two sizes, placed by random sequential insertion into a polygon or
// a horizontal band of it, with the helpers that size them for a target porosity.
#pragma once

#include <cstdint>
#include <limits>

#include "core/bodies/polygon.hpp"
#include "core/contact/contact_table.hpp"
#include "core/storage/body_store.hpp"
#include "core/storage/disc_store.hpp"

namespace geospar::core {

// The population of clusters. Cluster k (0-based, counted over the whole sample) is
// large iff floor((k + 1)·f) > floor(k·f) with f = 1/(1 + number_ratio), so that the
// first K clusters hold exactly floor(K·f) large ones for every K.
struct ClusterMix {
  double radius = 0.0;        // larger disc of a small cluster at scale 1, m (> 0)
  double disc_ratio = 0.9;    // smaller / larger disc radius, (0, 1]
  double overlap = 0.0;       // centre distance = (1 − overlap)·(r1 + r2); [0, 2q/(1 + q)), q = disc_ratio
  double size_ratio = 2.0;    // lengths of a large cluster / those of a small one, ≥ 1
  double number_ratio = 4.0;  // small clusters per large one, ≥ 0
  double spread = 0.0;        // each cluster's lengths × a uniform factor in [1 − spread, 1 + spread), [0, 1)
};

struct ClusterFill {
  Polygon region;                                           // simple polygon (polygon_problem is "")
  double y_min = -std::numeric_limits<double>::infinity();  // insertion band within the region, m
  double y_max = std::numeric_limits<double>::infinity();   // m
  ClusterMix mix;
  double scale = 1.0;            // every length of the mix × scale (> 0; below 1 before radius growth)
  std::int64_t count = 0;        // clusters wanted, ≥ 0
  std::int64_t first_index = 0;  // k of the first cluster, ≥ 0 (the size pattern continues across layers)
  std::uint64_t seed = 1;
  int material = 0;                   // row of the contact table, density > 0
  std::int64_t max_attempts = 10000;  // failed tries of one cluster before the fill stops, ≥ 1
};

struct ClusterFillResult {
  std::int64_t placed = 0;    // clusters added: count, or fewer when one found no room
  std::int64_t large = 0;     // of which large
  std::int64_t attempts = 0;  // tries, accepted or not
  double solid_area = 0.0;    // Σ cluster areas (union of the two discs), m²
};

// Whether cluster k of the sample is large (rule in ClusterMix). Evaluated as
// floor((k + 1)/(1 + number_ratio)) > floor(k/(1 + number_ratio)), which is exact
// for integer number_ratio (a quotient of integers that is an integer is exact).
bool cluster_is_large(std::int64_t k, double number_ratio);

// Number of large clusters among k = first_index, …, first_index + count − 1.
std::int64_t large_cluster_count(std::int64_t first_index, std::int64_t count, double number_ratio);

// Radii and centre distance of one cluster whose lengths are multiplied by `factor`
// (scale × spread factor): r1 = radius·factor (× size_ratio when large), r2 =
// disc_ratio·r1, distance = (1 − overlap)·(r1 + r2).
struct ClusterShape {
  double r1 = 0.0;        // larger disc, m
  double r2 = 0.0;        // smaller disc, m
  double distance = 0.0;  // between the centres, m
};
ClusterShape cluster_shape(const ClusterMix& mix, bool large, double factor);

// Area of the union of two discs: π·(r1² + r2²) − lens (disc_lens in add_body.hpp), m².
double cluster_area(const ClusterShape& shape);

// Expected Σ cluster areas of the clusters k = first_index, …, first_index + count − 1
// at scale 1, m²: (n_small + size_ratio²·n_large)·A_small·(1 + spread²/3), where
// A_small is the area of a small cluster and 1 + spread²/3 the mean of the squared
// uniform factor. Exact when spread = 0.
double expected_solid_area(const ClusterMix& mix, std::int64_t first_index, std::int64_t count);

// Area of region ∩ {y_min ≤ y ≤ y_max}, m².
double band_area(const Polygon& region, double y_min, double y_max);

// Scale at which the fill's clusters would leave porosity n in its band: the solid
// area grows as scale², so scale = √((1 − n)·band_area / expected_solid_area). The
// scale and seed of `fill` are not used; n in [0, 1).
double scale_for_porosity(const ClusterFill& fill, double porosity);

// Random sequential insertion of fill.count clusters. For each cluster, in order of
// k: one draw u for the spread factor 1 + spread·(2u − 1) (drawn even when spread = 0),
// then attempts of three draws each: the centroid of the cluster (union of its discs)
// uniform in the bounding box of region ∩ band (x, then y) and the direction from the
// larger disc to the smaller one uniform in [0, 2π). An attempt is accepted when both
// discs lie inside the region with distance_to_boundary ≥ their radius, inside the
// band, and overlap no disc placed before (tangency allowed): those of this call and
// every disc already in `discs` (call before any exchange: all of them are owned). A
// uniform hash grid of cells ≥ the largest diameter keeps each check O(1). After
// max_attempts rejected tries of one cluster the fill stops, so the placed clusters
// are k = first_index, …, first_index + placed − 1 and the draw stream depends only on
// the seed and the attempt counts. Draws: std::mt19937_64(seed) through uniform01.
// Cluster i of this call is body first_gid + 2·i with discs first_gid + 2·i (larger)
// and first_gid + 2·i + 1, appended with add_body (mass from the material's density).
// Throws std::invalid_argument naming the value when an input is out of range.
ClusterFillResult cluster_fill(const ClusterFill& fill, std::int64_t first_gid, const ContactTable& table,
                               BodyStore& bodies, DiscStore& discs);

}  // namespace geospar::core
