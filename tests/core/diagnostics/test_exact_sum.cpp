// Exact summation: the result does not depend on order or grouping, and equals the
// correctly rounded sum where ordinary double addition loses everything.
#include <algorithm>
#include <random>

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
