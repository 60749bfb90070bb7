// Laying out sheets along polylines.
#include "core/sheets/sheet_store.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geospar::core {

namespace {

void check_spec(const SheetSpec& s) {
  const std::string who = "sheet '" + s.name + "': ";
  if (!(s.stiffness > 0.0)) throw std::invalid_argument(who + "the tensile stiffness J must be > 0");
  if (!(s.areal_mass > 0.0)) throw std::invalid_argument(who + "the areal mass must be > 0");
  if (!(s.thickness >= 0.0)) throw std::invalid_argument(who + "the thickness must be ≥ 0");
  if (!(s.element_length > 0.0)) throw std::invalid_argument(who + "the element length must be > 0");
  if (!(s.mass_scale >= 1.0)) throw std::invalid_argument(who + "the mass scale must be ≥ 1");
  if (s.local_damping && !(*s.local_damping >= 0.0 && *s.local_damping < 1.0))
    throw std::invalid_argument(who + "the local damping must be in [0, 1)");
}

}  // namespace

std::size_t add_sheet(SheetStore& sheets, const std::vector<Vec2>& polyline, const SheetSpec& spec,
                      std::int64_t chain_gid, std::int64_t first_node_gid) {
  check_spec(spec);
  if (polyline.size() < 2) throw std::invalid_argument("sheet '" + spec.name + "': give two or more points");
  // Node positions along the polyline.
  std::vector<Vec2> points{polyline.front()};
  for (std::size_t k = 1; k < polyline.size(); ++k) {
    const Vec2 a = polyline[k - 1], b = polyline[k];
    const double length = (b - a).norm();
    if (!(length > 0.0))
      throw std::invalid_argument("sheet '" + spec.name + "': points " + std::to_string(k - 1) + " and " +
                                  std::to_string(k) + " coincide");
    const auto pieces = static_cast<int>(std::ceil(length / spec.element_length * (1.0 - 1e-12)));
    for (int i = 1; i <= pieces; ++i) points.push_back(i == pieces ? b : a + (b - a) * (double(i) / pieces));
  }

  SheetChain chain;
  chain.gid = chain_gid;
  chain.name = spec.name;
  chain.node_begin = static_cast<std::int32_t>(sheets.nodes());
  chain.node_end = chain.node_begin + static_cast<std::int32_t>(points.size());
  chain.element_begin = static_cast<std::int32_t>(sheets.elements());
  chain.element_end = chain.element_begin + static_cast<std::int32_t>(points.size()) - 1;
  chain.first_node_gid = first_node_gid;
  chain.node_count = static_cast<std::int32_t>(points.size());
  chain.material = spec.material;
  chain.stiffness = spec.stiffness;
  chain.half_thickness = 0.5 * spec.thickness;
  chain.mass_scale = spec.mass_scale;
  chain.local_damping = spec.local_damping;
  const auto index = static_cast<std::int32_t>(sheets.chains.size());

  for (std::size_t q = 0; q < points.size(); ++q) {
    const double before = q > 0 ? (points[q] - points[q - 1]).norm() : 0.0;
    const double after = q + 1 < points.size() ? (points[q + 1] - points[q]).norm() : 0.0;
    sheets.node_gid.push_back(first_node_gid + static_cast<std::int64_t>(q));
    sheets.node_chain.push_back(index);
    sheets.x.push_back(points[q]);
    sheets.v.push_back(Vec2::Zero());
    sheets.mass.push_back(spec.mass_scale * spec.areal_mass * 0.5 * (before + after));
    sheets.motion.push_back(NodeMotion::free);
    sheets.drive_velocity.push_back(Vec2::Zero());
    sheets.drive_start.push_back(0.0);
    sheets.contact_force.push_back(Vec2::Zero());
    sheets.force.push_back(Vec2::Zero());
    sheets.reaction.push_back(Vec2::Zero());
    sheets.contact_stiffness.push_back(0.0);
    if (q + 1 == points.size()) continue;
    sheets.element_gid.push_back(first_node_gid + static_cast<std::int64_t>(q));
    sheets.element_node.push_back(chain.node_begin + static_cast<std::int32_t>(q));
    sheets.element_chain.push_back(index);
    sheets.rest_length.push_back(after);
    sheets.strain.push_back(0.0);
    sheets.tension.push_back(0.0);
  }
  sheets.chains.push_back(chain);
  return static_cast<std::size_t>(index);
}

MissingSheetNode::MissingSheetNode(const std::string& chain, std::int64_t node_gid)
    : std::runtime_error("sheet '" + chain + "': node " + std::to_string(node_gid) +
                         " is needed here but this rank holds no ghost of it"),
      node_gid_(node_gid) {}

std::size_t adjacent_element(const SheetStore& s, std::size_t e, int direction) {
  const SheetChain& c = s.chain_of_element(e);
  const std::int64_t gid = s.element_gid[e] + direction;
  const auto f = static_cast<std::int32_t>(e) + direction;
  if (f >= c.element_begin && f < c.element_end && s.element_gid[static_cast<std::size_t>(f)] == gid)
    return static_cast<std::size_t>(f);
  // The missing element's node that this rank lacks: its first when stepping back, its second forward.
  throw MissingSheetNode(c.name, direction < 0 ? gid : gid + 1);
}

std::size_t node_index(const SheetStore& s, std::size_t c, std::int64_t gid) {
  const SheetChain& chain = s.chains[c];
  const auto first = s.node_gid.begin() + chain.node_begin;
  const auto last = s.node_gid.begin() + chain.node_end;
  const auto it = std::lower_bound(first, last, gid);
  if (it == last || *it != gid) throw MissingSheetNode(chain.name, gid);
  return static_cast<std::size_t>(it - s.node_gid.begin());
}

namespace {

// Rebuilds `s` chain by chain: owned chains copied from `old`, the others from
// `ghosts` (sorted by chain, then gid).
void assemble(SheetStore& s, const SheetStore& old, const std::vector<GhostSheetNode>& ghosts) {
  s.node_gid.clear(), s.node_chain.clear(), s.x.clear(), s.v.clear(), s.mass.clear(), s.motion.clear();
  s.drive_velocity.clear(), s.drive_start.clear(), s.contact_force.clear(), s.force.clear(), s.reaction.clear();
  s.contact_stiffness.clear();
  s.element_gid.clear(), s.element_node.clear(), s.element_chain.clear(), s.rest_length.clear();
  s.strain.clear(), s.tension.clear();
  auto push_node = [&](std::int64_t gid, std::int32_t chain, const Vec2& x, const Vec2& v, double mass,
                       NodeMotion motion, const Vec2& drive, double start) {
    s.node_gid.push_back(gid), s.node_chain.push_back(chain), s.x.push_back(x), s.v.push_back(v);
    s.mass.push_back(mass), s.motion.push_back(motion), s.drive_velocity.push_back(drive);
    s.drive_start.push_back(start), s.contact_force.push_back(Vec2::Zero()), s.force.push_back(Vec2::Zero());
    s.reaction.push_back(Vec2::Zero()), s.contact_stiffness.push_back(0.0);
  };
  auto push_element = [&](std::int64_t gid, std::int32_t chain, double rest, double strain, double tension) {
    s.element_gid.push_back(gid), s.element_node.push_back(static_cast<std::int32_t>(s.nodes()) - 1);
    s.element_chain.push_back(chain), s.rest_length.push_back(rest), s.strain.push_back(strain);
    s.tension.push_back(tension);
  };
  std::size_t g = 0;
  for (std::size_t c = 0; c < s.chains.size(); ++c) {
    SheetChain& chain = s.chains[c];
    const auto index = static_cast<std::int32_t>(c);
    const SheetChain& was = old.chains[c];
    chain.node_begin = static_cast<std::int32_t>(s.nodes());
    chain.element_begin = static_cast<std::int32_t>(s.elements());
    if (chain.owned) {
      for (auto q = static_cast<std::size_t>(was.node_begin); q < static_cast<std::size_t>(was.node_end); ++q) {
        push_node(old.node_gid[q], index, old.x[q], old.v[q], old.mass[q], old.motion[q], old.drive_velocity[q],
                  old.drive_start[q]);
        s.contact_force.back() = old.contact_force[q], s.force.back() = old.force[q];
        s.reaction.back() = old.reaction[q], s.contact_stiffness.back() = old.contact_stiffness[q];
        if (q + 1 < static_cast<std::size_t>(was.node_end)) {
          const auto e = static_cast<std::size_t>(was.element_begin) + (q - static_cast<std::size_t>(was.node_begin));
          push_element(old.element_gid[e], index, old.rest_length[e], old.strain[e], old.tension[e]);
        }
      }
    } else {
      for (; g < ghosts.size() && ghosts[g].chain == index; ++g) {
        const GhostSheetNode& n = ghosts[g];
        push_node(n.gid, index, Vec2(n.x[0], n.x[1]), Vec2(n.v[0], n.v[1]), n.mass, NodeMotion::free, Vec2::Zero(),
                  0.0);
        const bool next_held = g + 1 < ghosts.size() && ghosts[g + 1].chain == index && ghosts[g + 1].gid == n.gid + 1;
        if (next_held) push_element(n.gid, index, n.next_rest_length, 0.0, 0.0);
      }
    }
    chain.node_end = static_cast<std::int32_t>(s.nodes());
    chain.element_end = static_cast<std::int32_t>(s.elements());
  }
}

}  // namespace

void drop_ghost_pieces(SheetStore& sheets) { set_ghost_pieces(sheets, {}); }

void set_ghost_pieces(SheetStore& sheets, std::vector<GhostSheetNode> nodes) {
  for (const GhostSheetNode& n : nodes)
    if (n.chain < 0 || static_cast<std::size_t>(n.chain) >= sheets.chains.size() ||
        sheets.chains[static_cast<std::size_t>(n.chain)].owned)
      throw std::logic_error("set_ghost_pieces: node " + std::to_string(n.gid) + " names no ghost chain");
  std::sort(nodes.begin(), nodes.end(), [](const GhostSheetNode& a, const GhostSheetNode& b) {
    return a.chain != b.chain ? a.chain < b.chain : a.gid < b.gid;
  });
  const SheetStore old = sheets;
  assemble(sheets, old, nodes);
}

}  // namespace geospar::core
