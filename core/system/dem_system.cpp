// The step of one rank's DEM state, its list rebuild with spatial sorting, and
// its diagnostics.
#include "core/system/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/contact/pair_forces.hpp"
#include "core/diagnostics/exact_sum.hpp"
#include "core/integration/leapfrog.hpp"
#include "core/integration/time_step.hpp"

namespace geospar::core {

double DemSystem::max_disc_radius() const {
  double r = 0.0;
  for (const double ri : discs.radius) r = std::max(r, ri);
  return r;
}

void DemSystem::prepare() {
  if (!(params.skin > 0.0)) throw std::invalid_argument("the Verlet skin must be > 0");
  table.check_complete();
  rebuild();
  compute_forces();
}

void DemSystem::sort_bodies_by_cell() {
  // Counting sort of bodies by the cell of their centroid: neighbours in space become
  // neighbours in memory. Discs follow their bodies.
  const std::size_t nb = bodies.size();
  keys_.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) keys_[k] = grid_.cell_of(bodies.x[k]);
  grid_.bin(keys_);
  const auto sorted = grid_.items();
  order_.assign(sorted.begin(), sorted.end());
  bool identity = true;
  for (std::size_t k = 0; k < nb && identity; ++k) identity = order_[k] == static_cast<std::int32_t>(k);
  if (identity) return;
  bodies.permute(order_, scratch_);
  disc_order_.clear();
  for (std::size_t k = 0; k < nb; ++k) {
    const std::int32_t first = bodies.disc_begin[k];
    bodies.disc_begin[k] = static_cast<std::int32_t>(disc_order_.size());
    for (std::int32_t d = first; d < first + bodies.disc_count[k]; ++d) disc_order_.push_back(d);
  }
  discs.permute(disc_order_, scratch_);
  for (std::size_t k = 0; k < nb; ++k)
    for (std::int32_t d = bodies.disc_begin[k]; d < bodies.disc_begin[k] + bodies.disc_count[k]; ++d)
      discs.body[static_cast<std::size_t>(d)] = static_cast<std::int32_t>(k);
}

void DemSystem::rebuild() {
  builder_.remember_touching(discs, walls, pairs_, wall_pairs_);
  Vec2 lo = Vec2::Constant(0.0);
  Vec2 hi = Vec2::Constant(0.0);
  if (!discs.x.empty()) {
    lo = discs.x.front();
    hi = lo;
    for (const Vec2& x : discs.x) {
      if (!x.allFinite()) throw std::runtime_error("a disc position is not finite (the run diverged)");
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  }
  grid_.cover(lo, hi, 2.0 * max_disc_radius() + params.skin);
  sort_bodies_by_cell();
  keys_.resize(discs.size());
  for (std::size_t i = 0; i < discs.size(); ++i) keys_[i] = grid_.cell_of(discs.x[i]);
  grid_.bin(keys_);
  builder_.build(discs, walls, grid_, params.skin, pairs_, wall_pairs_);
  disc_at_build_ = discs.x;
  wall_at_build_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_at_build_[w] = walls[w].a;
  max_disc_move2_ = 0.0;
  ++builds_;
}

void DemSystem::compute_forces() {
  compute_disc_pair_forces(bodies, discs, table, params.dt, pairs_);
  compute_wall_pair_forces(bodies, discs, walls, table, params.dt, wall_pairs_);
  // Wall resultants: exact sums, so the servo does not depend on summation order.
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].force = Vec2::Zero();
    walls[w].stiffness = 0.0;
    walls[w].contacts = 0;
  }
  auto& sums = wall_sums_;
  sums.assign(3 * walls.size(), ExactSum{});
  for (std::size_t p = 0; p < wall_pairs_.size(); ++p) {
    if (!wall_pairs_.touching[p]) continue;
    const auto w = static_cast<std::size_t>(wall_pairs_.wall[p]);
    sums[3 * w].add(-wall_pairs_.force[p].x());
    sums[3 * w + 1].add(-wall_pairs_.force[p].y());
    sums[3 * w + 2].add(wall_pairs_.kn[p]);
    ++walls[w].contacts;
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].force = Vec2(sums[3 * w].value(), sums[3 * w + 1].value());
    walls[w].stiffness = sums[3 * w + 2].value();
  }
}

void DemSystem::update_walls() {
  for (Wall& wall : walls) {
    if (wall.motion == WallMotion::fixed) continue;
    if (wall.motion == WallMotion::servo) update_servo_velocity(wall, params.dt);
    advance_wall(wall, params.dt);
  }
}

void DemSystem::step() {
  // Rebuild when two discs, or a disc and a wall, may have closed the skin.
  double wall_move = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w) wall_move = std::max(wall_move, (walls[w].a - wall_at_build_[w]).norm());
  const double disc_move = std::sqrt(max_disc_move2_);
  if (2.0 * disc_move >= params.skin || disc_move + wall_move >= params.skin) rebuild();

  compute_forces();
  sum_body_forces(bodies, pairs_, wall_pairs_, params.gravity, params.local_damping, params.dt, bodies.size());
  integrate_bodies(bodies, params.dt, bodies.size());
  max_disc_move2_ = place_discs(bodies, discs, disc_at_build_);
  update_walls();
  ++step_;
  time_ += params.dt;
}

double DemSystem::critical_time_step() const {
  return core::critical_time_step(bodies, discs, pairs_, wall_pairs_, table, bodies.size());
}

Diagnostics DemSystem::diagnostics() const {
  Diagnostics d;
  ExactSum energy;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    energy.add(0.5 * bodies.mass[k] * bodies.v[k].squaredNorm());
    energy.add(0.5 * bodies.inertia[k] * bodies.omega[k] * bodies.omega[k]);
  }
  d.kinetic_energy = energy.value();
  ExactSum elastic;
  auto add_elastic = [&](const ContactParams& c, double overlap, const Vec2& shear) {
    if (overlap > 0.0) elastic.add(0.5 * c.kn * overlap * overlap);
    if (c.ks > 0.0) elastic.add(0.5 * shear.squaredNorm() / c.ks);
  };
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const auto i = static_cast<std::size_t>(pairs_.a[p]);
    const auto j = static_cast<std::size_t>(pairs_.b[p]);
    const double overlap = discs.radius[i] + discs.radius[j] - (discs.x[j] - discs.x[i]).norm();
    add_elastic(table(discs.material[i], discs.material[j]), overlap, pairs_.history[p].shear);
  }
  for (std::size_t p = 0; p < wall_pairs_.size(); ++p) {
    const auto i = static_cast<std::size_t>(wall_pairs_.disc[p]);
    const Wall& wall = walls[static_cast<std::size_t>(wall_pairs_.wall[p])];
    const double overlap = wall_contact_geometry(wall, discs.x[i], discs.radius[i]).overlap;
    add_elastic(table(wall.material, discs.material[i]), overlap, wall_pairs_.history[p].shear);
  }
  d.elastic_energy = elastic.value();
  for (const auto t : pairs_.touching) d.disc_contacts += t;
  for (const auto t : wall_pairs_.touching) d.wall_contacts += t;
  d.contacts_per_disc = discs.size() ? 2.0 * static_cast<double>(d.disc_contacts) / static_cast<double>(discs.size()) : 0.0;
  return d;
}

}  // namespace geospar::core
