// Order-independent exact summation of doubles (a fixed-point "superaccumulator").
// Every finite double is a multiple of 2^-1074; the sum is kept exactly in 32-bit
// digits stored in 64-bit limbs, so the result does not depend on the order of the
// additions, on how the work was split between threads, or (summing the limbs with
// an integer reduction) between ranks. Used for wall forces, energies and servo
// feedback: the determinism rule of DESIGN §4.
#pragma once

#include <array>
#include <cstdint>

namespace geospar::core {

class ExactSum {
 public:
  // Digits of 32 bits from 2^-1152 (below the unit of the smallest subnormal, 2^-1126
  // as frexp scales it) up to 2^1088 cover every finite double and sums of
  // up to 2^31 terms near the largest double without overflow of the top limb.
  static constexpr int digit_bits = 32;
  static constexpr int lowest_exponent = -1152;
  static constexpr int limbs = 70;

  void add(double value);
  void add(const ExactSum& other);
  double value() const;  // the exact sum rounded to a double (deterministic)
  void clear() {
    limb_.fill(0);
    pending_ = 0;
  }

  // Carry-propagated limbs: equal exact sums have equal limbs. Integer sums of
  // normalised limbs (as MPI_SUM over ranks) stay exact for up to 2^30 operands.
  std::array<std::int64_t, limbs> normalised() const;
  static ExactSum from_limbs(const std::array<std::int64_t, limbs>& limb);

 private:
  void normalise();
  std::array<std::int64_t, limbs> limb_{};
  int pending_ = 0;  // additions since the last normalisation
};

}  // namespace geospar::core
