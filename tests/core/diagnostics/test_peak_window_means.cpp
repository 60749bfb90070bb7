// Quantities averaged over a peak's window (core/diagnostics/peak_window_means.hpp): on a
// triangle y(x), the window means of y, 2y and x at the peak are T_peak, 2·T_peak and the
// window's middle; a series shorter than the window keeps the raw maximum's sample; a
// checkpoint mid-way reads back to the same means.
#include <catch2/catch.hpp>

#include <vector>

#include "core/diagnostics/peak_window_means.hpp"

using namespace geospar::core;

namespace {
double triangle(double x) { return x < 0.5 ? x : 1.0 - x; }
}  // namespace

TEST_CASE("the means at the peak are over the peak's own window", "[diagnostics]") {
  const double width = 0.125, step = 1.0 / 1024.0;  // binary fractions: the window is exact
  MovingMeanPeak peak(width);
  PeakWindowMeans means(width, 3);
  MovingMeanPeak peak_again(width);
  PeakWindowMeans means_again(width, 3);
  for (int k = 0; k <= 1024; ++k) {
    const double x = k * step, y = triangle(x);
    const std::vector<double> values = {y, 2.0 * y, x};
    peak.add(x, y);
    means.add(x, values, peak);
    if (k == 500) {  // a checkpoint: saved and read back into fresh ones
      ByteWriter out;
      peak.save(out);
      means.save(out);
      ByteReader in(out.bytes(), "a checkpoint");
      peak_again.restore(in);
      means_again.restore(in);
    } else if (k > 500) {
      peak_again.add(x, y);
      means_again.add(x, values, peak_again);
    }
  }
  REQUIRE(peak.has_peak());
  CHECK(means.at_peak()[0] == Approx(peak.peak()).epsilon(1e-14));
  CHECK(means.at_peak()[1] == Approx(2.0 * peak.peak()).epsilon(1e-14));
  CHECK(means.at_peak()[2] == Approx(peak.peak_x()).epsilon(1e-14));
  CHECK(peak.peak_x() == Approx(0.5).margin(step));
  CHECK(means_again.at_peak() == means.at_peak());
}

TEST_CASE("before a full window the means are the raw maximum's sample", "[diagnostics]") {
  MovingMeanPeak peak(10.0);
  PeakWindowMeans means(10.0, 1);
  const double ys[] = {1.0, 3.0, 2.0};
  for (int k = 0; k < 3; ++k) {
    peak.add(k, ys[k]);
    means.add(k, std::vector<double>{10.0 * k}, peak);
  }
  CHECK_FALSE(peak.has_peak());
  CHECK(means.at_peak()[0] == 10.0);  // the sample of y = 3
}
