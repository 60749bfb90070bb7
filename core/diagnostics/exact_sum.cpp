// Exact summation: split each double's 53-bit mantissa over 32-bit digits.
#include "core/diagnostics/exact_sum.hpp"

#include <array>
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
  mark_changed(digit, digit + 2 < limbs ? digit + 2 : limbs - 1);
  if (++pending_ >= (1 << 30)) normalise();
}

void ExactSum::add(const ExactSum& other) { add_limbs(other.normalised()); }

void ExactSum::add_limbs(const std::array<std::int64_t, limbs>& normalised_limbs) {
  int lo = limbs;
  int hi = -1;
  for (int k = 0; k < limbs; ++k) {
    const std::int64_t l = normalised_limbs[static_cast<std::size_t>(k)];
    if (l == 0) continue;
    limb_[static_cast<std::size_t>(k)] += l;
    lo = k < lo ? k : lo;
    hi = k;
  }
  mark_changed(lo, hi);
  if (++pending_ >= (1 << 30)) normalise();
}

void ExactSum::normalise() {
  // Carry so that every limb but the top one lies in [0, 2^32). Below the changed
  // range nothing carries; above it the carry stops at the first limb it leaves
  // alone (the result is the one carry pass over all limbs would give).
  std::int64_t carry = 0;
  int k = changed_lo_;
  for (; k + 1 < limbs; ++k) {
    if (carry == 0 && k > changed_hi_) break;
    auto& l = limb_[static_cast<std::size_t>(k)];
    l += carry;
    carry = l >> digit_bits;  // arithmetic shift: floor division
    l -= carry << digit_bits;
  }
  if (k + 1 == limbs) limb_[static_cast<std::size_t>(limbs - 1)] += carry;
  pending_ = 0;
  changed_lo_ = limbs;
  changed_hi_ = -1;
}

std::array<std::int64_t, ExactSum::limbs> ExactSum::normalised() const {
  ExactSum copy = *this;
  copy.normalise();
  return copy.limb_;
}

ExactSum ExactSum::from_limbs(const std::array<std::int64_t, limbs>& limb) {
  ExactSum s;
  s.limb_ = limb;
  s.mark_changed(0, limbs - 1);
  s.normalise();
  return s;
}

namespace {

// 2^(lowest_exponent + digit_bits·k), the weight of limb k, exact in long double.
const std::array<long double, ExactSum::limbs>& limb_weights() {
  static const std::array<long double, ExactSum::limbs> weights = [] {
    std::array<long double, ExactSum::limbs> w{};
    for (int k = 0; k < ExactSum::limbs; ++k)
      w[static_cast<std::size_t>(k)] = std::ldexp(1.0L, ExactSum::lowest_exponent + ExactSum::digit_bits * k);
    return w;
  }();
  return weights;
}

}  // namespace

bool ExactSum::to_magnitude(std::array<std::int64_t, limbs>& l) {
  // A negative sum shows as a negative top limb. −v in normalised digits, without a
  // carry chain: below the lowest non-zero digit j all stay 0, digit j becomes
  // 2^32 − l_j, the digits above it 2^32 − 1 − l_k, and the top −1 − l_top (every one
  // in [0, 2^32) again, the top ≥ 0).
  if (l[limbs - 1] >= 0) return false;
  constexpr std::int64_t base = std::int64_t{1} << digit_bits;
  int k = 0;
  while (l[static_cast<std::size_t>(k)] == 0) ++k;  // stops at the top limb at the latest
  if (k < limbs - 1) {
    l[static_cast<std::size_t>(k)] = base - l[static_cast<std::size_t>(k)];
    for (++k; k < limbs - 1; ++k) l[static_cast<std::size_t>(k)] = base - 1 - l[static_cast<std::size_t>(k)];
    l[limbs - 1] = -1 - l[limbs - 1];
  } else {
    l[limbs - 1] = -l[limbs - 1];
  }
  return true;
}

double ExactSum::value() const {
  // Normalised limbs are unique for a given exact sum. Work on the magnitude, then
  // sum the four highest non-zero digits (128 bits, more than long double holds)
  // from the top: the rounding depends only on the exact value.
  auto l = normalised();
  const bool negative = to_magnitude(l);
  int top = limbs - 1;
  while (top > 0 && l[static_cast<std::size_t>(top)] == 0) --top;
  const auto& weight = limb_weights();
  long double magnitude = 0.0L;
  for (int k = top; k >= 0 && k >= top - 3; --k)
    magnitude += static_cast<long double>(l[static_cast<std::size_t>(k)]) * weight[static_cast<std::size_t>(k)];
  return static_cast<double>(negative ? -magnitude : magnitude);
}

int ExactSum::pack(std::int64_t* out) const {
  auto l = normalised();
  const bool negative = to_magnitude(l);
  int first = 0;
  while (first < limbs && l[static_cast<std::size_t>(first)] == 0) ++first;
  int last = limbs - 1;
  while (last >= first && l[static_cast<std::size_t>(last)] == 0) --last;
  const int count = last < first ? 0 : last - first + 1;
  out[0] = count | (first < limbs ? first : 0) << 8 | (negative ? 1 : 0) << 16;
  for (int k = 0; k < count; ++k) out[1 + k] = l[static_cast<std::size_t>(first + k)];
  return 1 + count;
}

const std::int64_t* ExactSum::add_packed(const std::int64_t* in) {
  const int count = static_cast<int>(in[0] & 0xff);
  const int first = static_cast<int>((in[0] >> 8) & 0xff);
  const bool negative = ((in[0] >> 16) & 1) != 0;
  for (int k = 0; k < count; ++k) limb_[static_cast<std::size_t>(first + k)] += negative ? -in[1 + k] : in[1 + k];
  if (count > 0) mark_changed(first, first + count - 1);
  if (++pending_ >= (1 << 30)) normalise();
  return in + 1 + count;
}

}  // namespace geospar::core
