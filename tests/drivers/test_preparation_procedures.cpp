// The preparation procedures of the scenarios library, called as a driver calls them
// (deck text → spec → engine → prepare_samples), on one rank and on two: radius growth
// reaches its porosity, a deposit levelled off has no grain above its level, wall
// compaction ends with its servo walls at their stress and the contact friction of
// the deck restored. References: the deck's targets, and the porosity recomputed here
// from the discs' areas (clusters of tangent discs: a body's area is Σ π r²).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include "drivers/run_support.hpp"
#include "drivers/sample_preparation.hpp"
#include "io/deck/deck_reader.hpp"

using namespace geospar;

namespace {

// A box `width` wide (`height` tall) of sand clusters (radius 2 mm): `walls` ([[walls]] tables or nothing),
// `edge_walls` of the sample, and its [sample.preparation] keys.
std::string box_deck(const std::string& gravity, const std::string& walls, bool edge_walls,
                     const std::string& preparation, const std::string& height = "0.05",
                     const std::string& width = "0.05") {
  return R"(kind = "simulation"
[run]
steps = 0
[physics]
gravity = )" +
         gravity +
         R"(
local_damping = 0.3
skin = 0.0005
[[materials]]
name = "sand"
density = 2650.0
[[materials]]
name = "wall"
wall = true
[[contacts]]
pair = ["sand", "sand"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 38.7
[[contacts]]
pair = ["sand", "wall"]
kn_kPa = 5.0e4
ks_kPa = 2.5e4
friction_deg = 0.0
)" + walls +
         R"(
[[sample]]
name = "box"
material = "sand"
region = [[0.0, 0.0], [)" +
         width + ", 0.0], [" + width + ", " + height + R"(], [0.0, )" + height + R"(]]
edge_walls = )" +
         std::string(edge_walls ? "true\nwall_material = \"wall\"" : "false") + R"(
[sample.clusters]
radius = 0.002
seed = 3
[sample.preparation]
)" + preparation;
}

struct Prepared {
  drivers::PreparedRun run;
  int status = 0;
};

// `edit`: a change of the samples read from the deck (a value the deck cannot write exactly).
Prepared prepare(const std::string& text, const std::function<void(io::SampleSpec&)>& edit = {}) {
  const parallel::Communicator mpi = parallel::Communicator::world();
  drivers::RunOptions options;
  options.deck = "procedure.toml";
  options.quiet = true;
  options.prepared = "none";  // `edit` changes what the deck text, the store's key, says
  Prepared p;
  io::Deck deck = io::Deck::from_string(text, options.deck);
  io::RunSpec spec = drivers::read_run_spec(deck, "simulation", {});
  if (edit)
    for (io::SampleSpec& sample : spec.samples) edit(sample);
  p.status = drivers::prepare_run(options, mpi, spec, deck.resolved_toml(), deck.resolved_toml(), {}, p.run);
  return p;
}

// 1 − Σ (disc areas) / region area, over every rank.
double disc_porosity(const core::Engine& engine, double region_area) {
  const core::SystemState& s = engine.state();
  core::ExactSum area;
  for (std::size_t d = 0; d < s.owned_discs(); ++d) area.add(std::numbers::pi * s.discs.radius[d] * s.discs.radius[d]);
  return 1.0 - engine.global_sum(area) / region_area;
}

}  // namespace

TEST_CASE("radius growth brings a box of clusters to its porosity", "[preparation]") {
  Prepared p = prepare(box_deck("[0.0, 0.0]", "", true, R"(method = "radius-growth"
porosity = 0.2
insertion_solid_fraction = 0.25
growth_steps = 2000
settle = { unbalanced_force = 0.05, max_steps = 4000 }
)"));
  REQUIRE(p.status == 0);
  const drivers::PreparationReport& r = p.run.prepared.front();
  CHECK(r.method == "radius-growth");
  CHECK(r.porosity == Approx(0.2).margin(0.01));
  CHECK(disc_porosity(*p.run.engine, 0.05 * 0.05) == Approx(0.2).margin(0.01));
}

TEST_CASE("a deposit levelled off has no grain above its level (but for a settled grain's lift)", "[preparation]") {
  Prepared p = prepare(box_deck("[0.0, -9.81]", "", true, R"(method = "deposition"
porosity = 0.25
layers = 2
fill_height = 0.04
trim_above = 0.03
settle = { unbalanced_force = 0.05, max_steps = 6000 }
)",
                                "0.1"));
  REQUIRE(p.status == 0);
  const core::Engine& engine = *p.run.engine;
  const io::SampleSpec& sample = p.run.samples.front();
  // Settled again after the levelling: a surface grain may be lifted by its neighbours
  // by less than half a large cluster's radius (1 mm); unlevelled the top is near 0.04 m.
  CHECK(engine.top_of_bodies(sample.gid_first, sample.gid_last) <= 0.03 + 0.001);
  CHECK(engine.top_of_bodies(sample.gid_first, sample.gid_last) > 0.02);  // the deposit reached the level
  CHECK(p.run.prepared.front().clusters < sample.count);                  // some were cut
}

TEST_CASE("a soil's sample is prepared as a material of its own and gives it back", "[preparation]") {
  // [soils.sand]: porosity 0.2 (the growth's target) and 5° while it is prepared. During
  // the preparation the sample's discs are the material "sand.preparing"; afterwards they
  // are "sand" again, the table has its two materials and the deck's 38.7°, and the
  // report carries the bulk porosity beside the soil's.
  Prepared p = prepare(box_deck("[0.0, 0.0]", "", true, R"(method = "radius-growth"
growth_steps = 2000
insertion_solid_fraction = 0.25
settle = { unbalanced_force = 0.05, max_steps = 5000 }
[soils.sand]
porosity = 0.2
compaction_friction_deg = 5.0
)"));
  REQUIRE(p.status == 0);
  const core::SystemState& s = p.run.engine->state();
  const int sand = s.table.find("sand");
  CHECK(s.table.count() == 2);
  CHECK(s.table.find("sand.preparing") == -1);
  CHECK(s.table(sand, sand).tan_friction == Approx(std::tan(38.7 * std::numbers::pi / 180.0)));
  for (std::size_t d = 0; d < s.discs.size(); ++d) CHECK(s.discs.material[d] == sand);
  const drivers::PreparationReport& r = p.run.prepared.front();
  REQUIRE(r.target_porosity);
  CHECK(*r.target_porosity == 0.2);
  REQUIRE(r.bulk_porosity);
  CHECK(*r.bulk_porosity > 0.0);
  CHECK(disc_porosity(*p.run.engine, 0.05 * 0.05) == Approx(0.2).margin(1e-9));
}

TEST_CASE("a soil's deposit searched from a friction is the deposit made at the friction it ends at", "[preparation]") {
  // Two deposits at most, from 10°, towards a porosity of 0.15 (denser than 10° makes
  // in this box): the second is made from the restored start, or the first again when it
  // was the nearer. Either way the deposit kept is the one a single deposit at the
  // reported friction makes from the start, bit for bit; and the grains are "sand"
  // again, levelled at their level. The box is 48 mm wide, three columns of the surface
  // measure (four large-disc radii, 16 mm), so that its bulk window is not cut down to
  // nothing by a sliver column at the wall.
  const std::string deck = box_deck("[0.0, -9.81]", "", true, R"(method = "deposition"
layers = 2
fill_height = 0.04
trim_above = 0.03
settle = { unbalanced_force = 0.05, max_steps = 6000 }
[soils.sand]
porosity = 0.15
deposition_friction_deg = 10.0
deposition_trials = 2
)",
                                    "0.1", "0.048");
  Prepared searched = prepare(deck);
  REQUIRE(searched.status == 0);
  const drivers::PreparationReport& r = searched.run.prepared.front();
  CHECK(r.friction_trials >= 2);
  REQUIRE(r.bulk_porosity);
  CHECK(*r.bulk_porosity > 0.1);  // a bulk was measured
  REQUIRE(r.preparation_friction);
  CHECK(*r.preparation_friction < 10.0 * std::numbers::pi / 180.0 + 1e-15);
  const io::SampleSpec& sample = searched.run.samples.front();
  // Levelled at 0.03 m (unlevelled it reaches the fill height, 0.04 m), then settled
  // again: a surface grain may be lifted a little by its neighbours, by less than half a
  // large cluster's radius (1 mm).
  CHECK(searched.run.engine->top_of_bodies(sample.gid_first, sample.gid_last) <= 0.03 + 0.001);
  const core::SystemState& s = searched.run.engine->state();
  for (std::size_t d = 0; d < s.discs.size(); ++d) CHECK(s.discs.material[d] == s.table.find("sand"));

  Prepared once = prepare(deck, [&](io::SampleSpec& spec) {
    spec.tan_friction = std::tan(*r.preparation_friction);
    spec.friction_trials = 1;
  });
  REQUIRE(once.status == 0);
  CHECK(once.run.prepared.front().friction_trials == 1);
  CHECK(*once.run.prepared.front().bulk_porosity == *r.bulk_porosity);
  CHECK(once.run.prepared.front().clusters == r.clusters);
  const auto position_sum = [](const core::Engine& engine) {  // Σ (x + 2y) over the discs, exact
    const core::SystemState& st = engine.state();
    core::ExactSum sum;
    for (std::size_t d = 0; d < st.owned_discs(); ++d) sum.add(st.discs.x[d].x() + 2.0 * st.discs.x[d].y());
    return engine.global_sum(sum);
  };
  CHECK(position_sum(*once.run.engine) == position_sum(*searched.run.engine));
}

TEST_CASE("a soil's deposit too thin to have a bulk is made once", "[preparation]") {
  // Levelled at 6 mm, two clusters of 2 mm deep: its edge bands (one large-disc diameter
  // from the floor and from its surface) leave no bulk, so there is no porosity to search
  // on; the deposit is kept as made, and the report says so.
  Prepared p = prepare(box_deck("[0.0, -9.81]", "", true, R"(method = "deposition"
layers = 1
fill_height = 0.012
trim_above = 0.006
settle = { unbalanced_force = 0.05, max_steps = 6000 }
[soils.sand]
porosity = 0.15
deposition_friction_deg = 10.0
)",
                                "0.1"));
  REQUIRE(p.status == 0);
  const drivers::PreparationReport& r = p.run.prepared.front();
  CHECK(r.friction_trials == 1);
  REQUIRE(r.bulk_porosity);
  CHECK(*r.bulk_porosity == 0.0);
  CHECK(*r.preparation_friction == Approx(10.0 * std::numbers::pi / 180.0).epsilon(1e-14));
}

TEST_CASE("wall compaction holds its stress and gives back the deck's friction", "[preparation]") {
  const std::string walls = R"([[walls]]
name = "bottom"
point = [0.0, 0.0]
normal = [0.0, 1.0]
material = "wall"
length = 0.05
[[walls]]
name = "left"
point = [0.0, 0.0]
normal = [1.0, 0.0]
material = "wall"
length = 0.05
[[walls]]
name = "top"
point = [0.0, 0.05]
normal = [0.0, -1.0]
material = "wall"
length = 0.05
motion = "servo"
servo = { target_stress_kPa = 50.0, gain = 0.5, max_speed = 0.5 }
[[walls]]
name = "right"
point = [0.05, 0.0]
normal = [-1.0, 0.0]
material = "wall"
length = 0.05
motion = "servo"
servo = { target_stress_kPa = 50.0, gain = 0.5, max_speed = 0.5 }
)";
  Prepared p = prepare(box_deck("[0.0, 0.0]", walls, false, R"(method = "compaction"
friction_deg = 5.0
settle = { unbalanced_force = 0.02, max_steps = 30000 }
)"));
  REQUIRE(p.status == 0);
  const core::SystemState& s = p.run.engine->state();
  REQUIRE(p.run.prepared.front().settled);
  for (const core::Wall& w : s.walls)
    if (w.motion == core::WallMotion::servo) CHECK(w.normal_stress() == Approx(50.0e3).epsilon(0.01));
  const int sand = s.table.find("sand");
  CHECK(s.table(sand, sand).tan_friction == Approx(std::tan(38.7 * std::numbers::pi / 180.0)).epsilon(1e-12));
}
