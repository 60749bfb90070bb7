// Mohr–Coulomb envelope from biaxial failure states (DESIGN §3): each test gives
// (σ1, σ3) at failure; in the s–t plane, s = (σ1 + σ3)/2, t = (σ1 − σ3)/2, the
// envelope is the line t = c·cos φ + s·sin φ. A least-squares line t = a + b·s gives
// φ = asin b, c = a / cos φ, with standard errors from the residual variance
// (n − 2 degrees of freedom) and the covariance of a and b, propagated to c and φ
// to first order.
#pragma once

#include <span>

namespace geospar::core {

struct FailureState {
  double sigma1 = 0.0;  // Pa, compression positive
  double sigma3 = 0.0;  // Pa
};

struct MohrCoulombFit {
  double cohesion = 0.0;         // c, Pa
  double friction = 0.0;         // φ, rad
  double cohesion_stderr = 0.0;  // Pa (0 with two states: no residual to measure)
  double friction_stderr = 0.0;  // rad
  int states = 0;
};

// Throws std::invalid_argument with fewer than two states, when all states have the
// same s, or when the fitted slope is outside (−1, 1) (no friction angle).
MohrCoulombFit fit_mohr_coulomb(std::span<const FailureState> states);

}  // namespace geospar::core
