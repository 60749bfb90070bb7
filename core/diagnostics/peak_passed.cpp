#include "core/diagnostics/peak_passed.hpp"

namespace geospar::core {

PeakPassed::PeakPassed(const PeakPassedCriterion& criterion) : criterion_(criterion), peak_(criterion.window) {}

bool PeakPassed::add(double x, double y) {
  peak_.add(x, y);
  if (passed() || !peak_.has_peak()) return passed();
  if (!(peak_.mean() < (1.0 - criterion_.margin) * peak_.peak())) {
    fell_at_.reset();
    return false;
  }
  if (!fell_at_) fell_at_ = x;
  if (x - *fell_at_ >= criterion_.distance) passed_at_ = x;
  return passed();
}

void PeakPassed::save(ByteWriter& out) const {
  out.put(criterion_.window);
  out.put(criterion_.margin);
  out.put(criterion_.distance);
  peak_.save(out);
  out.put(fell_at_);
  out.put(passed_at_);
}

void PeakPassed::restore(ByteReader& in) {
  in.get(criterion_.window);
  in.get(criterion_.margin);
  in.get(criterion_.distance);
  peak_.restore(in);
  in.get(fell_at_);
  in.get(passed_at_);
}

}  // namespace geospar::core
