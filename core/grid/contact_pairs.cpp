// Building the full Verlet list of disc rows and the wall pairs, each owned disc's
// histories merged from its remembered block.
#include "core/grid/contact_pairs.hpp"

#include <algorithm>
#include <numeric>

#include "core/storage/threading.hpp"

namespace geospar::core {

namespace {

// A history that is not the zero one: the pair was touching when it was remembered.
bool carried_over(const ContactHistory& h) { return h.bond != BondState::none || h.shear != 0.0; }

// Sorts partners [first, last) by gid: rows are short (a few to a dozen), so by insertion.
void sort_by_gid(std::int32_t* first, std::int32_t* last, const std::vector<std::int64_t>& gid) {
  for (std::int32_t* k = first + 1; k < last; ++k) {
    const std::int32_t moving = *k;
    const std::int64_t key = gid[static_cast<std::size_t>(moving)];
    std::int32_t* at = k;
    for (; at > first && gid[static_cast<std::size_t>(at[-1])] > key; --at) *at = at[-1];
    *at = moving;
  }
}

}  // namespace

void ContactPairBuilder::remember_touching(const DiscStore& discs, const WallStore& walls, const DiscRows& rows,
                                           const WallPairs& wall_pairs) {
  // The records grow by a quarter when they outgrow their block: a settling bed gains
  // contacts at every build, and a block of the bare count would be new memory (page
  // faults on every record written) each time; doubling would hold up to twice the records.
  old_.clear();
  const auto touching = static_cast<std::size_t>(std::count(rows.touching.begin(), rows.touching.end(), 1) +
                                                 std::count(wall_pairs.touching.begin(), wall_pairs.touching.end(), 1));
  if (touching > old_.capacity()) old_.reserve(touching + touching / 4);
  const bool with_walls = !wall_pairs.begin.empty();
  for (std::size_t d = 0; d < rows.discs(); ++d) {
    const std::int64_t gid = discs.gid[d];
    for (auto e = static_cast<std::size_t>(rows.begin[d]); e < static_cast<std::size_t>(rows.begin[d + 1]); ++e)
      if (rows.touching[e])
        old_.push_back({gid, discs.gid[static_cast<std::size_t>(rows.partner[e])], rows.history[e]});
    if (!with_walls) continue;
    for (auto w = static_cast<std::size_t>(wall_pairs.begin[d]); w < static_cast<std::size_t>(wall_pairs.begin[d + 1]);
         ++w)
      if (wall_pairs.touching[w])
        old_.push_back({gid, -1 - walls[static_cast<std::size_t>(wall_pairs.wall[w])].gid, wall_pairs.history[w]});
  }
}

void ContactPairBuilder::build(const DiscStore& discs, std::size_t owned_discs, const WallStore& walls,
                               const CellGrid& grid, double skin, DiscRows& rows, WallPairs& wall_pairs) {
  // 1. The remembered blocks (a block: the records of one disc), indexed by disc gid.
  old_blocks_.clear();
  for (std::size_t k = 0; k < old_.size(); ++k)
    if (k == 0 || old_[k].first != old_[k - 1].first) old_blocks_.push_back(static_cast<std::int32_t>(k));
  old_blocks_.push_back(static_cast<std::int32_t>(old_.size()));
  auto block_key = [this](std::size_t b) {
    return std::pair{old_[static_cast<std::size_t>(old_blocks_[b])].first, std::int64_t{0}};
  };
  old_index_.build(old_blocks_.size() - 1, block_key);

  // 2. Rows from the 3×3 cell stencil: every partner of each owned disc, in gid order.
  //    Each thread searches a chunk of owned discs; the chunks' rows are joined in disc
  //    order, so the lists do not depend on the thread count.
  const int nx = grid.nx();
  const int ny = grid.ny();
  const auto owned = static_cast<std::ptrdiff_t>(owned_discs);
  const int chunks = owned >= min_parallel_items() ? max_threads() : 1;
  found_.resize(static_cast<std::size_t>(chunks));
  auto chunk_first = [&](int c) {
    return owned_discs * static_cast<std::size_t>(c) / static_cast<std::size_t>(chunks);
  };
#pragma omp parallel for schedule(static, 1) if (chunks > 1)
  for (int c = 0; c < chunks; ++c) {
    FoundRows& found = found_[static_cast<std::size_t>(c)];
    found.count.clear();
    found.partner.clear();
    for (std::size_t i = chunk_first(c); i < chunk_first(c + 1); ++i) {
      const std::size_t start = found.partner.size();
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
            if (uj == i || discs.body[uj] == discs.body[i]) continue;
            const double reach = ri + discs.radius[uj] + skin;
            if ((discs.x[uj] - xi).squaredNorm() >= reach * reach) continue;
            found.partner.push_back(j);
          }
        }
      }
      sort_by_gid(found.partner.data() + start, found.partner.data() + found.partner.size(), discs.gid);
      found.count.push_back(static_cast<std::int32_t>(found.partner.size() - start));
    }
  }
  rows.begin.resize(owned_discs + 1);
  rows.begin[0] = 0;
  std::size_t d = 0;
  for (const FoundRows& found : found_)
    for (const std::int32_t count : found.count) {
      rows.begin[d + 1] = rows.begin[d] + count;
      ++d;
    }
  const auto entries = static_cast<std::size_t>(rows.begin[owned_discs]);
  rows.partner.resize(entries);
  rows.history.resize(entries);
  rows.touching.resize(entries);
  rows.force.assign(owned_discs, Vec2::Zero());
  rows.torque.assign(owned_discs, 0.0);
#pragma omp parallel for schedule(static, 1) if (chunks > 1)
  for (int c = 0; c < chunks; ++c) {
    const FoundRows& found = found_[static_cast<std::size_t>(c)];
    std::copy(found.partner.begin(), found.partner.end(), rows.partner.begin() + rows.begin[chunk_first(c)]);
  }

  // 3. Histories: each row merged with its disc's block (both in partner-gid order; the
  //    block's wall records, with negative keys, come after its disc records).
  block_of_.resize(owned_discs);
#pragma omp parallel for schedule(static) if (owned >= min_parallel_items())
  for (std::ptrdiff_t sd = 0; sd < owned; ++sd) {
    const auto i = static_cast<std::size_t>(sd);
    const std::int32_t block = old_index_.find(discs.gid[i], 0, block_key);
    block_of_[i] = block;
    std::size_t o = block == PairKeyIndex::absent ? 0 : static_cast<std::size_t>(old_blocks_[block]);
    const std::size_t o_end = block == PairKeyIndex::absent ? 0 : static_cast<std::size_t>(old_blocks_[block + 1]);
    for (auto e = static_cast<std::size_t>(rows.begin[i]); e < static_cast<std::size_t>(rows.begin[i + 1]); ++e) {
      const std::int64_t partner_gid = discs.gid[static_cast<std::size_t>(rows.partner[e])];
      while (o < o_end && old_[o].second >= 0 && old_[o].second < partner_gid) ++o;
      if (o < o_end && old_[o].second == partner_gid) {
        rows.history[e] = old_[o].history;
        ++o;
      } else {
        rows.history[e] = ContactHistory{};
      }
      rows.touching[e] = carried_over(rows.history[e]);
    }
  }
  rows.interior_discs.clear();
  rows.boundary_discs.clear();
  for (std::size_t i = 0; i < owned_discs; ++i) {
    const auto first = rows.partner.begin() + rows.begin[i];
    const auto last = rows.partner.begin() + rows.begin[i + 1];
    const bool with_ghost =
        std::any_of(first, last, [&](std::int32_t j) { return static_cast<std::size_t>(j) >= owned_discs; });
    (with_ghost ? rows.boundary_discs : rows.interior_discs).push_back(static_cast<std::int32_t>(i));
  }

  // 4. Wall pairs: discs within r + skin of a wall, walls visited in gid order; their
  //    histories from the block's wall records (keys −1 − gid: descending in that order).
  const std::size_t n = discs.size();
  wall_order_.resize(walls.size());
  std::iota(wall_order_.begin(), wall_order_.end(), 0);
  std::sort(wall_order_.begin(), wall_order_.end(), [&](std::int32_t l, std::int32_t r) {
    return walls[static_cast<std::size_t>(l)].gid < walls[static_cast<std::size_t>(r)].gid;
  });
  const bool threaded_discs = owned >= min_parallel_items();
  auto near_wall = [&](std::size_t disc, std::int32_t w) {
    const Wall& wall = walls[static_cast<std::size_t>(w)];
    const Vec2& xd = discs.x[disc];
    const double reach = discs.radius[disc] + skin;
    if (wall.shape == WallShape::line) {
      const double distance = (xd - wall.a).dot(wall.normal);
      return distance < reach && distance > -reach;  // not far, nor far behind the line
    }
    return (xd - closest_point(wall, xd)).squaredNorm() < reach * reach;
  };
  wall_pairs.begin.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (threaded_discs)
  for (std::ptrdiff_t sd = 0; sd < owned; ++sd) {
    const auto i = static_cast<std::size_t>(sd);
    for (const std::int32_t w : wall_order_) wall_pairs.begin[i + 1] += near_wall(i, w) ? 1 : 0;
  }
  std::partial_sum(wall_pairs.begin.begin(), wall_pairs.begin.end(), wall_pairs.begin.begin());
  const auto nw = static_cast<std::size_t>(wall_pairs.begin.back());
  wall_pairs.disc.resize(nw);
  wall_pairs.wall.resize(nw);
  wall_pairs.history.resize(nw);
  wall_pairs.touching.resize(nw);
  wall_pairs.force.resize(nw);
  wall_pairs.kn.resize(nw);
  wall_pairs.torque.resize(nw);
#pragma omp parallel for schedule(static) if (threaded_discs)
  for (std::ptrdiff_t sd = 0; sd < owned; ++sd) {
    const auto i = static_cast<std::size_t>(sd);
    auto p = static_cast<std::size_t>(wall_pairs.begin[i]);
    if (p == static_cast<std::size_t>(wall_pairs.begin[i + 1])) continue;
    const std::int32_t block = block_of_[i];
    std::size_t o = block == PairKeyIndex::absent ? 0 : static_cast<std::size_t>(old_blocks_[block]);
    const std::size_t o_end = block == PairKeyIndex::absent ? 0 : static_cast<std::size_t>(old_blocks_[block + 1]);
    while (o < o_end && old_[o].second >= 0) ++o;  // past the disc records
    for (const std::int32_t w : wall_order_) {
      if (!near_wall(i, w)) continue;
      const std::int64_t key = -1 - walls[static_cast<std::size_t>(w)].gid;
      while (o < o_end && old_[o].second > key) ++o;
      wall_pairs.disc[p] = static_cast<std::int32_t>(i);
      wall_pairs.wall[p] = w;
      wall_pairs.history[p] = o < o_end && old_[o].second == key ? old_[o].history : ContactHistory{};
      wall_pairs.touching[p] = 0;
      wall_pairs.force[p] = Vec2::Zero();
      wall_pairs.kn[p] = 0.0;
      wall_pairs.torque[p] = 0.0;
      ++p;
    }
  }
}

}  // namespace geospar::core
