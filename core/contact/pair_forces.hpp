// Evaluates the contact law on the Verlet lists: each owned disc sums its row of disc
// partners in gid order (one thread per disc: no two threads write one entry, so any
// thread count gives the same bits), each wall pair its own entry. Separated pairs
// without an intact bond get zero force and lose their history. The kernels read disc
// arrays only (position, radius, velocity, ω, material) and the pair's dashpots.
#pragma once

#include <cmath>
#include <span>

#include "core/contact/contact_table.hpp"
#include "core/contact/linear_law.hpp"
#include "core/grid/contact_pairs.hpp"

namespace geospar::core {

// The state of one disc that a contact reads: its centre, velocity, ω and radius.
struct DiscKinematics {
  Vec2 x;         // m
  Vec2 v;         // m/s
  double omega;   // rad/s
  double radius;  // m
};

// One disc pair's contact this step, on b (a receives −force).
struct DiscPairContact {
  Vec2 force;             // N/m
  double torque_a = 0.0;  // on a about its centre, N·m/m
  double torque_b = 0.0;  // on b about its centre, N·m/m
  bool touching = false;  // overlapping or bonded
};

// The linear law (linear_law.hpp) of a disc pair, evaluated from a's side: n from a to
// b, t = ẑ×n, the contact point in the middle of the overlap (at arm_a·n from a's centre,
// −arm_b·n from b's, arm = r − δn/2), v_rel = v_b − v_a − (ω_a·arm_a + ω_b·arm_b)·t.
// One square root and one division. Exactly antisymmetric: evaluated from b's side (a
// and b swapped) it gives −force, the torques swapped and the same history, bit for bit.
// A pair apart without an intact bond (or whose bond breaks apart) is not touching: no
// force, and its history is reset.
inline DiscPairContact disc_pair_contact(const ContactParams& params, const PairDashpots& dashpots, double dt,
                                         const DiscKinematics& a, const DiscKinematics& b, ContactHistory& history) {
  const double gap_x = b.x.x() - a.x.x();
  const double gap_y = b.x.y() - a.x.y();
  const double rsum = a.radius + b.radius;
  const double dist2 = gap_x * gap_x + gap_y * gap_y;
  if (dist2 >= rsum * rsum && history.bond != BondState::intact) {
    history = ContactHistory{};
    return {Vec2::Zero()};
  }
  const double dist = std::sqrt(dist2);
  const double inverse_dist = 1.0 / dist;
  const double nx = gap_x * inverse_dist;
  const double ny = gap_y * inverse_dist;
  const double tx = -ny;
  const double ty = nx;
  const double overlap = rsum - dist;
  const double arm_a = a.radius - 0.5 * overlap;
  const double arm_b = b.radius - 0.5 * overlap;
  const double dvx = b.v.x() - a.v.x();
  const double dvy = b.v.y() - a.v.y();
  const double vn = dvx * nx + dvy * ny;
  const double vt = (dvx * tx + dvy * ty) - (a.omega * arm_a + b.omega * arm_b);
  const double bond_size = 2.0 * (a.radius < b.radius ? a.radius : b.radius);
  const ContactForce f = linear_contact(params, dashpots, overlap, vn, vt, dt, bond_size, history);
  const bool bonded = history.bond == BondState::intact;
  // A bond broken while apart leaves a separated pair: it forgets its history.
  if (!(overlap > 0.0) && !bonded) history = ContactHistory{};
  // About each disc's centre: arm·n × (∓F) = −arm·Ft for both.
  return {Vec2(f.normal * nx + f.tangential * tx, f.normal * ny + f.tangential * ty), -arm_a * f.tangential,
          -arm_b * f.tangential, overlap > 0.0 || bonded};
}

// Each entry's dashpot coefficients from its masses (m_eff = mi·mj/(mi + mj) for a disc
// pair, the body's mass for a wall pair) and the table: after a list build, and
// whenever a mass or the table changes.
void set_pair_dashpots(const BodyStore& bodies, const DiscStore& discs, const WallStore& walls,
                       const ContactTable& table, DiscRows& rows, WallPairs& wall_pairs);

// How a row is evaluated: one entry at a time, or eight (AVX-512) or four (AVX2) lanes at
// a time, where the build targets the instructions. All give the same bits: every lane computes what the scalar
// law computes, in the same order of operations, and a row is summed in its order
// (partner gid) from +0, an entry apart adding +0. A sum from +0 is never −0 (in
// round-to-nearest only −0 + −0 is), so an added +0 changes no bit: the sum is that of
// the touching entries alone, whatever candidates the last list build put beside them
// (a resumed run builds its lists at another step).
enum class RowKernel { scalar, avx2, avx512 };
RowKernel best_row_kernel();  // the widest the build targets

// The rows of the owned discs `which` (the interior discs, or those with a ghost
// partner): rows.force and rows.torque of each, its entries' histories and touching flags.
void compute_disc_row_forces(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows,
                             std::span<const std::int32_t> which, RowKernel kernel = best_row_kernel());

// Walls have infinite mass; their velocity enters v_rel.
void compute_wall_pair_forces(const DiscStore& discs, const WallStore& walls, const ContactTable& table, double dt,
                              WallPairs& pairs);

}  // namespace geospar::core
