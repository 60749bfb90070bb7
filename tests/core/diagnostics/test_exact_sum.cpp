// Exact summation: the result does not depend on order or grouping, and equals the
// correctly rounded sum where ordinary double addition loses everything.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "core/diagnostics/exact_sum.hpp"

using geospar::core::ExactSum;

TEST_CASE("exact sums are independent of order and grouping", "[diagnostics]") {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> values;
  for (int k = 0; k < 5000; ++k) values.push_back(std::ldexp(u(rng), static_cast<int>(rng() % 120) - 60));
  ExactSum forward;
  for (const double v : values) forward.add(v);
  std::shuffle(values.begin(), values.end(), rng);
  ExactSum left;
  ExactSum right;
  for (std::size_t k = 0; k < values.size(); ++k) (k % 3 == 0 ? left : right).add(values[k]);
  left.add(right);
  CHECK(forward.value() == left.value());
  CHECK(forward.normalised() == left.normalised());
}

TEST_CASE("exact sums survive cancellation and signs", "[diagnostics]") {
  ExactSum s;
  s.add(1.0e20);
  s.add(3.0);
  s.add(-1.0e20);
  CHECK(s.value() == 3.0);
  ExactSum n;
  n.add(-2.5);
  n.add(1.0e-300);
  n.add(-1.0e-300);
  CHECK(n.value() == -2.5);
  ExactSum tiny;
  tiny.add(5e-324);
  tiny.add(5e-324);
  CHECK(tiny.value() == 1e-323);
  ExactSum limbs = ExactSum::from_limbs(n.normalised());
  CHECK(limbs.value() == -2.5);
}

TEST_CASE("exact sums of scaled integers equal the integer sum, both signs", "[diagnostics]") {
  // Terms k·2^e with |k| ≤ 2^19 and e ∈ [−30, −10]: the exact sum, in units of 2^−30,
  // stays below 2^46, an exact int64 and an exact double.
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    ExactSum sum;
    ExactSum negated;
    std::int64_t exact = 0;  // units of 2^-30
    const int terms = 1 + static_cast<int>(rng() % 40);
    for (int t = 0; t < terms; ++t) {
      const auto k = static_cast<std::int64_t>(rng() % (std::uint64_t{1} << 20)) - (std::int64_t{1} << 19);
      const int e = static_cast<int>(rng() % 21) - 30;
      const double term = std::ldexp(static_cast<double>(k), e);
      sum.add(term);
      negated.add(-term);
      exact += k * (std::int64_t{1} << (e + 30));
    }
    const double expected = std::ldexp(static_cast<double>(exact), -30);
    CHECK(sum.value() == expected);
    CHECK(negated.value() == -expected);  // the rounding is symmetric
    ExactSum zero = sum;
    zero.add(negated);
    CHECK(zero.value() == 0.0);
    CHECK(zero.normalised() == ExactSum().normalised());
  }
}

TEST_CASE("normalised limbs do not depend on when the sum was normalised", "[diagnostics]") {
  // The same terms, with value() (which normalises a copy), add(ExactSum), add_limbs
  // and from_limbs interleaved: the same limbs, the same value, whatever the signs.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> terms;
    for (int k = 0; k < 64; ++k) terms.push_back(std::ldexp(u(rng), static_cast<int>(rng() % 200) - 100));
    ExactSum plain;
    for (const double t : terms) plain.add(t);
    ExactSum mixed;
    ExactSum part;
    for (std::size_t k = 0; k < terms.size(); ++k) {
      if (k % 5 == 0) (void)mixed.value();
      if (k % 7 == 0) {
        mixed.add_limbs(part.normalised());
        part.clear();
      }
      if (k % 11 == 0) mixed = ExactSum::from_limbs(mixed.normalised());
      (k % 2 ? part : mixed).add(terms[k]);
    }
    mixed.add(part);
    CHECK(mixed.normalised() == plain.normalised());
    CHECK(mixed.value() == plain.value());
  }
}

TEST_CASE("a packed sum adds as the sum itself, in a few words", "[diagnostics]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    ExactSum part;
    for (int k = 0; k < 8; ++k) part.add(std::ldexp(u(rng), static_cast<int>(rng() % 40) - 20));
    if (trial % 10 == 0) part.clear();  // the empty sum packs too
    ExactSum base;
    base.add(u(rng) * 1e3);
    ExactSum direct = base;
    direct.add(part);
    std::int64_t words[ExactSum::max_packed_words + 1];
    words[ExactSum::max_packed_words] = 12345;  // a sentinel after the longest packing
    const int used = part.pack(words);
    CHECK(used <= ExactSum::max_packed_words);
    CHECK(words[ExactSum::max_packed_words] == 12345);
    CHECK(used <= 8);  // terms within 2^40 of each other span a few 32-bit digits
    ExactSum via_packed = base;
    CHECK(via_packed.add_packed(words) == words + used);
    CHECK(via_packed.normalised() == direct.normalised());
    CHECK(via_packed.value() == direct.value());
  }
}
