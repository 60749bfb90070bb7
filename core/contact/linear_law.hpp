// The linear contact law (DESIGN §2.2; Cundall & Strack 1979; LAMMPS gran/hooke/history)
// with local cohesion (DESIGN §2.3; the paper's eq. 4), in its 2D scalar form: with n
// the unit normal from a to b and t = ẑ×n, every force is a scalar along n or t.
//   normal      Fn = kn·δn − cn·vn                 (compression positive)
//               cn = m_eff·γn, or 2·ζn·√(kn·m_eff) when the pair gives a damping ratio
//               ζn (restitution e^(−πζn/√(1−ζn²)) at any grain size)
//   tangential  Fs ← Fs − ks·vt·dt  (incremental; Fs the stored elastic shear force along
//               t: the tangent turns with n and carries Fs with it, as the rotation of a
//               stored vector into the new tangent line does for turns below 90°)
//               Ft = Fs − ct·vt,  ct = m_eff·γt
//   Coulomb     |Ft| ≤ tan μ · max(Fn, 0); on slip Ft is set onto the limit (its sign
//               kept) and the stored Fs is reset to Ft + ct·vt (as LAMMPS).
//   bonded      while the bond holds (the pair's criterion, bond_models.hpp, with
//               Rn = Cn·d, Rs = Cs·d, d = min(di, dj)) Fn may be tensile (δn < 0) and
//               there is no Coulomb slip; the step the criterion fails the bond breaks
//               for good and the step's force is the unbonded one (no tension).
// vn = v_rel·n and vt = v_rel·t, v_rel the velocity of b's contact point relative to
// a's. The force on b is Fn·n + Ft·t, on a its negation.
// Exact antisymmetry: δn, vn, vt, cn, ct and Fs are the same bits from either side of a
// disc pair (n and t change sign, a product of two negated factors is exact, sums are
// commutative; no contraction, -ffp-contract=off), so Fn and Ft are too, and the two
// evaluations of a pair give forces that are each other's negation bit for bit.
// Stateless: geometry, relative velocity and last step's history in; forces and the
// new history out. Pre: δn > 0 or the bond is intact (the caller skips other
// separated pairs and resets their history). It does not clamp a tensile damped
// normal force (as LAMMPS gran/hooke, so spring–dashpot restitution is the analytic one).
#pragma once

#include <cmath>

#include "core/contact/contact_history.hpp"
#include "core/contact/contact_params.hpp"

namespace geospar::core {

// A pair's dashpot coefficients, N·s/m per m: fixed while the pair's masses are.
struct PairDashpots {
  double normal = 0.0;      // cn
  double tangential = 0.0;  // ct
};

// m_eff: the pair's effective mass, kg/m (the body's for a wall contact).
inline PairDashpots pair_dashpots(const ContactParams& p, double m_eff) {
  return {p.damping_ratio_n > 0.0 ? 2.0 * p.damping_ratio_n * std::sqrt(p.kn * m_eff) : m_eff * p.gamma_n,
          m_eff * p.gamma_t};
}

struct ContactForce {
  double normal;      // Fn along n on b, N/m
  double tangential;  // Ft along t on b, N/m
};

// overlap: δn. vn, vt: the relative velocity of the contact points along n and t.
// bond_size: min(di, dj), m (used only by an intact bond). history: in: last step's;
// out: this step's.
inline ContactForce linear_contact(const ContactParams& p, const PairDashpots& c, double overlap, double vn, double vt,
                                   double dt, double bond_size, ContactHistory& history) {
  const double fn = p.kn * overlap - c.normal * vn;
  double& shear = history.shear;
  shear -= p.ks * dt * vt;
  double ft = shear - c.tangential * vt;
  if (history.bond == BondState::intact) {
    if (p.bond_holds(fn, std::abs(ft), p.cohesion_n * bond_size, p.cohesion_s * bond_size, p.tan_friction))
      return {fn, ft};
    history.bond = BondState::broken;
    if (!(overlap > 0.0)) {  // broken while apart: the contact is gone
      shear = 0.0;
      return {0.0, 0.0};
    }
  }
  const double limit = p.tan_friction * (fn > 0.0 ? fn : 0.0);
  if (std::abs(ft) > limit) {
    ft = std::copysign(limit, ft);
    shear = ft + c.tangential * vt;
  }
  return {fn, ft};
}

}  // namespace geospar::core
