// Least squares in the s–t plane and the propagation of its errors to c and φ.
#include "core/diagnostics/mohr_coulomb_fit.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace geospar::core {

MohrCoulombFit fit_mohr_coulomb(std::span<const FailureState> states) {
  const auto n = static_cast<double>(states.size());
  if (states.size() < 2) throw std::invalid_argument("a Mohr–Coulomb fit needs at least two failure states");
  double s_mean = 0.0;
  double t_mean = 0.0;
  for (const FailureState& f : states) {
    s_mean += 0.5 * (f.sigma1 + f.sigma3) / n;
    t_mean += 0.5 * (f.sigma1 - f.sigma3) / n;
  }
  double sxx = 0.0;
  double sxy = 0.0;
  for (const FailureState& f : states) {
    const double ds = 0.5 * (f.sigma1 + f.sigma3) - s_mean;
    sxx += ds * ds;
    sxy += ds * (0.5 * (f.sigma1 - f.sigma3) - t_mean);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("a Mohr–Coulomb fit needs failure states at two or more stresses");
  const double b = sxy / sxx;  // sin φ
  const double a = t_mean - b * s_mean;
  if (!(std::abs(b) < 1.0))
    throw std::invalid_argument("the fitted slope sin φ = " + std::to_string(b) + " is outside (−1, 1)");
  double residual2 = 0.0;
  for (const FailureState& f : states) {
    const double r = 0.5 * (f.sigma1 - f.sigma3) - (a + b * 0.5 * (f.sigma1 + f.sigma3));
    residual2 += r * r;
  }
  const double variance = states.size() > 2 ? residual2 / (n - 2.0) : 0.0;
  const double var_b = variance / sxx;
  const double var_a = variance * (1.0 / n + s_mean * s_mean / sxx);
  const double cov_ab = -variance * s_mean / sxx;
  const double cos_phi = std::sqrt(1.0 - b * b);
  MohrCoulombFit fit;
  fit.states = static_cast<int>(states.size());
  fit.friction = std::asin(b);
  fit.cohesion = a / cos_phi;
  fit.friction_stderr = std::sqrt(var_b) / cos_phi;  // dφ/db = 1/cos φ
  const double dc_da = 1.0 / cos_phi;
  const double dc_db = a * b / (cos_phi * cos_phi * cos_phi);
  fit.cohesion_stderr = std::sqrt(dc_da * dc_da * var_a + dc_db * dc_db * var_b + 2.0 * dc_da * dc_db * cov_ab);
  return fit;
}

}  // namespace geospar::core
