// Parameters of the linear contact law for one pair of materials.
#pragma once

namespace geospar::core {

struct ContactParams {
  double kn = 0.0;            // normal stiffness, N/m per m (Pa)
  double ks = 0.0;            // tangential stiffness, Pa
  double tan_friction = 0.0;  // tan μ, Coulomb coefficient
  double gamma_n = 0.0;       // normal viscous damping rate, 1/s (force m_eff·γn·vn)
  double gamma_t = 0.0;       // tangential viscous damping rate, 1/s
};

}  // namespace geospar::core
