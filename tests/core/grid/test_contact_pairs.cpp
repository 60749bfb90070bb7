// The cell-grid Verlet list finds exactly the pairs a brute-force O(N²) search
// finds, each in the rows of both its discs, rows sorted by partner gid.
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
  // Each pair in both rows (every disc is owned here), rows in partner-gid order.
  const auto& rows = st.disc_rows();
  REQUIRE(rows.discs() == st.discs.size());
  std::set<std::pair<std::int64_t, std::int64_t>> found;
  std::size_t entries = 0;
  for (std::size_t d = 0; d < rows.discs(); ++d) {
    std::int64_t previous = -1;
    for (auto e = static_cast<std::size_t>(rows.begin[d]); e < static_cast<std::size_t>(rows.begin[d + 1]); ++e) {
      const std::int64_t partner = st.discs.gid[static_cast<std::size_t>(rows.partner[e])];
      CHECK(partner > previous);
      previous = partner;
      found.insert(std::minmax(st.discs.gid[d], partner));
      ++entries;
    }
  }
  CHECK(entries == 2 * expected.size());
  CHECK(found == expected);
}
