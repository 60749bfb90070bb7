// Sample preparation and local cohesion as a user meets them, through `geospar run`:
// radius growth reaches the requested porosity within 0.01 in a box and in a
// trench-shaped polygon (measured independently: the fraction of a fine grid of
// points of the region that no disc covers); wall compaction holds its servo stress
// and reports the porosity it reached, denser with a lower preparation friction; a
// column of the paper's sandy silt stands once its side walls are removed and weighs
// on the floor its unit weight times its bulk area (its porosity measured on the grid),
// while the same column without cohesion collapses; and [run.until] stops a run once it
// has settled.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/bodies/polygon.hpp"
#include "tests/drivers/disc_snapshot.hpp"
#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/timeseries_column.hpp"

namespace fs = std::filesystem;
using geospar::core::Polygon;
using geospar::core::Vec2;
using geospar::test::Discs;
using geospar::test::fresh_dir;
using geospar::test::read_discs;
using geospar::test::sampled_porosity;

namespace {

// Runs geospar on `ranks` ranks and requires success; returns what it printed.
std::string run(const std::string& args, int ranks) { return geospar::test::run_geospar_ok(args, ranks); }

// `key=value` of a run's preparation report attribute `sample.<name>`.
double report_value(const fs::path& h5, const std::string& sample, const std::string& key) {
  const std::string text = geospar::test::root_attribute(h5, "sample." + sample);
  const auto at =
      text.find(" " + key + "=") != std::string::npos ? text.find(" " + key + "=") + 1 : text.find(key + "=");
  REQUIRE(at != std::string::npos);
  return std::stod(text.substr(at + key.size() + 1));
}

double last_value(const fs::path& h5, const std::string& column) {
  return geospar::test::timeseries_column(h5, column).back();
}

void check_growth(const std::string& deck, const std::string& set, const Polygon& region, double target) {
  const fs::path dir = fresh_dir("preparation-" + fs::path(deck).stem().string());
  const std::string out = run("run " + (fs::path(GEOSPAR_TEST_DECKS) / deck).string() + " -o " +
                                  (dir / "out.h5").string() + " --steps 0 " + set,
                              2);
  CHECK_THAT(out, Catch::Matchers::Contains("method=radius-growth"));
  const Discs discs = read_discs(dir / "out.h5", 0);  // right after preparation
  for (const auto& [gid, x] : discs.position) REQUIRE(geospar::core::polygon_contains(region, x));
  const double porosity = sampled_porosity(region, discs, 0.05 * discs.radius.begin()->second);
  INFO("requested " << target << ", sampled " << porosity);
  CHECK(std::abs(porosity - target) < 0.01);
}

// Median displacement of the discs between the first and last snapshot, and the
// fraction of them that moved more than `far`.
struct Motion {
  double median = 0.0;
  double moved_fraction = 0.0;
  double width = 0.0;       // final horizontal extent of the discs, m
  double bulk_width = 0.0;  // final extent of the 2nd to the 98th percentile of the discs' centres x, m
};

Motion column_motion(const fs::path& h5, int last, double far) {
  const Discs a = read_discs(h5, 0);
  const Discs b = read_discs(h5, last);
  std::vector<double> moves, xs;
  double lo = 1e300;
  double hi = -1e300;
  for (const auto& [gid, x] : a.position) {
    const Vec2 y = b.position.at(gid);
    moves.push_back((y - x).norm());
    xs.push_back(y.x());
    lo = std::min(lo, y.x() - b.radius.at(gid));
    hi = std::max(hi, y.x() + b.radius.at(gid));
  }
  std::sort(moves.begin(), moves.end());
  Motion m;
  m.median = moves[moves.size() / 2];
  m.moved_fraction = static_cast<double>(moves.end() - std::upper_bound(moves.begin(), moves.end(), far)) /
                     static_cast<double>(moves.size());
  m.width = hi - lo;
  std::sort(xs.begin(), xs.end());
  const std::size_t n = xs.size() - 1;
  m.bulk_width = xs[n * 98 / 100] - xs[n * 2 / 100];
  return m;
}

}  // namespace

TEST_CASE("radius growth reaches the requested porosity in a box and in a trench", "[preparation]") {
  const Polygon box{{Vec2(0.0, 0.0), Vec2(0.16, 0.0), Vec2(0.16, 0.16), Vec2(0.0, 0.16)}};
  const std::string as_box =
      "--set 'sample[0].region=[[0.0, 0.0], [0.16, 0.0], [0.16, 0.16], [0.0, 0.16]]' --set "
      "sample[0].preparation.porosity=0.18";
  check_growth("growth-trench.toml", as_box, box, 0.18);
  const Polygon trench{{Vec2(0.0, 0.1), Vec2(0.05, 0.1), Vec2(0.05, 0.0), Vec2(0.11, 0.0), Vec2(0.11, 0.1),
                        Vec2(0.16, 0.1), Vec2(0.16, 0.16), Vec2(0.0, 0.16)}};
  check_growth("growth-trench.toml", "", trench, 0.20);
}

TEST_CASE("a servo lid waits while the layers below it are grown one after the other", "[preparation]") {
  const fs::path dir = fresh_dir("layers-under-servo");
  const std::string deck = (fs::path(GEOSPAR_TEST_DECKS) / "layers-under-servo.toml").string();
  const double lid_start = 0.1;
  {
    // The upper layer inserted and not densified, one settling step: had the lid servoed
    // while the lower layer grew, it would have advanced at its 0.5 m/s through the
    // upper layer's region (to y = 0.066 before this change).
    const fs::path out = dir / "held.h5";
    run("run " + deck + " -o " + out.string() +
            " --quiet --set sample[1].preparation.method='\"none\"' --set sample[1].clusters.count=30 --set "
            "sample[1].preparation.settle.max_steps=1",
        2);
    CHECK(last_value(out, "lid.y") == Approx(lid_start).margin(1e-4));  // one step at 0.5 m/s: < 10 µm
  }
  // Both layers grown: the lid then rests on the upper one at its stress, and each layer
  // fills its own region at the porosity asked.
  const fs::path out = dir / "grown.h5";
  const std::string log = run("run " + deck + " -o " + out.string(), 2);
  CHECK_THAT(log, Catch::Matchers::Contains("sample=lower method=radius-growth clusters=96 porosity=0.2000"));
  CHECK_THAT(log, Catch::Matchers::Contains("settled=yes"));
  const double lid = last_value(out, "lid.y");
  CHECK(last_value(out, "lid.stress") == Approx(20.0e3).epsilon(0.02));
  const Polygon lower{{Vec2(0.0, 0.0), Vec2(0.2, 0.0), Vec2(0.2, 0.049), Vec2(0.0, 0.049)}};
  const Polygon upper{{Vec2(0.0, 0.051), Vec2(0.2, 0.051), Vec2(0.2, lid), Vec2(0.0, lid)}};
  const Discs discs = read_discs(out, 0);
  for (const auto& [gid, x] : discs.position) REQUIRE((x.y() > 0.0 && x.y() < lid));
  const double h = 0.05 * discs.radius.begin()->second;
  const double sampled_lower = sampled_porosity(lower, discs, h), sampled_upper = sampled_porosity(upper, discs, h);
  INFO("sampled porosity: lower " << sampled_lower << ", upper " << sampled_upper);
  CHECK(std::abs(sampled_lower - 0.2) < 0.01);
  CHECK(std::abs(sampled_upper - 0.2) < 0.01);
  // So the servo walls cannot compact any sample but the last: such a deck is refused.
  const geospar::test::CommandResult refused = geospar::test::run_geospar(
      "run " + deck + " -o " + (dir / "refused.h5").string() + " --set sample[0].preparation.method='\"compaction\"'",
      1);
  INFO(refused.output);
  CHECK(refused.status == 2);
  CHECK_THAT(refused.output, Catch::Matchers::Contains("key 'sample[0].preparation.method'"));
  CHECK_THAT(refused.output, Catch::Matchers::Contains("must be the last [[sample]]"));
  CHECK_FALSE(fs::exists(dir / "refused.h5"));
}

TEST_CASE("wall compaction reaches its stress; a lower preparation friction gives a denser sample", "[preparation]") {
  const fs::path dir = fresh_dir("compaction");
  const std::string deck = (fs::path(GEOSPAR_TEST_DECKS) / "compaction-box.toml").string();
  double porosity[2];
  const int friction_deg[2] = {5, 30};
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir / ("mu" + std::to_string(friction_deg[k]) + ".h5");
    const std::string log = run("run " + deck + " -o " + out.string() +
                                    " --set sample[0].preparation.friction_deg=" + std::to_string(friction_deg[k]),
                                2);
    CHECK_THAT(log, Catch::Matchers::Contains("settled=yes"));
    // The servo walls hold 50 kPa (over their 0.1 m length); the fixed walls opposite
    // carry the same normal force but for the grains' net force, which the settle
    // criterion (mean |resultant| < 1 % of the mean contact force) bounds only loosely:
    // 171 bodies against about a dozen contacts per wall, up to ~14 %; measured up to
    // 2.2 % over the trajectories of two kernels' arithmetic, so 5 %. The walls stay
    // frictionless during preparation.
    CHECK(last_value(out, "top.stress") == Approx(50.0e3).epsilon(0.01));
    CHECK(last_value(out, "right.stress") == Approx(50.0e3).epsilon(0.01));
    CHECK(-last_value(out, "bottom.fy") == Approx(last_value(out, "top.fy")).epsilon(0.05));
    CHECK(-last_value(out, "left.fx") == Approx(last_value(out, "right.fx")).epsilon(0.05));
    CHECK(last_value(out, "bottom.fx") == Approx(0.0).margin(1e-9));
    porosity[k] = report_value(out, "box", "porosity");
    // Independently: the grid measure in the box the walls now form.
    const double top = last_value(out, "top.y");
    const double right = last_value(out, "right.x");
    const Polygon box{{Vec2(0.0, 0.0), Vec2(right, 0.0), Vec2(right, top), Vec2(0.0, top)}};
    const double sampled = sampled_porosity(box, read_discs(out, 0), 0.0001);
    INFO("friction " << friction_deg[k] << "°: reported " << porosity[k] << ", sampled " << sampled);
    CHECK(std::abs(sampled - porosity[k]) < 0.01);
  }
  CHECK(porosity[0] < porosity[1] - 0.03);
}

TEST_CASE("a column of the sandy silt stands where the cohesionless column collapses", "[preparation][bond]") {
  const fs::path dir = fresh_dir("column");
  const std::string deck = (fs::path(GEOSPAR_TEST_DECKS) / "column-silt.toml").string();
  const double small_radius = 0.003;
  run("run " + deck + " -o " + (dir / "silt.h5").string() + " --quiet", 2);
  run("run " + deck + " -o " + (dir / "sand.h5").string() +
          " --quiet --set contacts[0].cohesion_normal_kPa=0 --set contacts[0].cohesion_shear_kPa=0",
      2);
  const Motion silt = column_motion(dir / "silt.h5", 1, 2.0 * small_radius);
  const Motion loose = column_motion(dir / "sand.h5", 1, small_radius);
  const double intact = last_value(dir / "silt.h5", "bonds_intact");
  const double broken = last_value(dir / "silt.h5", "bonds_broken");
  INFO("cohesive: median " << silt.median << " m, moved " << silt.moved_fraction << ", width " << silt.width
                           << ", bulk width " << silt.bulk_width << "; bonds intact " << intact << ", broken "
                           << broken);
  INFO("cohesionless: median " << loose.median << " m, moved " << loose.moved_fraction << ", width " << loose.width
                               << ", bulk width " << loose.bulk_width);
  // Standing: the grains stay within a grain of where they were, a few loose ones (unbonded
  // at activation) fall off, the bulk keeps its width and (almost) no bond breaks. How far
  // a standing column settles, slides or tilts is its trajectory's: over 4 runs whose ks
  // differed in its last bits (7500·(1 + k·4·10⁻¹²) kPa, k = 0…3) the median displacement
  // was 0.21–0.54 mm, 2.9–7.2 % of the grains moved more than a small radius (3 mm), a
  // loose grain rolled to 0.127 m (the discs' extent; to 0.189 m at k = 5, a fifth run
  // that passes these bounds); in a build without fused
  // multiply-adds the column slid or tilted by 2.5 mm (median; tests/validation/README.md).
  // The cohesionless column's median was 49–65 mm, 93–95 % of its grains moved more than
  // 3 mm, its extent 0.34–0.40 m. So the bounds lie between the two with a factor of
  // margin either side: median below a small-disc diameter (6 mm: 2.4 × the largest seen
  // standing, 8 × below the collapses), fewer than 20 % of the grains moved more than
  // 6 mm, and 96 % of the discs' centres within 1.5 × the column's width (standing:
  // 0.080 m, collapsed: 0.27 m at k = 3). Its foot carries γH = 4.4 kPa, 40 × below the
  // bonds' Cn = 192 kPa: bonds do not break but an edge grain's (none broke in the 4 runs:
  // at most 1 % of them).
  CHECK(silt.median < 2.0 * small_radius);
  CHECK(silt.moved_fraction < 0.2);
  CHECK(silt.bulk_width < 0.08 * 1.5);
  CHECK(intact > 300);
  CHECK(broken <= 0.01 * intact);
  // At rest, the floor carries the column's weight (the side walls are gone): it must be
  // γ = 18.5 kN/m³ (the deck's) times the column's bulk area, Σ(disc areas)/(1 − n) with
  // the porosity n measured here, not by the code: the grid measure of the column below
  // its loose top (two large-cluster diameters, 24 mm, under the lowest of its 1 cm wide
  // strips' tops, in snapshot 0). Tolerance 3 %: the code measures n in a window reaching
  // higher into the looser top (under the lowest of 24 mm wide strips), which makes the
  // column heavier than γ times its bulk (+1.9 % when written; −1.3 % to +1.1 % over the 4
  // runs above); the floor reaction of a column at rest is its weight within ~0.5 %. At
  // rest: the unbalanced-force ratio below 0.05 (3·10⁻⁵ to 7·10⁻⁴ in 3 of the 4 runs, 0.018
  // in the one whose loose grain still rolled, and its weight +1.1 %). With the porosity
  // window 5 % too large the column weighs +6 %.
  const Discs column = read_discs(dir / "silt.h5", 0);
  double area = 0.0;
  std::vector<double> strip_top(8, 0.0);
  for (const auto& [gid, x] : column.position) {
    const double r = column.radius.at(gid);
    area += M_PI * r * r;  // the two discs of a cluster are tangent: no overlap to remove
    const auto strip = static_cast<std::size_t>(std::clamp(x.x() / 0.01, 0.0, 7.0));
    strip_top[strip] = std::max(strip_top[strip], x.y() + r);
  }
  const double bulk_top = *std::min_element(strip_top.begin(), strip_top.end()) - 0.024;
  REQUIRE(bulk_top > 0.1);
  const Polygon bulk{{Vec2(0.0, 0.0), Vec2(0.08, 0.0), Vec2(0.08, bulk_top), Vec2(0.0, bulk_top)}};
  const double porosity = sampled_porosity(bulk, column, 0.05 * small_radius);
  const double weight = -last_value(dir / "silt.h5", "floor.fy");
  INFO("bulk below y = " << bulk_top << " m: porosity " << porosity << "; floor " << weight << " N/m against "
                         << 18.5e3 * area / (1.0 - porosity) << " N/m");
  CHECK(last_value(dir / "silt.h5", "unbalanced_force") < 0.05);
  CHECK(weight == Approx(18.5e3 * area / (1.0 - porosity)).epsilon(0.03));
  // Collapsing: nearly every grain moves by more than a small radius and the heap spreads.
  CHECK(loose.median > 1.0e-2);
  CHECK(loose.moved_fraction > 0.8);
  CHECK(loose.width > 0.08 * 2.0);
}

TEST_CASE("[run.until] stops a run once the unbalanced-force ratio is below its threshold", "[preparation]") {
  const fs::path dir = fresh_dir("until");
  const fs::path out = dir / "until.h5";
  const std::string log = run("run " + (fs::path(GEOSPAR_TEST_DECKS) / "growth-trench.toml").string() + " -o " +
                                  out.string() + " --set run.steps=100000 --set run.until.unbalanced_force=0.005",
                              1);
  const double steps = last_value(out, "step");
  const double prepared = report_value(out, "trench", "steps");
  CHECK(steps < prepared + 100000);
  CHECK(last_value(out, "unbalanced_force") < 0.005);
}

TEST_CASE("sample deck errors name the key and write nothing", "[preparation][deck]") {
  const fs::path dir = fresh_dir("sample-errors");
  const std::string deck = (fs::path(GEOSPAR_TEST_DECKS) / "growth-trench.toml").string();
  struct Case {
    std::string set;
    std::string message;
  };
  const Case cases[] = {
      {"'sample[0].region=[[0.0, 0.0], [0.1, 0.1], [0.1, 0.0], [0.0, 0.1]]'", "key 'sample[0].region'"},
      {"sample[0].preparation.method='\"shaking\"'", "key 'sample[0].preparation.method'"},
      {"sample[0].clusters.disc_ratio=1.5", "key 'sample[0].clusters.disc_ratio'"},
      {"'physics.gravity=[0.0, 0.0]' --set sample[0].preparation.method='\"deposition\"'", "deposition needs gravity"},
      {"sample[0].clusters.count=100000", "found room"},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / "out.h5";
    const geospar::test::CommandResult r =
        geospar::test::run_geospar("run " + deck + " -o " + out.string() + " --set " + c.set, 2);
    INFO(c.set << "\n" << r.output);
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Matchers::Contains(c.message));
    CHECK_FALSE(fs::exists(out));
  }
}
