// Building the Verlet lists of candidate contacts and carrying history by gid pair.
#include "core/grid/contact_pairs.hpp"

#include <algorithm>
#include <atomic>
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

// Sizes the per-pair results; the build then writes every entry.
template <class Pairs>
void resize_results(Pairs& pairs, std::size_t n) {
  pairs.history.resize(n);
  pairs.touching.resize(n);
  pairs.force.resize(n);
}

// How many pairs ahead the history look-up prefetches its hash slot: enough to cover
// a miss to memory at a few nanoseconds per pair.
constexpr std::ptrdiff_t lookahead = 16;

// A history that is not the zero one: the pair was touching when it was remembered.
bool carried_over(const ContactHistory& h) { return h.bond != BondState::none || h.shear != 0.0; }

}  // namespace

void ContactPairBuilder::remember_touching(const DiscStore& discs, const WallStore& walls, const DiscPairs& pairs,
                                           const WallPairs& wall_pairs) {
  // Wall keys carry the wall gid as −1 − gid so they never meet disc keys. The records
  // grow by a quarter when they outgrow their block: a settling bed gains contacts at
  // every build, and a block of the bare count would be new memory (page faults on
  // every record written) each time; doubling would hold up to twice the records.
  old_.clear();
  const auto touching = static_cast<std::size_t>(std::count(pairs.touching.begin(), pairs.touching.end(), 1) +
                                                 std::count(wall_pairs.touching.begin(), wall_pairs.touching.end(), 1));
  if (touching > old_.capacity()) old_.reserve(touching + touching / 4);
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
}

void ContactPairBuilder::build(const DiscStore& discs, std::size_t owned_discs, const WallStore& walls,
                               const CellGrid& grid, double skin, DiscPairs& pairs, WallPairs& wall_pairs) {
  // 1. History of a new pair: what remember_touching() saw for its gid pair (with the
  //    migration's changes), or zero.
  old_index_.build(old_.size(), remembered_key());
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
  resize_results(pairs, np);
  pairs.torque_a.resize(np);
  pairs.torque_b.resize(np);
  const auto signed_np = static_cast<std::ptrdiff_t>(np);
  const bool threaded_pairs = signed_np >= min_parallel_items();
  auto pair_key = [&](std::size_t p) {
    return std::pair{discs.gid[static_cast<std::size_t>(pairs.a[p])], discs.gid[static_cast<std::size_t>(pairs.b[p])]};
  };
#pragma omp parallel for schedule(static) if (threaded_pairs)
  for (std::ptrdiff_t sp = 0; sp < signed_np; ++sp) {
    const auto p = static_cast<std::size_t>(sp);
    if (sp + lookahead < signed_np) {
      const auto [first, second] = pair_key(p + lookahead);
      old_index_.prefetch(first, second);
    }
    const auto [first, second] = pair_key(p);
    pairs.history[p] = lookup(first, second);
    pairs.touching[p] = carried_over(pairs.history[p]);
    pairs.force[p] = Vec2::Zero();
    pairs.torque_a[p] = 0.0;
    pairs.torque_b[p] = 0.0;
  }

  // 3. Incidence CSR sorted by partner gid. The entries of a disc are placed in any
  //    order (threads race for its slots) and then sorted, so the CSR is the same on
  //    any thread count.
  count_.assign(n + 1, 0);
  auto next_slot = [&](std::int32_t disc) {
    std::int32_t& counter = count_[static_cast<std::size_t>(disc)];
    return threaded_pairs ? std::atomic_ref<std::int32_t>(counter).fetch_add(1, std::memory_order_relaxed) : counter++;
  };
#pragma omp parallel for schedule(static) if (threaded_pairs)
  for (std::ptrdiff_t sp = 0; sp < signed_np; ++sp) {
    const auto p = static_cast<std::size_t>(sp);
    next_slot(pairs.a[p] + 1);
    next_slot(pairs.b[p] + 1);
  }
  std::partial_sum(count_.begin(), count_.end(), count_.begin());
  pairs.begin = count_;
  pairs.incidence.resize(2 * np);
#pragma omp parallel for schedule(static) if (threaded_pairs)
  for (std::ptrdiff_t sp = 0; sp < signed_np; ++sp) {
    const auto p = static_cast<std::size_t>(sp);
    pairs.incidence[static_cast<std::size_t>(next_slot(pairs.a[p]))] = static_cast<std::int32_t>(2 * p);
    pairs.incidence[static_cast<std::size_t>(next_slot(pairs.b[p]))] = static_cast<std::int32_t>(2 * p + 1);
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
  const auto owned = static_cast<std::ptrdiff_t>(owned_discs);
  const bool threaded_discs = owned >= min_parallel_items();
  auto near_wall = [&](std::size_t d, std::int32_t w) {
    const Wall& wall = walls[static_cast<std::size_t>(w)];
    const Vec2& xd = discs.x[d];
    const double reach = discs.radius[d] + skin;
    if (wall.shape == WallShape::line) {
      const double distance = (xd - wall.a).dot(wall.normal);
      return distance < reach && distance > -reach;  // not far, nor far behind the line
    }
    return (xd - closest_point(wall, xd)).squaredNorm() < reach * reach;
  };
  wall_pairs.begin.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (threaded_discs)
  for (std::ptrdiff_t sd = 0; sd < owned; ++sd) {
    const auto d = static_cast<std::size_t>(sd);
    for (const std::int32_t w : wall_order_) wall_pairs.begin[d + 1] += near_wall(d, w) ? 1 : 0;
  }
  std::partial_sum(wall_pairs.begin.begin(), wall_pairs.begin.end(), wall_pairs.begin.begin());
  const auto nw = static_cast<std::size_t>(wall_pairs.begin.back());
  wall_pairs.disc.resize(nw);
  wall_pairs.wall.resize(nw);
  resize_results(wall_pairs, nw);
  wall_pairs.kn.resize(nw);
  wall_pairs.torque.resize(nw);
#pragma omp parallel for schedule(static) if (threaded_discs)
  for (std::ptrdiff_t sd = 0; sd < owned; ++sd) {
    const auto d = static_cast<std::size_t>(sd);
    auto p = static_cast<std::size_t>(wall_pairs.begin[d]);
    for (const std::int32_t w : wall_order_) {
      if (!near_wall(d, w)) continue;
      wall_pairs.disc[p] = static_cast<std::int32_t>(d);
      wall_pairs.wall[p] = w;
      wall_pairs.history[p] = lookup(discs.gid[d], -1 - walls[static_cast<std::size_t>(w)].gid);
      wall_pairs.touching[p] = 0;
      wall_pairs.force[p] = Vec2::Zero();
      wall_pairs.kn[p] = 0.0;
      wall_pairs.torque[p] = 0.0;
      ++p;
    }
  }
}

}  // namespace geospar::core
