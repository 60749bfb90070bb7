// Disc–element lists and the contact forces between grains and sheets.
#include "core/sheets/sheet_pairs.hpp"

#include <algorithm>
#include <cmath>

#include "core/contact/linear_law.hpp"

namespace geospar::core {

namespace {

// Squared distance from x to the element's segment.
double segment_distance2(const SheetStore& s, std::size_t e, const Vec2& x) {
  const auto q = static_cast<std::size_t>(s.element_node[e]);
  const Vec2 p0 = s.x[q], d = s.x[q + 1] - p0;
  const double l2 = d.squaredNorm();
  const double u = l2 > 0.0 ? std::clamp((x - p0).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (x - p0 - u * d).squaredNorm();
}

void clear_pair(SheetPairs& pairs, std::size_t p) {
  pairs.touching[p] = 0;
  pairs.history[p] = ContactHistory{};
  pairs.force[p] = Vec2::Zero();
  pairs.torque[p] = 0.0;
  pairs.kn[p] = 0.0;
}

// Elements e and f are neighbours in one chain.
bool adjacent(const SheetStore& s, std::size_t e, std::size_t f) {
  return s.element_chain[e] == s.element_chain[f] &&
         (s.element_gid[e] + 1 == s.element_gid[f] || s.element_gid[f] + 1 == s.element_gid[e]);
}

}  // namespace

void SheetPairBuilder::remember(const DiscStore& discs, const SheetStore& sheets, const SheetPairs& pairs) {
  old_.clear();
  for (std::size_t p = 0; p < pairs.size(); ++p)
    old_.push_back({discs.gid[static_cast<std::size_t>(pairs.disc[p])],
                    sheets.element_gid[static_cast<std::size_t>(pairs.element[p])], pairs.history[p], pairs.side[p],
                    pairs.touching[p]});
}

void SheetPairBuilder::build(const DiscStore& discs, std::size_t owned_discs, const SheetStore& sheets,
                             const CellGrid& grid, double skin, SheetPairs& pairs) {
  std::sort(old_.begin(), old_.end());
  double r_max = 0.0;
  for (std::size_t d = 0; d < owned_discs; ++d) r_max = std::max(r_max, discs.radius[d]);
  // Candidates: the owned discs binned in the cells an element's reach box covers.
  found_.clear();
  for (std::size_t e = 0; e < sheets.elements(); ++e) {
    if (!sheets.chain_of_element(e).laid) continue;  // not laid yet: no contacts
    const auto q = static_cast<std::size_t>(sheets.element_node[e]);
    const double h = sheets.chain_of_element(e).half_thickness;
    const double box = r_max + h + skin;
    const Vec2 lo = sheets.x[q].cwiseMin(sheets.x[q + 1]) - Vec2(box, box);
    const Vec2 hi = sheets.x[q].cwiseMax(sheets.x[q + 1]) + Vec2(box, box);
    const int c0 = grid.cell_of(lo), c1 = grid.cell_of(hi);
    const int x0 = c0 % grid.nx(), y0 = c0 / grid.nx(), x1 = c1 % grid.nx(), y1 = c1 / grid.nx();
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx)
        for (const std::int32_t d : grid.items_in(cy * grid.nx() + cx)) {
          const auto ud = static_cast<std::size_t>(d);
          if (ud >= owned_discs) continue;
          const double reach = discs.radius[ud] + h + skin;
          if (segment_distance2(sheets, e, discs.x[ud]) < reach * reach)
            found_.emplace_back(d, static_cast<std::int32_t>(e));
        }
  }
  // Group by disc, elements in gid order (element indices follow gids within a chain;
  // chains are compared by gid).
  std::sort(found_.begin(), found_.end(), [&](const auto& l, const auto& r) {
    if (l.first != r.first) return l.first < r.first;
    return sheets.element_gid[static_cast<std::size_t>(l.second)] <
           sheets.element_gid[static_cast<std::size_t>(r.second)];
  });
  const std::size_t n = found_.size();
  pairs.disc.resize(n);
  pairs.element.resize(n);
  pairs.history.assign(n, ContactHistory{});
  pairs.side.resize(n);
  pairs.touching.assign(n, 0);
  pairs.force.assign(n, Vec2::Zero());
  pairs.torque.assign(n, 0.0);
  pairs.kn.assign(n, 0.0);
  pairs.geometry.resize(n);
  pairs.begin.assign(discs.size() + 1, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const auto [d, e] = found_[p];
    pairs.disc[p] = d;
    pairs.element[p] = e;
    ++pairs.begin[static_cast<std::size_t>(d) + 1];
    const KeyedSheetHistory key{
        discs.gid[static_cast<std::size_t>(d)], sheets.element_gid[static_cast<std::size_t>(e)], {}, 0, 0};
    const auto it = std::lower_bound(old_.begin(), old_.end(), key);
    if (it != old_.end() && it->disc_gid == key.disc_gid && it->element_gid == key.element_gid) {
      pairs.history[p] = it->history;
      pairs.side[p] = it->side;
      pairs.touching[p] = it->touching;
    } else {
      pairs.side[p] =
          static_cast<std::int8_t>(side_of(sheets, static_cast<std::size_t>(e), discs.x[static_cast<std::size_t>(d)]));
    }
  }
  for (std::size_t d = 0; d < discs.size(); ++d) pairs.begin[d + 1] += pairs.begin[d];
}

void compute_sheet_pair_forces(const BodyStore& bodies, const DiscStore& discs, const SheetStore& sheets,
                               const ContactTable& table, double dt, SheetPairs& pairs,
                               std::vector<ExactSum>& node_sums) {
  const std::size_t nd = pairs.begin.empty() ? 0 : pairs.begin.size() - 1;
  for (std::size_t d = 0; d < nd; ++d) {
    const auto first = static_cast<std::size_t>(pairs.begin[d]);
    const auto last = static_cast<std::size_t>(pairs.begin[d + 1]);
    if (first == last) continue;
    const Vec2& x = discs.x[d];
    const double r = discs.radius[d];
    // 1. Geometry with the joint rule. A disc on a node beyond an element's end is on
    //    the side it is on now: it may pass round the node (a free end, the wedge
    //    outside a bend) and enter the element's range from either side.
    for (std::size_t p = first; p < last; ++p) {
      const auto e = static_cast<std::size_t>(pairs.element[p]);
      pairs.geometry[p] = sheet_contact_geometry(sheets, e, x, r, pairs.side[p]);
      if (pairs.geometry[p].at_node) pairs.side[p] = static_cast<std::int8_t>(side_of(sheets, e, x));
    }
    // 2. Hand-over: a pair that starts touching takes the history of a neighbour
    //    element's pair that touched last step and no longer handles the disc.
    for (std::size_t p = first; p < last; ++p) {
      const SheetContactGeometry& g = pairs.geometry[p];
      if (pairs.touching[p] || !g.handled || !(g.overlap > 0.0)) continue;
      for (std::size_t o = first; o < last; ++o)
        if (o != p && pairs.touching[o] && !pairs.geometry[o].handled &&
            adjacent(sheets, static_cast<std::size_t>(pairs.element[p]), static_cast<std::size_t>(pairs.element[o]))) {
          pairs.history[p] = pairs.history[o];
          pairs.side[p] = pairs.side[o];
          pairs.geometry[p] =
              sheet_contact_geometry(sheets, static_cast<std::size_t>(pairs.element[p]), x, r, pairs.side[p]);
          break;
        }
    }
    // 3. Forces.
    const double m_body = bodies.mass[static_cast<std::size_t>(discs.body[d])];
    for (std::size_t p = first; p < last; ++p) {
      const auto e = static_cast<std::size_t>(pairs.element[p]);
      const SheetContactGeometry& g = pairs.geometry[p];
      if (!g.handled || !(g.overlap > 0.0)) {
        clear_pair(pairs, p);
        pairs.side[p] = static_cast<std::int8_t>(side_of(sheets, e, x));  // clear of the sheet: re-read
        continue;
      }
      const SheetChain& chain = sheets.chain_of_element(e);
      const auto q = static_cast<std::size_t>(sheets.element_node[e]);
      const double xi0 = 1.0 - g.s, xi1 = g.s;
      const Vec2 v_sheet = xi0 * sheets.v[q] + xi1 * sheets.v[q + 1];
      const double m_sheet = xi0 * sheets.mass[q] + xi1 * sheets.mass[q + 1];
      // n from the sheet to the disc, t = ẑ×n; the contact point at −arm·n from the disc's centre.
      const Vec2& n = g.normal;
      const Vec2 t(-n.y(), n.x());
      const double arm = r - 0.5 * g.overlap;
      const Vec2 dv = discs.v[d] - v_sheet;
      const double vn = dv.dot(n);
      const double vt = dv.dot(t) - discs.omega[d] * arm;
      const ContactParams& params = table(chain.material, discs.material[d]);
      const PairDashpots dashpots = pair_dashpots(params, m_body * m_sheet / (m_body + m_sheet));
      const ContactForce f = linear_contact(params, dashpots, g.overlap, vn, vt, dt, 0.0, pairs.history[p]);
      const Vec2 force = f.normal * n + f.tangential * t;
      pairs.touching[p] = 1;
      pairs.force[p] = force;
      pairs.torque[p] = -arm * f.tangential;
      pairs.kn[p] = params.kn;
      ExactSum* n0 = &node_sums[3 * q];
      ExactSum* n1 = &node_sums[3 * (q + 1)];
      n0[0].add(-xi0 * force.x());
      n0[1].add(-xi0 * force.y());
      n0[2].add(xi0 * params.kn);
      n1[0].add(-xi1 * force.x());
      n1[1].add(-xi1 * force.y());
      n1[2].add(xi1 * params.kn);
    }
  }
}

}  // namespace geospar::core
