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
  // Adds another sum given by its normalised limbs (as they travel between ranks).
  void add_limbs(const std::array<std::int64_t, limbs>& normalised_limbs);
  double value() const;  // the exact sum rounded to a double (deterministic)
  void clear() {
    limb_.fill(0);
    pending_ = 0;
    changed_lo_ = limbs;
    changed_hi_ = -1;
  }

  // Carry-propagated limbs: equal exact sums have equal limbs. Integer sums of
  // normalised limbs (as MPI_SUM over ranks) stay exact for up to 2^30 operands.
  std::array<std::int64_t, limbs> normalised() const;
  static ExactSum from_limbs(const std::array<std::int64_t, limbs>& limb);

  // The packed form, for messages: one header word (digit count | first digit << 8 |
  // sign << 16) and the magnitude's digits from the first non-zero one: a few words
  // for a sum of terms of similar size, instead of `limbs`.
  static constexpr int max_packed_words = limbs + 1;
  int pack(std::int64_t* out) const;                       // writes at most max_packed_words words; returns how many
  const std::int64_t* add_packed(const std::int64_t* in);  // adds a packed sum; returns the word after it

 private:
  void normalise();
  // Normalised limbs → the magnitude's normalised digits, in place; true when the sum is negative.
  static bool to_magnitude(std::array<std::int64_t, limbs>& l);
  void mark_changed(int lo, int hi) {
    changed_lo_ = lo < changed_lo_ ? lo : changed_lo_;
    changed_hi_ = hi > changed_hi_ ? hi : changed_hi_;
  }
  std::array<std::int64_t, limbs> limb_{};
  int pending_ = 0;  // additions since the last normalisation
  // Limbs [changed_lo_, changed_hi_] changed since the last normalisation; the others
  // are normalised and carry nothing (empty when changed_lo_ > changed_hi_).
  int changed_lo_ = limbs;
  int changed_hi_ = -1;
};

}  // namespace geospar::core
