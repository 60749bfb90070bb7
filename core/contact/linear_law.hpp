// The linear contact law (DESIGN §2.2; Cundall & Strack 1979; LAMMPS gran/hooke/history):
//   normal      Fn = kn·δn − m_eff·γn·vn                       (compression positive)
//   tangential  Fs ← rot(Fs) − ks·vt·dt  (incremental, Fs the stored elastic shear force)
//               Ft = Fs − m_eff·γt·vt
//   Coulomb     |Ft| ≤ tan μ · max(Fn, 0); on slip Ft is scaled onto the limit and the
//               stored Fs is reset to Ft + m_eff·γt·vt (as LAMMPS).
// Stateless: geometry, relative velocity and last step's history in; force and the
// new history out. Pre: δn > 0 (the caller skips separated pairs and resets their
// history). It does not clamp a tensile damped normal force (as LAMMPS gran/hooke,
// so spring–dashpot restitution is the analytic one) and knows nothing of bonds.
#pragma once

#include <cmath>

#include "core/contact/contact_params.hpp"
#include "core/storage/vec2.hpp"

namespace geospar::core {

struct ContactForce {
  Vec2 force;     // on partner b (a receives −force), N/m
  double normal;  // scalar normal force Fn, N/m
};

// n: unit normal from a to b. overlap: δn > 0. v_rel: velocity of b's contact point
// relative to a's. shear: in: last step's stored shear force on b; out: this step's.
inline ContactForce linear_contact(const ContactParams& p, const Vec2& n, double overlap, const Vec2& v_rel,
                                   double m_eff, double dt, Vec2& shear) {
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
  const double fn = p.kn * overlap - m_eff * p.gamma_n * vn;
  shear -= p.ks * dt * vt;
  Vec2 ft = shear - m_eff * p.gamma_t * vt;
  const double limit = p.tan_friction * (fn > 0.0 ? fn : 0.0);
  const double ft2 = ft.squaredNorm();
  if (ft2 > limit * limit) {
    ft *= limit / std::sqrt(ft2);
    shear = ft + m_eff * p.gamma_t * vt;
  }
  return {fn * n + ft, fn};
}

}  // namespace geospar::core
