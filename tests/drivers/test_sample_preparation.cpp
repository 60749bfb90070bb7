// Sample preparation and local cohesion as a user meets them, through `geospar run`:
// radius growth reaches the requested porosity within 0.01 in a box and in a
// trench-shaped polygon (measured independently: the fraction of a fine grid of
// points of the region that no disc covers); wall compaction holds its servo stress
// and reports the porosity it reached, denser with a lower preparation friction; a
// column of the paper's sandy silt stands once its side walls are removed, weighs
// what its unit weight says, while the same column without cohesion collapses; and
// [run.until] stops a run once it has settled.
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
#include "tests/drivers/run_geospar.hpp"
#include "tests/drivers/timeseries_column.hpp"

namespace fs = std::filesystem;
using geospar::test::fresh_dir;
using geospar::core::Polygon;
using geospar::core::Vec2;

namespace {

// Runs geospar on `ranks` ranks and requires success; returns what it printed.
std::string run(const std::string& args, int ranks) {
  const geospar::test::CommandResult r = geospar::test::run_geospar(args, ranks);
  INFO(r.output);
  REQUIRE(r.status == 0);
  return r.output;
}

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, hid_t type) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  REQUIRE(set >= 0);
  const hid_t space = H5Dget_space(set);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<T> values(n);
  REQUIRE(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

// Disc snapshot `index` of a run, by disc gid.
struct Discs {
  std::map<std::int64_t, Vec2> position;
  std::map<std::int64_t, double> radius;
};

Discs read_discs(const fs::path& h5, int index) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  char group[64];
  std::snprintf(group, sizeof group, "/snapshots/discs/%06d/", index);
  const auto gid = read_dataset<std::int64_t>(file, std::string(group) + "gid", H5T_NATIVE_INT64);
  const auto x = read_dataset<double>(file, std::string(group) + "position", H5T_NATIVE_DOUBLE);
  const auto r = read_dataset<double>(file, std::string(group) + "radius", H5T_NATIVE_DOUBLE);
  H5Fclose(file);
  Discs d;
  for (std::size_t i = 0; i < gid.size(); ++i) {
    d.position[gid[i]] = Vec2(x[2 * i], x[2 * i + 1]);
    d.radius[gid[i]] = r[i];
  }
  return d;
}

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

// Fraction of the points of a square grid (spacing h) inside the polygon that no disc covers.
double sampled_porosity(const Polygon& region, const Discs& discs, double h) {
  Vec2 lo, hi;
  geospar::core::polygon_bounds(region, lo, hi);
  // Discs binned in columns of width 4h… any disc covering a point lies within r_max of it.
  double r_max = 0.0;
  for (const auto& [gid, r] : discs.radius) r_max = std::max(r_max, r);
  const auto nx = static_cast<std::size_t>(std::ceil((hi.x() - lo.x()) / h));
  const auto ny = static_cast<std::size_t>(std::ceil((hi.y() - lo.y()) / h));
  const double cell = 2.0 * r_max;
  const auto cx = static_cast<std::size_t>(std::ceil((hi.x() - lo.x()) / cell)) + 1;
  const auto cy = static_cast<std::size_t>(std::ceil((hi.y() - lo.y()) / cell)) + 1;
  std::vector<std::vector<std::int64_t>> bins(cx * cy);
  auto bin_of = [&](const Vec2& p) {
    const auto i = static_cast<std::size_t>(std::clamp((p.x() - lo.x()) / cell, 0.0, static_cast<double>(cx - 1)));
    const auto j = static_cast<std::size_t>(std::clamp((p.y() - lo.y()) / cell, 0.0, static_cast<double>(cy - 1)));
    return std::pair{i, j};
  };
  for (const auto& [gid, x] : discs.position) {
    const auto [i, j] = bin_of(x);
    bins[j * cx + i].push_back(gid);
  }
  std::size_t inside = 0;
  std::size_t empty = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const Vec2 p = lo + Vec2((static_cast<double>(i) + 0.5) * h, (static_cast<double>(j) + 0.5) * h);
      if (!geospar::core::polygon_contains(region, p)) continue;
      ++inside;
      const auto [bi, bj] = bin_of(p);
      bool covered = false;
      for (std::size_t b = bj > 0 ? bj - 1 : 0; b <= std::min(bj + 1, cy - 1) && !covered; ++b)
        for (std::size_t a = bi > 0 ? bi - 1 : 0; a <= std::min(bi + 1, cx - 1) && !covered; ++a)
          for (const std::int64_t gid : bins[b * cx + a]) {
            const double r = discs.radius.at(gid);
            if ((discs.position.at(gid) - p).squaredNorm() <= r * r) {
              covered = true;
              break;
            }
          }
      empty += covered ? 0 : 1;
    }
  REQUIRE(inside > 100000);
  return static_cast<double>(empty) / static_cast<double>(inside);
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
  double width = 0.0;  // final horizontal extent of the discs, m
};

Motion column_motion(const fs::path& h5, int last, double far) {
  const Discs a = read_discs(h5, 0);
  const Discs b = read_discs(h5, last);
  std::vector<double> moves;
  double lo = 1e300;
  double hi = -1e300;
  for (const auto& [gid, x] : a.position) {
    const Vec2 y = b.position.at(gid);
    moves.push_back((y - x).norm());
    lo = std::min(lo, y.x() - b.radius.at(gid));
    hi = std::max(hi, y.x() + b.radius.at(gid));
  }
  std::sort(moves.begin(), moves.end());
  Motion m;
  m.median = moves[moves.size() / 2];
  m.moved_fraction = static_cast<double>(moves.end() - std::upper_bound(moves.begin(), moves.end(), far)) /
                     static_cast<double>(moves.size());
  m.width = hi - lo;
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
    // carry the same normal force; the walls stay frictionless during preparation.
    CHECK(last_value(out, "top.stress") == Approx(50.0e3).epsilon(0.01));
    CHECK(last_value(out, "right.stress") == Approx(50.0e3).epsilon(0.01));
    CHECK(-last_value(out, "bottom.fy") == Approx(last_value(out, "top.fy")).epsilon(0.02));
    CHECK(-last_value(out, "left.fx") == Approx(last_value(out, "right.fx")).epsilon(0.02));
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
  const Motion silt = column_motion(dir / "silt.h5", 1, small_radius);
  const Motion loose = column_motion(dir / "sand.h5", 1, small_radius);
  INFO("cohesive: median " << silt.median << " m, moved " << silt.moved_fraction << ", width " << silt.width);
  INFO("cohesionless: median " << loose.median << " m, moved " << loose.moved_fraction << ", width " << loose.width);
  // Standing: most grains move less than a tenth of a millimetre-scale settlement, few
  // loose grains (unbonded at activation) fall off, and no bond breaks.
  CHECK(silt.median < 1.0e-3);
  CHECK(silt.moved_fraction < 0.1);
  CHECK(silt.width < 0.08 * 1.5);
  CHECK(last_value(dir / "silt.h5", "bonds_intact") > 300);
  CHECK(last_value(dir / "silt.h5", "bonds_broken") == 0.0);
  // At rest on the floor it weighs ρs·g·Σ(disc areas) (tangent discs), ρs set from γ = 18.5 kN/m³.
  const double density = report_value(dir / "silt.h5", "column", "density_kg_per_m3");
  const double porosity = report_value(dir / "silt.h5", "column", "porosity");
  CHECK(density * 9.81 * (1.0 - porosity) == Approx(18.5e3).epsilon(1e-5));  // report printed to 6 digits
  double area = 0.0;
  for (const auto& [gid, r] : read_discs(dir / "silt.h5", 1).radius) area += M_PI * r * r;
  CHECK(-last_value(dir / "silt.h5", "floor.fy") == Approx(density * 9.81 * area).epsilon(0.01));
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
