// Element tensions, node forces and the node leap-frog.
#include "core/sheets/element_forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace geospar::core {

namespace {

// Unit vector from the element's first node to its second (zero for a collapsed element).
Vec2 element_direction(const SheetStore& s, std::size_t e) {
  const auto q = static_cast<std::size_t>(s.element_node[e]);
  const Vec2 d = s.x[q + 1] - s.x[q];
  const double l = d.norm();
  return l > 0.0 ? Vec2(d / l) : Vec2(Vec2::Zero());
}

double damped(double f, double v, double alpha) {
  return f - alpha * std::abs(f) * (v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0));
}

}  // namespace

void update_element_tensions(SheetStore& s) {
  for (std::size_t e = 0; e < s.elements(); ++e) {
    const auto q = static_cast<std::size_t>(s.element_node[e]);
    const double l = (s.x[q + 1] - s.x[q]).norm();
    s.strain[e] = (l - s.rest_length[e]) / s.rest_length[e];
    s.tension[e] = std::max(s.chain_of_element(e).stiffness * s.strain[e], 0.0);
  }
}

void sum_node_forces(SheetStore& s, const Vec2& gravity) {
  // Elements in index order: a node gets the element before it, then the one after.
  for (const SheetChain& c : s.chains) {
    if (!c.owned) continue;
    for (auto q = static_cast<std::size_t>(c.node_begin); q < static_cast<std::size_t>(c.node_end); ++q)
      s.force[q] = Vec2::Zero();
    for (auto e = static_cast<std::size_t>(c.element_begin); e < static_cast<std::size_t>(c.element_end); ++e) {
      const auto q = static_cast<std::size_t>(s.element_node[e]);
      const Vec2 pull = s.tension[e] * element_direction(s, e);
      s.force[q] += pull;
      s.force[q + 1] -= pull;
    }
    // The weight is the true mass's: the mass scale slows the nodes, it does not load the soil.
    const Vec2 weight_per_mass = gravity / c.mass_scale;
    for (auto q = static_cast<std::size_t>(c.node_begin); q < static_cast<std::size_t>(c.node_end); ++q)
      s.force[q] = s.force[q] + s.contact_force[q] + s.mass[q] * weight_per_mass;
  }
}

void integrate_nodes(SheetStore& s, double run_alpha, double dt, double time) {
  for (std::size_t q = 0; q < s.nodes(); ++q) {
    const SheetChain& chain = s.chains[static_cast<std::size_t>(s.node_chain[q])];
    if (!chain.owned) continue;
    switch (s.motion[q]) {
      case NodeMotion::free: {
        const double alpha = chain.local_damping.value_or(run_alpha);
        const Vec2 f = s.force[q];
        const Vec2 v_at_t = s.v[q] + 0.5 * dt * f / s.mass[q];
        const Vec2 fd(damped(f.x(), v_at_t.x(), alpha), damped(f.y(), v_at_t.y(), alpha));
        s.v[q] += dt * fd / s.mass[q];
        s.reaction[q] = Vec2::Zero();
        break;
      }
      case NodeMotion::fixed:
      case NodeMotion::held:
        s.v[q] = Vec2::Zero();
        s.reaction[q] = -s.force[q];
        break;
      case NodeMotion::guided:
      case NodeMotion::driven: {
        const bool pulling = s.motion[q] == NodeMotion::driven && time >= s.drive_start[q];
        const Vec2 prescribed = pulling ? s.drive_velocity[q] : Vec2(Vec2::Zero());
        if (!chain.pull_free_across) {
          s.v[q] = prescribed;
          s.reaction[q] = -s.force[q];
          break;
        }
        const Vec2 e = pull_direction(s, q);
        const Vec2 n(-e.y(), e.x());
        const double f_across = s.force[q].dot(n);
        double v_across = s.v[q].dot(n);
        const double v_at_t = v_across + 0.5 * dt * f_across / s.mass[q];
        v_across += dt * damped(f_across, v_at_t, chain.local_damping.value_or(run_alpha)) / s.mass[q];
        s.v[q] = prescribed + v_across * n;
        s.reaction[q] = -s.force[q].dot(e) * e;
        break;
      }
    }
    s.x[q] += dt * s.v[q];
  }
}

int release_held_nodes(SheetStore& s) {
  int released = 0;
  for (std::size_t q = 0; q < s.nodes(); ++q) {
    const SheetChain& chain = s.chains[static_cast<std::size_t>(s.node_chain[q])];
    if (!chain.owned) continue;
    if (s.motion[q] == NodeMotion::held) {
      s.motion[q] = NodeMotion::free;
      ++released;
    } else if (chain.pull_free_across && s.motion[q] == NodeMotion::fixed && s.drive_velocity[q] != Vec2::Zero()) {
      s.motion[q] = NodeMotion::guided;
    }
  }
  return released;
}

int release_laid_nodes_over(SheetStore& s, const Polygon& deposit, double level) {
  int released = 0;
  for (std::size_t q = 0; q < s.nodes(); ++q) {
    const SheetChain& chain = s.chains[static_cast<std::size_t>(s.node_chain[q])];
    if (chain.owned && chain.laid && s.motion[q] == NodeMotion::held && s.x[q].y() >= level &&
        polygon_contains(deposit, Vec2(s.x[q].x(), level))) {
      s.motion[q] = NodeMotion::free;
      ++released;
    }
  }
  return released;
}

int start_pulls(SheetStore& s, double time) {
  release_held_nodes(s);
  int armed = 0;
  for (std::size_t q = 0; q < s.nodes(); ++q)
    if (s.chains[static_cast<std::size_t>(s.node_chain[q])].owned &&
        (s.motion[q] == NodeMotion::fixed || s.motion[q] == NodeMotion::guided) &&
        s.drive_velocity[q] != Vec2::Zero()) {
      s.motion[q] = NodeMotion::driven;
      s.drive_start[q] += time;
      ++armed;
    }
  return armed;
}

Vec2 pull_direction(const SheetStore& s, std::size_t q) {
  const double speed = s.drive_velocity[q].norm();
  return speed > 0.0 ? Vec2(s.drive_velocity[q] / speed) : Vec2(Vec2::Zero());
}

double pull_tension(const SheetStore& s, std::size_t q) { return s.reaction[q].dot(pull_direction(s, q)); }

double node_critical_time_step(const SheetStore& s, std::size_t chain, double contact_kn) {
  double dt = std::numeric_limits<double>::infinity();
  const SheetChain& c = s.chains[chain];
  if (c.owned)
    for (std::int32_t n = c.node_begin; n < c.node_end; ++n) {
      const auto q = static_cast<std::size_t>(n);
      if (s.motion[q] == NodeMotion::fixed || (s.motion[q] == NodeMotion::driven && !c.pull_free_across)) continue;
      double k = std::max(s.contact_stiffness[q], contact_kn);
      if (n > c.node_begin)
        k += c.stiffness / s.rest_length[static_cast<std::size_t>(c.element_begin + n - 1 - c.node_begin)];
      if (n + 1 < c.node_end)
        k += c.stiffness / s.rest_length[static_cast<std::size_t>(c.element_begin + n - c.node_begin)];
      if (k > 0.0) dt = std::min(dt, std::sqrt(s.mass[q] / k));
    }
  return dt;
}

SheetReadout read_sheet(const SheetStore& s, std::size_t chain) {
  const SheetChain& c = s.chains[chain];
  if (!c.owned) throw std::logic_error("read_sheet: sheet '" + c.name + "' is not owned by this rank");
  auto head = static_cast<std::size_t>(c.node_begin);
  for (auto q = head; q < static_cast<std::size_t>(c.node_end); ++q)
    if (s.drive_velocity[q] != Vec2::Zero()) {
      head = q;
      break;
    }
  SheetReadout r;
  r.pull_tension = pull_tension(s, head);
  r.head_x = s.x[head].x();
  r.head_y = s.x[head].y();
  for (auto e = static_cast<std::size_t>(c.element_begin); e < static_cast<std::size_t>(c.element_end); ++e)
    r.max_tension = std::max(r.max_tension, s.tension[e]);
  // The head's element: the one it starts, or for the chain's last node the one it ends.
  const std::size_t head_element = static_cast<std::size_t>(c.element_begin) +
                                   (head - static_cast<std::size_t>(c.node_begin)) -
                                   (head + 1 == static_cast<std::size_t>(c.node_end) ? 1 : 0);
  r.head_element_tension = s.tension[head_element];
  const Vec2 along = pull_direction(s, head);
  for (auto q = static_cast<std::size_t>(c.node_begin); q < static_cast<std::size_t>(c.node_end); ++q)
    r.interface_resistance -= s.contact_force[q].dot(along);
  return r;
}

}  // namespace geospar::core
