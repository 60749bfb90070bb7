// Building the Verlet lists of candidate contacts and carrying history by gid pair.
#include "core/grid/contact_pairs.hpp"

#include <algorithm>
#include <numeric>

#include "core/storage/threading.hpp"

namespace geospar::core {

namespace {

template <class Pairs, class KeyOf>
void append_touching(const Pairs& pairs, KeyOf key_of, auto& out) {
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (pairs.touching[p]) {
      const auto [first, second] = key_of(p);
      out.push_back({first, second, pairs.history[p]});
    }
}

template <class Pairs>
void reset_results(Pairs& pairs, std::size_t n) {
  pairs.history.assign(n, ContactHistory{});
  pairs.touching.assign(n, 0);
  pairs.force.assign(n, Vec2::Zero());
}

// A history that is not the zero one: the pair was touching when it was remembered.
bool carried_over(const ContactHistory& h) { return h.bond != BondState::none || !h.shear.isZero(0.0); }

}  // namespace

void ContactPairBuilder::remember_touching(const DiscStore& discs, const WallStore& walls, const DiscPairs& pairs,
                                           const WallPairs& wall_pairs) {
  // Wall keys carry the wall gid as −1 − gid so they never meet disc keys. Reserved to
  // the count: growing by doubling would hold up to twice the records, and both the old
  // and the new block at the moment it grows.
  old_.clear();
  old_.reserve(static_cast<std::size_t>(std::count(pairs.touching.begin(), pairs.touching.end(), 1) +
                                        std::count(wall_pairs.touching.begin(), wall_pairs.touching.end(), 1)));
  append_touching(
      pairs,
      [&](std::size_t p) {
        return std::pair{discs.gid[static_cast<std::size_t>(pairs.a[p])],
                         discs.gid[static_cast<std::size_t>(pairs.b[p])]};
      },
      old_);
  append_touching(
      wall_pairs,
      [&](std::size_t p) {
        return std::pair{discs.gid[static_cast<std::size_t>(wall_pairs.disc[p])],
                         -1 - walls[static_cast<std::size_t>(wall_pairs.wall[p])].gid};
      },
      old_);
  index_remembered();
}

void ContactPairBuilder::index_remembered() { old_index_.build(old_.size(), remembered_key()); }

void ContactPairBuilder::build(const DiscStore& discs, std::size_t owned_discs, const WallStore& walls,
                               const CellGrid& grid, double skin, DiscPairs& pairs, WallPairs& wall_pairs) {
  // 1. History of a new pair: what remember_touching() saw for its gid pair, or zero.
  auto lookup = [&](std::int64_t first, std::int64_t second) {
    const std::int32_t k = old_index_.find(first, second, remembered_key());
    return k == PairKeyIndex::absent ? ContactHistory{} : old_[static_cast<std::size_t>(k)].history;
  };

  // 2. Disc pairs from the 3×3 cell stencil, each pair once (the lower index finds it);
  //    pairs of two owned discs first, then those with a ghost (computed once the
  //    forward halo has arrived). Each thread searches a chunk of discs; the chunks'
  //    pairs are joined in disc order, so the lists do not depend on the thread count.
  const std::size_t n = discs.size();
  const int nx = grid.nx();
  const int ny = grid.ny();
  const int chunks = static_cast<std::ptrdiff_t>(n) >= min_parallel_items() ? max_threads() : 1;
  found_.resize(static_cast<std::size_t>(chunks));
#pragma omp parallel for schedule(static, 1) if (chunks > 1)
  for (int c = 0; c < chunks; ++c) {
    FoundPairs& found = found_[static_cast<std::size_t>(c)];
    found.a.clear();
    found.b.clear();
    found.ghost_a.clear();
    found.ghost_b.clear();
    const std::size_t first = n * static_cast<std::size_t>(c) / static_cast<std::size_t>(chunks);
    const std::size_t last = n * static_cast<std::size_t>(c + 1) / static_cast<std::size_t>(chunks);
    for (std::size_t i = first; i < last; ++i) {
      const Vec2& xi = discs.x[i];
      const double ri = discs.radius[i];
      const int cell = grid.cell_of(xi);
      const int cx = cell % nx;
      const int cy = cell / nx;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx;
          if (x < 0 || x >= nx) continue;
          for (const std::int32_t j : grid.items_in(y * nx + x)) {
            const auto uj = static_cast<std::size_t>(j);
            if (uj <= i || discs.body[uj] == discs.body[i] || (i >= owned_discs && uj >= owned_discs)) continue;
            const double reach = ri + discs.radius[uj] + skin;
            if ((discs.x[uj] - xi).squaredNorm() >= reach * reach) continue;
            const bool i_first = discs.gid[i] < discs.gid[uj];
            const bool with_ghost = i >= owned_discs || uj >= owned_discs;
            (with_ghost ? found.ghost_a : found.a).push_back(i_first ? static_cast<std::int32_t>(i) : j);
            (with_ghost ? found.ghost_b : found.b).push_back(i_first ? j : static_cast<std::int32_t>(i));
          }
        }
      }
    }
  }
  pairs.a.clear();
  pairs.b.clear();
  for (const FoundPairs& found : found_) {
    pairs.a.insert(pairs.a.end(), found.a.begin(), found.a.end());
    pairs.b.insert(pairs.b.end(), found.b.begin(), found.b.end());
  }
  pairs.interior = pairs.a.size();
  for (const FoundPairs& found : found_) {
    pairs.a.insert(pairs.a.end(), found.ghost_a.begin(), found.ghost_a.end());
    pairs.b.insert(pairs.b.end(), found.ghost_b.begin(), found.ghost_b.end());
  }
  const std::size_t np = pairs.a.size();
  reset_results(pairs, np);
  pairs.torque_a.assign(np, 0.0);
  pairs.torque_b.assign(np, 0.0);
  const auto signed_np = static_cast<std::ptrdiff_t>(np);
#pragma omp parallel for schedule(static) if (signed_np >= min_parallel_items())
  for (std::ptrdiff_t sp = 0; sp < signed_np; ++sp) {
    const auto p = static_cast<std::size_t>(sp);
    pairs.history[p] =
        lookup(discs.gid[static_cast<std::size_t>(pairs.a[p])], discs.gid[static_cast<std::size_t>(pairs.b[p])]);
    pairs.touching[p] = carried_over(pairs.history[p]);
  }

  // 3. Incidence CSR sorted by partner gid.
  count_.assign(n + 1, 0);
  for (std::size_t p = 0; p < np; ++p) {
    ++count_[static_cast<std::size_t>(pairs.a[p]) + 1];
    ++count_[static_cast<std::size_t>(pairs.b[p]) + 1];
  }
  std::partial_sum(count_.begin(), count_.end(), count_.begin());
  pairs.begin = count_;
  pairs.incidence.resize(2 * np);
  for (std::size_t p = 0; p < np; ++p) {
    pairs.incidence[static_cast<std::size_t>(count_[static_cast<std::size_t>(pairs.a[p])]++)] =
        static_cast<std::int32_t>(2 * p);
    pairs.incidence[static_cast<std::size_t>(count_[static_cast<std::size_t>(pairs.b[p])]++)] =
        static_cast<std::int32_t>(2 * p + 1);
  }
  auto partner_gid = [&](std::int32_t e) {
    const auto p = static_cast<std::size_t>(e >> 1);
    return discs.gid[static_cast<std::size_t>((e & 1) ? pairs.a[p] : pairs.b[p])];
  };
  const auto signed_n = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (signed_n >= min_parallel_items())
  for (std::ptrdiff_t d = 0; d < signed_n; ++d)
    std::sort(pairs.incidence.begin() + pairs.begin[static_cast<std::size_t>(d)],
              pairs.incidence.begin() + pairs.begin[static_cast<std::size_t>(d) + 1],
              [&](std::int32_t l, std::int32_t r) { return partner_gid(l) < partner_gid(r); });

  // 4. Wall pairs: discs within r + skin of a wall, walls visited in gid order.
  wall_order_.resize(walls.size());
  std::iota(wall_order_.begin(), wall_order_.end(), 0);
  std::sort(wall_order_.begin(), wall_order_.end(), [&](std::int32_t l, std::int32_t r) {
    return walls[static_cast<std::size_t>(l)].gid < walls[static_cast<std::size_t>(r)].gid;
  });
  wall_pairs.disc.clear();
  wall_pairs.wall.clear();
  wall_pairs.begin.assign(n + 1, 0);
  for (std::size_t d = 0; d < n; ++d) {
    for (const std::int32_t w : wall_order_) {
      if (d >= owned_discs) break;
      const Wall& wall = walls[static_cast<std::size_t>(w)];
      const Vec2& xd = discs.x[d];
      const double reach = discs.radius[d] + skin;
      if (wall.shape == WallShape::line) {
        const double distance = (xd - wall.a).dot(wall.normal);
        if (distance >= reach || distance <= -reach) continue;  // far, or far behind the line
      } else if ((xd - closest_point(wall, xd)).squaredNorm() >= reach * reach) {
        continue;
      }
      wall_pairs.disc.push_back(static_cast<std::int32_t>(d));
      wall_pairs.wall.push_back(w);
    }
    wall_pairs.begin[d + 1] = static_cast<std::int32_t>(wall_pairs.disc.size());
  }
  const std::size_t nw = wall_pairs.size();
  reset_results(wall_pairs, nw);
  wall_pairs.kn.assign(nw, 0.0);
  wall_pairs.torque.assign(nw, 0.0);
  for (std::size_t p = 0; p < nw; ++p)
    wall_pairs.history[p] = lookup(discs.gid[static_cast<std::size_t>(wall_pairs.disc[p])],
                                   -1 - walls[static_cast<std::size_t>(wall_pairs.wall[p])].gid);
}

}  // namespace geospar::core
