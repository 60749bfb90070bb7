// The moving-mean peak against closed forms: a parabola under a sine of period λ,
// averaged over a window of whole periods, peaks at the parabola's window mean
// a − b·w²/12 at its vertex, while the raw maximum carries the sine's amplitude; a
// constant is its own mean; a series shorter than the window has no peak.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/diagnostics/moving_mean_peak.hpp"

using geospar::core::MovingMeanPeak;

TEST_CASE("the moving mean removes a periodic noise and keeps the curve's peak", "[diagnostics]") {
  const double a = 190.0, b = 2.0e5, vertex = 0.025;  // q = a − b·(ε − vertex)², kPa
  const double amplitude = 20.0, period = 0.001;      // ±10 % noise of period 0.1 % strain
  const double width = 0.005;                         // five periods
  const double step = 1.0e-6;                         // 1000 samples per period
  MovingMeanPeak peak(width);
  for (int k = 0; k <= 100000; ++k) {
    const double x = k * step;
    peak.add(x, a - b * (x - vertex) * (x - vertex) + amplitude * std::sin(2.0 * std::numbers::pi * x / period));
  }
  REQUIRE(peak.has_peak());
  // A window of n + 1 samples spanning w holds whole periods: the sine's mean is
  // O(step/period)·amplitude, and the parabola's mean is a − b·(c² + w²/12) about its middle c.
  const double expected = a - b * width * width / 12.0;
  CHECK(peak.peak() == Approx(expected).margin(0.03));
  CHECK(peak.peak_x() == Approx(vertex).margin(2.0 * period));
  CHECK(peak.raw_peak() > a + 0.99 * amplitude - b * period * period);
  CHECK(peak.raw_peak() - peak.peak() > 0.9 * amplitude);
  CHECK(peak.samples() == 100001);
}

TEST_CASE("a constant series is its own mean; a short one has no peak", "[diagnostics]") {
  MovingMeanPeak constant(0.625);  // ten steps of 0.0625 (binary fractions: exact)
  for (int k = 0; k < 50; ++k) {
    constant.add(k * 0.0625, 0.25);
    CHECK(constant.has_peak() == (k >= 10));
  }
  CHECK(constant.peak() == 0.25);  // exact sums: eleven times 0.25 over eleven
  CHECK(constant.raw_peak() == 0.25);
  CHECK(constant.raw_peak_x() == 0.0);

  MovingMeanPeak short_series(1.0);
  for (int k = 0; k < 10; ++k) short_series.add(0.05 * k, 1.0 + k);
  CHECK_FALSE(short_series.has_peak());
  CHECK(short_series.raw_peak() == 10.0);
  CHECK(short_series.raw_peak_x() == Approx(0.45));
}
