// The linear contact law (DESIGN §2.2; Cundall & Strack 1979; LAMMPS gran/hooke/history)
// with local cohesion (DESIGN §2.3; the paper's eq. 4):
//   normal      Fn = kn·δn − m_eff·γn·vn                       (compression positive)
//               with γn = 2·ζn·√(kn/m_eff) when the pair gives a damping ratio ζn,
//               so m_eff·γn = 2·ζn·√(kn·m_eff) (restitution e^(−πζn/√(1−ζn²)))
//   tangential  Fs ← rot(Fs) − ks·vt·dt  (incremental, Fs the stored elastic shear force)
//               Ft = Fs − m_eff·γt·vt
//   Coulomb     |Ft| ≤ tan μ · max(Fn, 0); on slip Ft is scaled onto the limit and the
//               stored Fs is reset to Ft + m_eff·γt·vt (as LAMMPS).
//   bonded      while the bond holds (the pair's criterion, bond_models.hpp, with
//               Rn = Cn·d, Rs = Cs·d, d = min(di, dj)) Fn may be tensile (δn < 0) and
//               there is no Coulomb slip; the step the criterion fails the bond breaks
//               for good and the step's force is the unbonded one (no tension).
// Stateless: geometry, relative velocity and last step's history in; force and the
// new history out. Pre: δn > 0 or the bond is intact (the caller skips other
// separated pairs and resets their history). It does not clamp a tensile damped
// normal force (as LAMMPS gran/hooke, so spring–dashpot restitution is the analytic one).
#pragma once

#include <cmath>

#include "core/contact/contact_history.hpp"
#include "core/contact/contact_params.hpp"
#include "core/storage/vec2.hpp"

namespace geospar::core {

struct ContactForce {
  Vec2 force;     // on partner b (a receives −force), N/m
  double normal;  // scalar normal force Fn, N/m
};

// n: unit normal from a to b. overlap: δn. v_rel: velocity of b's contact point
// relative to a's. bond_size: min(di, dj), m (used only by an intact bond).
// history: in: last step's; out: this step's.
inline ContactForce linear_contact(const ContactParams& p, const Vec2& n, double overlap, const Vec2& v_rel,
                                   double m_eff, double dt, double bond_size, ContactHistory& history) {
  PackedVec2& shear = history.shear;
  // Rotate the stored shear force into the current tangent line, keeping its magnitude.
  const double along_n = shear.dot(n);
  if (along_n != 0.0) {
    const double magnitude2 = shear.squaredNorm();
    shear -= along_n * n;
    const double projected2 = shear.squaredNorm();
    shear *= projected2 > 0.0 ? std::sqrt(magnitude2 / projected2) : 0.0;
  }
  const double vn = v_rel.dot(n);
  const Vec2 vt = v_rel - vn * n;
  const double normal_dashpot =
      p.damping_ratio_n > 0.0 ? 2.0 * p.damping_ratio_n * std::sqrt(p.kn * m_eff) : m_eff * p.gamma_n;  // m_eff·γn
  const double fn = p.kn * overlap - normal_dashpot * vn;
  shear -= p.ks * dt * vt;
  Vec2 ft = shear - m_eff * p.gamma_t * vt;
  if (history.bond == BondState::intact) {
    if (p.bond_holds(fn, ft.norm(), p.cohesion_n * bond_size, p.cohesion_s * bond_size, p.tan_friction))
      return {fn * n + ft, fn};
    history.bond = BondState::broken;
    if (!(overlap > 0.0)) {  // broken while apart: the contact is gone
      shear = Vec2::Zero();
      return {Vec2::Zero(), 0.0};
    }
  }
  const double limit = p.tan_friction * (fn > 0.0 ? fn : 0.0);
  const double ft2 = ft.squaredNorm();
  if (ft2 > limit * limit) {
    ft *= limit / std::sqrt(ft2);
    shear = ft + m_eff * p.gamma_t * vt;
  }
  return {fn * n + ft, fn};
}

}  // namespace geospar::core
