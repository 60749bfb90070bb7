// The Mohr–Coulomb fit recovers c and φ from synthetic failure states on a known
// envelope, σ1 = σ3·(1 + sin φ)/(1 − sin φ) + 2c·cos φ/(1 − sin φ); its standard
// errors vanish on exact data, and match the spread of refits of noisy data.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/diagnostics/mohr_coulomb_fit.hpp"

using namespace geospar;

namespace {

constexpr double degree = std::numbers::pi / 180.0;

double sigma1_at_failure(double sigma3, double c, double phi) {
  const double s = std::sin(phi);
  return sigma3 * (1.0 + s) / (1.0 - s) + 2.0 * c * std::cos(phi) / (1.0 - s);
}

}  // namespace

TEST_CASE("the fit recovers c and φ of exact failure states", "[diagnostics]") {
  for (const auto& [c, phi_deg] : {std::pair{0.0, 41.0}, std::pair{13.0e3, 34.0}}) {
    std::vector<core::FailureState> states;
    for (const double s3 : {25.0e3, 50.0e3, 100.0e3})
      for (int sample = 0; sample < 3; ++sample) states.push_back({sigma1_at_failure(s3, c, phi_deg * degree), s3});
    const core::MohrCoulombFit fit = core::fit_mohr_coulomb(states);
    CHECK(fit.friction / degree == Approx(phi_deg).epsilon(1e-12));
    CHECK(fit.cohesion == Approx(c).margin(1e-6));
    CHECK(fit.friction_stderr < 1e-9);
    CHECK(fit.cohesion_stderr < 1e-6);
    CHECK(fit.states == 9);
  }
}

TEST_CASE("the standard errors match the scatter of noisy refits", "[diagnostics]") {
  // 9 states with a normal error of 4 kPa on σ1 (the same at every σ3, as least
  // squares assumes), refitted 2000 times: the spread of c and φ agrees with the mean
  // reported standard error within 15 %.
  const double c = 13.0e3;
  const double phi = 34.0 * degree;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 4.0e3);
  double sum_phi = 0.0, sum_phi2 = 0.0, sum_c = 0.0, sum_c2 = 0.0, se_phi = 0.0, se_c = 0.0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    std::vector<core::FailureState> states;
    for (const double s3 : {25.0e3, 50.0e3, 100.0e3})
      for (int sample = 0; sample < 3; ++sample) states.push_back({sigma1_at_failure(s3, c, phi) + noise(rng), s3});
    const core::MohrCoulombFit fit = core::fit_mohr_coulomb(states);
    sum_phi += fit.friction;
    sum_phi2 += fit.friction * fit.friction;
    sum_c += fit.cohesion;
    sum_c2 += fit.cohesion * fit.cohesion;
    se_phi += fit.friction_stderr / trials;
    se_c += fit.cohesion_stderr / trials;
  }
  const double sd_phi = std::sqrt(sum_phi2 / trials - (sum_phi / trials) * (sum_phi / trials));
  const double sd_c = std::sqrt(sum_c2 / trials - (sum_c / trials) * (sum_c / trials));
  CHECK(sum_phi / trials == Approx(phi).epsilon(0.01));
  CHECK(se_phi == Approx(sd_phi).epsilon(0.15));
  CHECK(se_c == Approx(sd_c).epsilon(0.15));
}

TEST_CASE("a fit without two stresses is refused", "[diagnostics]") {
  const std::vector<core::FailureState> one = {{150.0e3, 50.0e3}};
  CHECK_THROWS_AS(core::fit_mohr_coulomb(one), std::invalid_argument);
  const std::vector<core::FailureState> same = {{150.0e3, 50.0e3}, {150.0e3, 50.0e3}};
  CHECK_THROWS_AS(core::fit_mohr_coulomb(same), std::invalid_argument);
}
