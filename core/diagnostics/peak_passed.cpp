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

template <class Self, class Visit>
void PeakPassed::visit_saved(Self& self, Visit&& visit) {
  visit(self.criterion_.window);
  visit(self.criterion_.margin);
  visit(self.criterion_.distance);
  visit(self.fell_at_);
  visit(self.passed_at_);
}

void PeakPassed::save(ByteWriter& out) const {
  peak_.save(out);
  visit_saved(*this, [&out](const auto& field) { out.put(field); });
}

void PeakPassed::restore(ByteReader& in) {
  peak_.restore(in);
  visit_saved(*this, [&in](auto& field) { in.get(field); });
}

}  // namespace geospar::core
