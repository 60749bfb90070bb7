// The physics phases of one rank's DEM state: list builds with spatial sorting,
// contact forces, integration, and this rank's share of the diagnostics.
#include "core/system/system_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/contact/pair_forces.hpp"
#include "core/integration/leapfrog.hpp"
#include "core/integration/time_step.hpp"
#include "core/sheets/element_forces.hpp"
#include "core/storage/rigid_layout.hpp"

namespace geospar::core {

namespace {

// Bounding box of the disc centres; throws when one is not finite.
void disc_bounds(const DiscStore& discs, Vec2& lo, Vec2& hi) {
  lo = hi = Vec2::Zero();
  if (discs.x.empty()) return;
  lo = hi = discs.x.front();
  for (std::size_t i = 0; i < discs.size(); ++i) {
    const Vec2& x = discs.x[i];
    if (!x.allFinite())
      throw std::runtime_error("disc " + std::to_string(discs.gid[i]) +
                               " has a non-finite position (the run diverged)");
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
}

// Whether the sorted order (order[k]: the body that belongs at place k) is far enough
// from the storage order to pay for a permutation: more than 1/64 of the bodies sit
// more than `near` places from their sorted place. A body that crossed into a
// neighbouring row of cells moves about a row's worth of places, and its partners are
// read from the three rows of the cell stencil anyway: the caller passes two rows'
// worth. Bodies added at the end (migration, deposition) or mixed by a flow are moved.
bool worth_reordering(std::span<const std::int32_t> order, std::ptrdiff_t near) {
  std::size_t far = 0;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (std::abs(static_cast<std::ptrdiff_t>(order[k]) - static_cast<std::ptrdiff_t>(k)) > near) ++far;
  return far > order.size() / 64;
}

}  // namespace

Diagnostics finish_diagnostics(const DiagnosticSums& sums, std::int64_t bonds_created) {
  using S = DiagnosticSums;
  Diagnostics d;
  d.kinetic_energy = sums.exact[S::kinetic_energy].value();
  d.elastic_energy = sums.exact[S::elastic_energy].value();
  d.disc_contacts = sums.count[S::disc_contacts];
  d.wall_contacts = sums.count[S::wall_contacts];
  d.sheet_contacts = sums.count[S::sheet_contacts];
  d.discs = sums.count[S::discs];
  d.bodies = sums.count[S::bodies];
  const auto contacts = static_cast<double>(2 * d.disc_contacts);
  d.contacts_per_disc = d.discs ? contacts / static_cast<double>(d.discs) : 0.0;
  d.coordination = d.bodies ? contacts / static_cast<double>(d.bodies) : 0.0;
  const std::int64_t touching = d.disc_contacts + d.wall_contacts + d.sheet_contacts;
  const double mean_contact_force =
      touching ? sums.exact[S::contact_force].value() / static_cast<double>(touching) : 0.0;
  const double mean_unbalance = d.bodies ? sums.exact[S::body_unbalance].value() / static_cast<double>(d.bodies) : 0.0;
  d.unbalanced_force =
      mean_contact_force > 0.0 ? mean_unbalance / mean_contact_force : std::numeric_limits<double>::infinity();
  d.bonds_intact = sums.count[S::bonds_intact];
  d.bonds_broken = bonds_created - d.bonds_intact;
  d.sheets = sums.sheets;
  d.interfaces.resize(sums.interface_normal.size());
  for (std::size_t c = 0; c < d.interfaces.size(); ++c) {
    d.interfaces[c].normal_force = sums.interface_normal[c].value();
    const std::int64_t n = sums.interface_contacts[c];
    d.interfaces[c].sliding_fraction =
        n ? static_cast<double>(sums.interface_sliding[c]) / static_cast<double>(n) : 0.0;
  }
  return d;
}

void check_bond_gap(double max_break_gap, double skin) {
  if (max_break_gap < 0.5 * skin) return;
  char msg[256];
  std::snprintf(msg, sizeof msg,
                "a bond can stretch to %.4g m before it breaks (Rn/kn), which is not below half the Verlet skin "
                "(%.4g m): raise physics.skin above %.4g m",
                max_break_gap, skin, 2.0 * max_break_gap);
  throw std::invalid_argument(msg);
}

double SystemState::max_disc_radius() const {
  double r = 0.0;
  for (const double ri : discs.radius) r = std::max(r, ri);
  return r;
}

double SystemState::max_disc_move() const { return std::sqrt(max_disc_move2_) + growth_move_; }

std::int64_t SystemState::farthest_moved_disc() const {
  std::int64_t gid = -1;
  double farthest = -1.0;
  for (std::size_t i = 0; i < owned_discs() && i < disc_at_build_.size(); ++i) {
    const double d2 = (discs.x[i] - disc_at_build_[i]).squaredNorm();
    if (!(d2 <= farthest)) {  // also picks a NaN
      farthest = d2;
      gid = discs.gid[i];
    }
  }
  return gid;
}

double SystemState::max_wall_move() const {
  double move = 0.0;
  for (std::size_t w = 0; w < walls.size() && w < wall_at_build_.size(); ++w)
    move = std::max(move, (walls[w].a - wall_at_build_[w]).norm());
  for (std::size_t q = 0; q < sheets.nodes() && q < node_at_build_.size(); ++q)
    move = std::max(move, (sheets.x[q] - node_at_build_[q]).norm());
  return move;
}

void SystemState::remember_contacts() {
  builder_.remember_touching(discs, walls, rows_, wall_pairs_);
  sheet_builder_.remember(discs, sheets, sheet_pairs_);
}

void SystemState::drop_ghosts() {
  const std::size_t owned = owned_discs();
  bodies.resize(owned_bodies);
  discs.resize(owned);
}

void SystemState::sort_owned_bodies() {
  // Counting sort of owned bodies by the cell of their centroid: neighbours in space
  // become neighbours in memory. Discs follow their bodies. Results do not depend on
  // the storage order (forces are summed by partner gid), so the permutation, which
  // moves every field of every body, is skipped while the stores are nearly sorted.
  if (bodies.size() != owned_bodies) throw std::logic_error("sort_owned_bodies: drop the ghosts first");
  Vec2 lo, hi;
  disc_bounds(discs, lo, hi);
  grid_.cover(lo, hi, 2.0 * max_disc_radius() + params.skin);
  const std::size_t nb = bodies.size();
  keys_.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) keys_[k] = grid_.cell_of(bodies.x[k]);
  grid_.bin(keys_);
  const std::span<const std::int32_t> sorted = grid_.items();  // the body that belongs at each place
  const auto two_rows = static_cast<std::ptrdiff_t>(2 * nb / static_cast<std::size_t>(grid_.ny()));
  if (!worth_reordering(sorted, std::max<std::ptrdiff_t>(two_rows, 64))) return;
  reorder_bodies(bodies, discs, sorted, disc_order_, scratch_);
}

void SystemState::refresh_pair_dashpots() { set_pair_dashpots(bodies, discs, walls, table, rows_, wall_pairs_); }

void SystemState::build_lists() {
  // Every disc placed from its body (a set-up's, a cut body's, a resumed state's): the
  // kernels read disc positions and velocities only.
  place_discs(bodies, discs, 0, bodies.size());
  Vec2 lo, hi;
  disc_bounds(discs, lo, hi);
  grid_.cover(lo, hi, 2.0 * max_disc_radius() + params.skin);
  keys_.resize(discs.size());
  for (std::size_t i = 0; i < discs.size(); ++i) keys_[i] = grid_.cell_of(discs.x[i]);
  grid_.bin(keys_);
  builder_.build(discs, owned_discs(), walls, grid_, params.skin, rows_, wall_pairs_);
  refresh_pair_dashpots();
  disc_at_build_ = discs.x;
  wall_at_build_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_at_build_[w] = walls[w].a;
  sheet_builder_.build(discs, owned_discs(), sheets, grid_, params.skin, sheet_pairs_);
  node_at_build_ = sheets.x;
  max_disc_move2_ = 0.0;
  growth_move_ = 0.0;
  ++builds_;
}

void SystemState::compute_interior_forces() {
  compute_disc_row_forces(discs, table, params.dt, rows_, rows_.interior_discs, params.row_kernel);
  compute_wall_pair_forces(discs, walls, table, params.dt, wall_pairs_);
  node_sums_.assign(node_sum_count * sheets.nodes(), ExactSum{});
  compute_sheet_pair_forces(bodies, discs, sheets, table, params.dt, sheet_pairs_, node_sums_);
}

void SystemState::compute_ghost_forces() {
  compute_disc_row_forces(discs, table, params.dt, rows_, rows_.boundary_discs, params.row_kernel);
}

void SystemState::wall_partial_sums(std::vector<ExactSum>& sums) const {
  sums.assign(wall_sum_count * walls.size(), ExactSum{});
  for (std::size_t p = 0; p < wall_pairs_.size(); ++p) {
    if (!wall_pairs_.touching[p]) continue;
    ExactSum* wall = &sums[wall_sum_count * static_cast<std::size_t>(wall_pairs_.wall[p])];
    wall[0].add(-wall_pairs_.force[p].x());
    wall[1].add(-wall_pairs_.force[p].y());
    wall[2].add(wall_pairs_.kn[p]);
    wall[3].add(1.0);
  }
}

void SystemState::set_wall_sums(std::span<const ExactSum> sums) {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const ExactSum* wall = &sums[wall_sum_count * w];
    walls[w].force = Vec2(wall[0].value(), wall[1].value());
    walls[w].stiffness = wall[2].value();
    walls[w].contacts = static_cast<int>(wall[3].value());
  }
}

void SystemState::set_sheet_sums(std::span<const ExactSum> sums) {
  for (std::size_t q = 0; q < sheets.nodes(); ++q) {
    const ExactSum* node = &sums[node_sum_count * q];
    sheets.contact_force[q] = Vec2(node[0].value(), node[1].value());
    sheets.contact_stiffness[q] = node[2].value();
  }
}

void SystemState::integrate_owned() {
  max_disc_move2_ = advance_bodies(bodies, discs, rows_, wall_pairs_, sheet_pairs_, params.gravity,
                                   params.local_damping, params.dt, owned_bodies, disc_at_build_);
  if (sheets.nodes() == 0) return;
  update_element_tensions(sheets);
  sum_node_forces(sheets, params.gravity);
  integrate_nodes(sheets, params.local_damping, params.dt, time_);
}

void SystemState::place_ghost_discs() { place_discs(bodies, discs, owned_bodies, bodies.size()); }

void SystemState::move_walls() {
  for (Wall& wall : walls) {
    if (wall.motion == WallMotion::fixed) continue;
    if (wall.motion == WallMotion::servo) update_servo_velocity(wall, params.dt);
    advance_wall(wall, params.dt);
  }
  update_spanned_lengths(walls);
}

void SystemState::advance_clock() {
  ++step_;
  time_ += params.dt;
}

double SystemState::critical_time_step() const {
  double dt = core::critical_time_step(bodies, discs, rows_, wall_pairs_, sheet_pairs_, table, owned_bodies);
  for (std::size_t c = 0; c < sheets.chains.size(); ++c) {
    const int material = sheets.chains[c].material;
    double stiffest = 0.0;  // the stiffest grain contact this sheet can form
    for (int m = 0; m < table.count(); ++m)
      if (table.has_pair(material, m)) stiffest = std::max(stiffest, table(material, m).kn);
    dt = std::min(dt, node_critical_time_step(sheets, c, stiffest));
  }
  return dt;
}

DiagnosticSums SystemState::diagnostic_sums() const {
  using S = DiagnosticSums;
  DiagnosticSums d;
  for (std::size_t k = 0; k < owned_bodies; ++k) {
    d.exact[S::kinetic_energy].add(0.5 * bodies.mass[k] * bodies.v[k].squaredNorm());
    d.exact[S::kinetic_energy].add(0.5 * bodies.inertia[k] * bodies.omega[k] * bodies.omega[k]);
    Vec2 f;
    double t;
    body_contact_resultant(bodies, discs, rows_, wall_pairs_, sheet_pairs_, k, f, t);
    d.exact[S::body_unbalance].add((f + bodies.mass[k] * params.gravity).norm());
  }
  const std::size_t owned = owned_discs();
  d.count[S::discs] = static_cast<std::int64_t>(owned);
  d.count[S::bodies] = static_cast<std::int64_t>(owned_bodies);
  // A bonded pair apart stores ½kn·δ² too (δ < 0: tension).
  auto add_elastic = [&](const ContactParams& c, double overlap, const ContactHistory& h) {
    if (overlap > 0.0 || h.bond == BondState::intact) d.exact[S::elastic_energy].add(0.5 * c.kn * overlap * overlap);
    if (c.ks > 0.0) d.exact[S::elastic_energy].add(0.5 * h.shear * h.shear / c.ks);
  };
  // Each contact once, in the row of its lower-gid disc (owned here). Its force
  // magnitude is that of the law at the current positions and velocities from its
  // history (the forces the next step starts from; rows keep no per-entry force).
  for (std::size_t i = 0; i < rows_.discs(); ++i) {
    const DiscKinematics self{discs.x[i], discs.v[i], discs.omega[i], discs.radius[i]};
    for (auto e = static_cast<std::size_t>(rows_.begin[i]); e < static_cast<std::size_t>(rows_.begin[i + 1]); ++e) {
      const auto j = static_cast<std::size_t>(rows_.partner[e]);
      if (discs.gid[j] < discs.gid[i]) continue;
      d.count[S::disc_contacts] += rows_.touching[e];
      d.count[S::bonds_intact] += rows_.history[e].bond == BondState::intact;
      const ContactParams& c = table(discs.material[i], discs.material[j]);
      if (rows_.touching[e]) {
        ContactHistory trial = rows_.history[e];
        const DiscKinematics partner{discs.x[j], discs.v[j], discs.omega[j], discs.radius[j]};
        d.exact[S::contact_force].add(
            disc_pair_contact(c, rows_.dashpots[e], params.dt, self, partner, trial).force.norm());
      }
      const double overlap = discs.radius[i] + discs.radius[j] - (discs.x[j] - discs.x[i]).norm();
      add_elastic(c, overlap, rows_.history[e]);
    }
  }
  const std::size_t chains = sheets.chains.size();
  d.interface_normal.assign(chains, ExactSum{});
  d.interface_contacts.assign(chains, 0);
  d.interface_sliding.assign(chains, 0);
  for (std::size_t p = 0; p < sheet_pairs_.size(); ++p) {
    if (!sheet_pairs_.touching[p]) continue;
    const auto e = static_cast<std::size_t>(sheet_pairs_.element[p]);
    ++d.count[S::sheet_contacts];
    const Vec2& f = sheet_pairs_.force[p];
    d.exact[S::contact_force].add(f.norm());
    const ContactParams& c =
        table(sheets.chain_of_element(e).material, discs.material[static_cast<std::size_t>(sheet_pairs_.disc[p])]);
    add_elastic(c, sheet_pairs_.geometry[p].overlap, sheet_pairs_.history[p]);
    // Fn = f·n, Ft = f − Fn·n (the law's split; f is the force on the disc).
    const auto chain = static_cast<std::size_t>(sheets.element_chain[e]);
    const double fn = f.dot(sheet_pairs_.geometry[p].normal);
    const double ft = (f - fn * sheet_pairs_.geometry[p].normal).norm();
    d.interface_normal[chain].add(fn);
    ++d.interface_contacts[chain];
    d.interface_sliding[chain] += fn > 0.0 && ft >= (1.0 - 1e-9) * c.tan_friction * fn;
  }
  constexpr double none = -std::numeric_limits<double>::infinity();
  d.sheets.assign(sheets.chains.size(), SheetReadout{none, none, none, none, none, none});
  for (std::size_t c = 0; c < sheets.chains.size(); ++c) {
    const SheetChain& chain = sheets.chains[c];
    if (!chain.owned) continue;
    d.sheets[c] = read_sheet(sheets, c);
    for (auto q = static_cast<std::size_t>(chain.node_begin); q < static_cast<std::size_t>(chain.node_end); ++q)
      d.exact[S::kinetic_energy].add(0.5 * sheets.mass[q] * sheets.v[q].squaredNorm());
    for (auto e = static_cast<std::size_t>(chain.element_begin); e < static_cast<std::size_t>(chain.element_end); ++e)
      d.exact[S::elastic_energy].add(0.5 * sheets.tension[e] * sheets.strain[e] * sheets.rest_length[e]);  // ½·J·ε²·l0
  }
  for (std::size_t p = 0; p < wall_pairs_.size(); ++p) {
    const auto i = static_cast<std::size_t>(wall_pairs_.disc[p]);
    const Wall& wall = walls[static_cast<std::size_t>(wall_pairs_.wall[p])];
    d.count[S::wall_contacts] += wall_pairs_.touching[p];
    if (wall_pairs_.touching[p]) d.exact[S::contact_force].add(wall_pairs_.force[p].norm());
    const double overlap = wall_contact_geometry(wall, discs.x[i], discs.radius[i]).overlap;
    add_elastic(table(wall.material, discs.material[i]), overlap, wall_pairs_.history[p]);
  }
  return d;
}

BondActivation SystemState::mark_bonds() {
  // Both rows of a contact of two owned discs, and the owned side of one with a ghost,
  // are marked alike (every rank holding the pair marks it); the count is this rank's
  // share: contacts whose lower-gid disc is owned here.
  BondActivation made;
  for (std::size_t i = 0; i < rows_.discs(); ++i)
    for (auto e = static_cast<std::size_t>(rows_.begin[i]); e < static_cast<std::size_t>(rows_.begin[i + 1]); ++e) {
      if (!rows_.touching[e] || rows_.history[e].bond != BondState::none) continue;
      const auto j = static_cast<std::size_t>(rows_.partner[e]);
      const ContactParams& c = table(discs.material[i], discs.material[j]);
      if (!c.cohesive()) continue;
      rows_.history[e].bond = BondState::intact;
      if (discs.gid[j] < discs.gid[i]) continue;
      ++made.bonds;
      const double bond_size = 2.0 * std::min(discs.radius[i], discs.radius[j]);
      made.max_break_gap = std::max(made.max_break_gap, c.cohesion_n * bond_size / c.kn);
    }
  return made;
}

void SystemState::scale_bodies(double factor, std::int64_t gid_first, std::int64_t gid_last) {
  if (!(factor > 0.0)) throw std::invalid_argument("scale_bodies: the factor must be > 0");
  double growth = 0.0;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    if (bodies.gid[k] < gid_first || bodies.gid[k] >= gid_last) continue;
    bodies.mass[k] *= factor * factor;
    bodies.inertia[k] *= factor * factor * factor * factor;
    const auto first = static_cast<std::size_t>(bodies.disc_begin[k]);
    const auto last = first + static_cast<std::size_t>(bodies.disc_count[k]);
    for (std::size_t d = first; d < last; ++d) {
      discs.offset[d] *= factor;
      discs.radius[d] *= factor;
      growth = std::max(growth, std::abs(factor - 1.0) / factor * (discs.offset[d].norm() + discs.radius[d]));
    }
    place_body_discs(bodies, discs, k);
  }
  growth_move_ += growth;
  refresh_pair_dashpots();
}

void SystemState::scale_density(double factor, std::int64_t gid_first, std::int64_t gid_last) {
  if (!(factor > 0.0)) throw std::invalid_argument("scale_density: the factor must be > 0");
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    if (bodies.gid[k] < gid_first || bodies.gid[k] >= gid_last) continue;
    bodies.mass[k] *= factor;
    bodies.inertia[k] *= factor;
  }
  refresh_pair_dashpots();
}

void SystemState::set_disc_material(int material, std::int64_t gid_first, std::int64_t gid_last) {
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    if (bodies.gid[k] < gid_first || bodies.gid[k] >= gid_last) continue;
    const auto first = static_cast<std::size_t>(bodies.disc_begin[k]);
    for (std::size_t d = first; d < first + static_cast<std::size_t>(bodies.disc_count[k]); ++d)
      discs.material[d] = static_cast<std::int32_t>(material);
  }
  refresh_pair_dashpots();
}

}  // namespace geospar::core
