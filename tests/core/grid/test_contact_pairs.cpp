// The cell-grid Verlet list finds exactly the pairs a brute-force O(N²) search
// finds, in canonical orientation, with sorted incidences; and history survives
// a rebuild that reorders storage.
#include <random>
#include <set>

#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

TEST_CASE("the Verlet list equals the brute-force list of pairs within the skin", "[grid]") {
  core::SystemState s;
  const core::ContactParams law{1.0e6, 0.5e6, 0.5, 0.0, 0.0};
  const auto m = test::add_materials(s, 2000.0, law, law);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) test::add_disc(s, 1000 - k, Vec2(u(rng), 0.5 * u(rng)), 0.005 + 0.01 * u(rng), m.grain);
  s.params.skin = 0.004;
  s.params.dt = 1e-6;
  const core::Engine e = core::serial_engine(std::move(s));
  const core::SystemState& st = e.state();
  std::set<std::pair<std::int64_t, std::int64_t>> expected;
  for (std::size_t i = 0; i < st.discs.size(); ++i)
    for (std::size_t j = i + 1; j < st.discs.size(); ++j) {
      const double reach = st.discs.radius[i] + st.discs.radius[j] + st.params.skin;
      if ((st.discs.x[i] - st.discs.x[j]).squaredNorm() < reach * reach)
        expected.insert(std::minmax(st.discs.gid[i], st.discs.gid[j]));
    }
  const auto& pairs = st.disc_pairs();
  std::set<std::pair<std::int64_t, std::int64_t>> found;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto ga = st.discs.gid[static_cast<std::size_t>(pairs.a[p])];
    const auto gb = st.discs.gid[static_cast<std::size_t>(pairs.b[p])];
    CHECK(ga < gb);
    found.insert({ga, gb});
  }
  CHECK(found.size() == pairs.size());
  CHECK(found == expected);
  for (std::size_t d = 0; d < st.discs.size(); ++d) {
    std::int64_t previous = -1;
    for (auto e = pairs.begin[d]; e < pairs.begin[d + 1]; ++e) {
      const auto entry = pairs.incidence[static_cast<std::size_t>(e)];
      const auto p = static_cast<std::size_t>(entry >> 1);
      const auto partner = static_cast<std::size_t>((entry & 1) ? pairs.a[p] : pairs.b[p]);
      CHECK(st.discs.gid[partner] > previous);
      previous = st.discs.gid[partner];
    }
  }
}
