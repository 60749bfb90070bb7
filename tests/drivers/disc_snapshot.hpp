// A disc snapshot of a geospar output file, read with plain HDF5 (positions and radii by
// disc gid), and the porosity of a region measured from it independently of the code: the
// fraction of a fine grid of points of the region that no disc covers.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "core/bodies/polygon.hpp"

namespace geospar::test {

using core::Polygon;
using core::Vec2;

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, hid_t type) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  REQUIRE(set >= 0);
  const hid_t space = H5Dget_space(set);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<T> values(n);
  REQUIRE(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

// Disc snapshot `index` of a run, by disc gid.
struct Discs {
  std::map<std::int64_t, Vec2> position;
  std::map<std::int64_t, double> radius;
};

inline Discs read_discs(const std::filesystem::path& h5, int index) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  char group[64];
  std::snprintf(group, sizeof group, "/snapshots/discs/%06d/", index);
  const auto gid = read_dataset<std::int64_t>(file, std::string(group) + "gid", H5T_NATIVE_INT64);
  const auto x = read_dataset<double>(file, std::string(group) + "position", H5T_NATIVE_DOUBLE);
  const auto r = read_dataset<double>(file, std::string(group) + "radius", H5T_NATIVE_DOUBLE);
  H5Fclose(file);
  Discs d;
  for (std::size_t i = 0; i < gid.size(); ++i) {
    d.position[gid[i]] = Vec2(x[2 * i], x[2 * i + 1]);
    d.radius[gid[i]] = r[i];
  }
  return d;
}

// Fraction of the points of a square grid (spacing h) inside the polygon that no disc covers.
inline double sampled_porosity(const Polygon& region, const Discs& discs, double h) {
  Vec2 lo, hi;
  geospar::core::polygon_bounds(region, lo, hi);
  // Discs binned in square cells of side 2·r_max: a disc covering a point has its centre
  // in the point's cell or in one of the eight around it.
  double r_max = 0.0;
  for (const auto& [gid, r] : discs.radius) r_max = std::max(r_max, r);
  const auto nx = static_cast<std::size_t>(std::ceil((hi.x() - lo.x()) / h));
  const auto ny = static_cast<std::size_t>(std::ceil((hi.y() - lo.y()) / h));
  const double cell = 2.0 * r_max;
  const auto cx = static_cast<std::size_t>(std::ceil((hi.x() - lo.x()) / cell)) + 1;
  const auto cy = static_cast<std::size_t>(std::ceil((hi.y() - lo.y()) / cell)) + 1;
  std::vector<std::vector<std::int64_t>> bins(cx * cy);
  auto bin_of = [&](const Vec2& p) {
    const auto i = static_cast<std::size_t>(std::clamp((p.x() - lo.x()) / cell, 0.0, static_cast<double>(cx - 1)));
    const auto j = static_cast<std::size_t>(std::clamp((p.y() - lo.y()) / cell, 0.0, static_cast<double>(cy - 1)));
    return std::pair{i, j};
  };
  for (const auto& [gid, x] : discs.position) {
    const auto [i, j] = bin_of(x);
    bins[j * cx + i].push_back(gid);
  }
  std::size_t inside = 0;
  std::size_t empty = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const Vec2 p = lo + Vec2((static_cast<double>(i) + 0.5) * h, (static_cast<double>(j) + 0.5) * h);
      if (!geospar::core::polygon_contains(region, p)) continue;
      ++inside;
      const auto [bi, bj] = bin_of(p);
      bool covered = false;
      for (std::size_t b = bj > 0 ? bj - 1 : 0; b <= std::min(bj + 1, cy - 1) && !covered; ++b)
        for (std::size_t a = bi > 0 ? bi - 1 : 0; a <= std::min(bi + 1, cx - 1) && !covered; ++a)
          for (const std::int64_t gid : bins[b * cx + a]) {
            const double r = discs.radius.at(gid);
            if ((discs.position.at(gid) - p).squaredNorm() <= r * r) {
              covered = true;
              break;
            }
          }
      empty += covered ? 0 : 1;
    }
  REQUIRE(inside > 100000);
  return static_cast<double>(empty) / static_cast<double>(inside);
}

}  // namespace geospar::test
