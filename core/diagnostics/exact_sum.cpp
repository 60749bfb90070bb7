// Exact summation: split each double's 53-bit mantissa over 32-bit digits.
#include "core/diagnostics/exact_sum.hpp"

#include <cmath>
#include <stdexcept>

namespace geospar::core {

void ExactSum::add(double value) {
  if (value == 0.0) return;
  if (!std::isfinite(value)) throw std::domain_error("ExactSum: non-finite value");
  int exponent = 0;
  const double fraction = std::frexp(value, &exponent);  // value = fraction·2^exponent, |fraction| ∈ [0.5, 1)
  // value = mantissa·2^(exponent − 53) with |mantissa| < 2^53, exact.
  const auto mantissa = static_cast<std::int64_t>(std::ldexp(fraction, 53));
  const int shift = exponent - 53 - lowest_exponent;  // bit position of the mantissa's unit, ≥ 0
  const int digit = shift / digit_bits;
  const int within = shift % digit_bits;
  // Split |mantissa| = hi·2^32 + lo and shift both by `within` < 32 bits: lo reaches
  // at most 63 bits, hi at most 52, so each part spans two digits.
  const bool negative = mantissa < 0;
  const std::uint64_t m = static_cast<std::uint64_t>(negative ? -mantissa : mantissa);
  const std::uint64_t lo = (m & 0xffffffffu) << within;
  const std::uint64_t hi = (m >> 32) << within;
  const std::int64_t parts[3] = {static_cast<std::int64_t>(lo & 0xffffffffu),
                                 static_cast<std::int64_t>((lo >> 32) + (hi & 0xffffffffu)),
                                 static_cast<std::int64_t>(hi >> 32)};
  for (int k = 0; k < 3 && digit + k < limbs; ++k)
    limb_[static_cast<std::size_t>(digit + k)] += negative ? -parts[k] : parts[k];
  if (++pending_ >= (1 << 30)) normalise();
}

void ExactSum::add(const ExactSum& other) {
  const auto o = other.normalised();
  for (int k = 0; k < limbs; ++k) limb_[static_cast<std::size_t>(k)] += o[static_cast<std::size_t>(k)];
  if (++pending_ >= (1 << 30)) normalise();
}

void ExactSum::normalise() {
  // Carry so that every limb but the top one lies in [0, 2^32).
  for (int k = 0; k + 1 < limbs; ++k) {
    auto& l = limb_[static_cast<std::size_t>(k)];
    const std::int64_t carry = l >> digit_bits;  // arithmetic shift: floor division
    l -= carry << digit_bits;
    limb_[static_cast<std::size_t>(k + 1)] += carry;
  }
  pending_ = 0;
}

std::array<std::int64_t, ExactSum::limbs> ExactSum::normalised() const {
  ExactSum copy = *this;
  copy.normalise();
  return copy.limb_;
}

ExactSum ExactSum::from_limbs(const std::array<std::int64_t, limbs>& limb) {
  ExactSum s;
  s.limb_ = limb;
  s.pending_ = 1 << 29;  // unknown history: normalise soon
  s.normalise();
  return s;
}

double ExactSum::value() const {
  // Normalised limbs are unique for a given exact sum; a negative sum shows as a
  // negative top limb. Work on the magnitude, then sum the four highest non-zero
  // digits (128 bits, more than long double holds) from the top: the rounding
  // depends only on the exact value.
  auto l = normalised();
  const bool negative = l[limbs - 1] < 0;
  if (negative) {
    for (auto& x : l) x = -x;
    l = from_limbs(l).limb_;
  }
  int top = limbs - 1;
  while (top > 0 && l[static_cast<std::size_t>(top)] == 0) --top;
  long double magnitude = 0.0L;
  for (int k = top; k >= 0 && k >= top - 3; --k)
    magnitude += std::ldexp(static_cast<long double>(l[static_cast<std::size_t>(k)]), lowest_exponent + digit_bits * k);
  return static_cast<double>(negative ? -magnitude : magnitude);
}

}  // namespace geospar::core
