// The end of a pull at its passed peak, on synthetic curves with closed forms: a sawtooth
// of stick-slip round a plateau (its raw maximum a tooth, its moving mean the plateau's
// mean; it never ends), a curve still rising at the cap (never ends), and a triangle that
// peaks and falls (ends a stated distance after its moving mean has fallen the margin
// below its peak); a criterion saved halfway and restored goes on bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "core/diagnostics/peak_passed.hpp"

using geospar::core::PeakPassed;
using geospar::core::PeakPassedCriterion;

namespace {

constexpr PeakPassedCriterion criterion{0.005, 0.1, 0.01};  // 5 mm window, 10 % below, over 10 mm
constexpr double step = 1.0e-5;                             // m between samples

// Samples y(x) at x = k·step up to x_end; stops when the criterion is met.
PeakPassed pull(const std::function<double(double)>& y, double x_end) {
  PeakPassed peak(criterion);
  for (int k = 0; k * step <= x_end; ++k)
    if (peak.add(k * step, y(k * step))) break;
  return peak;
}

// A stick-slip sawtooth of period λ: y rises by A over each period, then drops back.
double sawtooth(double x, double period, double amplitude) {
  const double phase = x / period - std::floor(x / period);
  return amplitude * (phase - 0.5);
}

}  // namespace

TEST_CASE("a sawtooth's raw maximum is a tooth, its moving mean the plateau; it does not end the pull",
          "[diagnostics]") {
  // A rise to the plateau P over 10 mm, then stick-slip of ±A/2 (period 1 mm, five per
  // window) and one tooth 1.5·A high at 50 mm; pulled to 100 mm.
  const double plateau = 10.0e3, amplitude = 4.0e3, period = 0.001;
  const auto y = [&](double x) {
    const double base = x < 0.01 ? plateau * x / 0.01 : plateau;
    const double tooth = std::abs(x - 0.05) < period / 2.0 ? 0.5 * amplitude : 0.0;
    return base + sawtooth(x, period, amplitude) + tooth;
  };
  const PeakPassed peak = pull(y, 0.1);
  CHECK_FALSE(peak.passed());
  REQUIRE(peak.peak().has_peak());
  // The window holds five whole periods: its largest mean is the plateau with the tall
  // tooth's extra A/2 over one period of five, give or take the discretisation (a sample's
  // share of A, A·step/w = 8 N/m) ten times over.
  CHECK(peak.peak().peak() == Approx(plateau + 0.5 * amplitude * period / criterion.window).margin(0.02 * amplitude));
  CHECK(peak.peak().raw_peak() > plateau + amplitude - 2.0 * amplitude * step / period);
  CHECK(peak.peak().raw_peak_x() == Approx(0.05).margin(period / 2.0));
  CHECK(peak.peak().raw_peak() > 1.3 * peak.peak().peak());
}

TEST_CASE("a curve still rising at the cap has not passed its peak", "[diagnostics]") {
  // y = s·x with a small sawtooth; the last window's mean is the peak: s·(x_end − w/2).
  const double slope = 1.0e5, x_end = 0.1;
  const PeakPassed peak = pull([&](double x) { return slope * x + sawtooth(x, 0.001, 500.0); }, x_end);
  CHECK_FALSE(peak.passed());
  CHECK(peak.peak().peak() == Approx(slope * (x_end - criterion.window / 2.0)).margin(100.0 + slope * step));
  // The sawtooth moves each window's mean by about a sample's share of its amplitude, as
  // much as the slope over a sample: the largest mean lies within a period of the end.
  CHECK(peak.peak().peak_x() == Approx(x_end - criterion.window / 2.0).margin(0.001));
}

TEST_CASE("a curve that peaks and falls ends the distance after its mean fell the margin below", "[diagnostics]") {
  // A triangle: y = P − s·|x − x_p|. The window mean centred at c is y(c) on either side
  // of x_p, and P − s·w/4 centred on it (the peak ȳ_max). Past it the mean of the window
  // ending at x is P − s·(x − w/2 − x_p): below (1 − m)·ȳ_max from
  //   x_fall = x_p + w/2 + (P − (1 − m)·ȳ_max)/s,
  // and the pull ends at x_fall + distance, each to within a sample.
  const double top = 10.0e3, slope = 2.0e5, x_peak = 0.04;
  const PeakPassed peak = pull([&](double x) { return top - slope * std::abs(x - x_peak); }, 0.2);
  REQUIRE(peak.passed());
  const double mean_peak = top - slope * criterion.window / 4.0;
  CHECK(peak.peak().peak() == Approx(mean_peak).margin(slope * step));
  CHECK(peak.peak().peak_x() == Approx(x_peak).margin(step));
  CHECK(peak.peak().raw_peak() == Approx(top).margin(slope * step));
  const double x_fall = x_peak + criterion.window / 2.0 + (top - (1.0 - criterion.margin) * mean_peak) / slope;
  CHECK(peak.fell_at() == Approx(x_fall).margin(2.0 * step));
  CHECK(peak.passed_at() == Approx(x_fall + criterion.distance).margin(2.0 * step));
}

TEST_CASE("a dip shorter than the distance does not end the pull; a restored criterion goes on bitwise",
          "[diagnostics]") {
  // A plateau with a 4 mm trough at 40 % of it from 30 mm: its mean falls far below the
  // margin for less than w + 4 mm < the 10 mm distance, then comes back.
  const auto y = [](double x) { return (x > 0.03 && x < 0.034) ? 4.0e3 : 10.0e3; };
  PeakPassed whole(criterion), first(criterion);
  const int half = 4000, end = 8000;
  for (int k = 0; k <= end; ++k) whole.add(k * step, y(k * step));
  CHECK_FALSE(whole.passed());
  for (int k = 0; k < half; ++k) first.add(k * step, y(k * step));
  geospar::core::ByteWriter out;
  first.save(out);
  PeakPassed restored({1.0, 0.5, 1.0});  // another criterion: the saved one replaces it
  geospar::core::ByteReader in(out.bytes(), "the saved criterion");
  restored.restore(in);
  for (int k = half; k <= end; ++k) restored.add(k * step, y(k * step));
  CHECK(restored.passed() == whole.passed());
  CHECK(restored.peak().peak() == whole.peak().peak());
  CHECK(restored.peak().mean() == whole.peak().mean());
  CHECK(restored.peak().samples() == whole.peak().samples());
}
