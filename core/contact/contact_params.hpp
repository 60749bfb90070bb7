// Parameters of the linear contact law for one pair of materials, with the local
// cohesion of the pair (DESIGN §2.2, §2.3).
#pragma once

namespace geospar::core {

// A bond's breakage criterion: true while the bond holds. fn: normal force
// (compression positive), ft: |tangential force|, rn, rs: the bond's strengths,
// tan_friction: the pair's tan μ. Chosen by keyword in bond_models.hpp.
using BondCriterion = bool (*)(double fn, double ft, double rn, double rs, double tan_friction);

bool bond_holds_strength(double fn, double ft, double rn, double rs, double tan_friction);

struct ContactParams {
  double kn = 0.0;            // normal stiffness, N/m per m (Pa)
  double ks = 0.0;            // tangential stiffness, Pa
  double tan_friction = 0.0;  // tan μ, Coulomb coefficient
  double gamma_n = 0.0;       // normal viscous damping rate, 1/s (force m_eff·γn·vn)
  double gamma_t = 0.0;       // tangential viscous damping rate, 1/s
  double cohesion_n = 0.0;    // Cn, Pa: a bond's tensile strength is Rn = Cn·min(di, dj)
  double cohesion_s = 0.0;    // Cs, Pa: a bond's shear strength is Rs = Cs·min(di, dj)
  BondCriterion bond_holds = bond_holds_strength;
  // ζn, the normal dashpot's damping ratio: when > 0 it replaces gamma_n by
  // γn = 2·ζn·√(kn/m_eff) for each pair, the same restitution at any grain size.
  double damping_ratio_n = 0.0;

  bool cohesive() const { return cohesion_n > 0.0 || cohesion_s > 0.0; }
};

}  // namespace geospar::core
