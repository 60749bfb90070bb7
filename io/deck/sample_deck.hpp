// The [[sample]] tables: soil samples of the paper's two-disc clusters inside a
// polygon (a box, a trench, a cover layer) and how they are prepared, read into
// SampleSpecs (their clusters are placed by sample_placement.hpp). Every key is
// documented in io/deck/README.md ("[[sample]]").
//
//   [[sample]]                name, material, region (polygon), edge_walls, wall_material
//   [sample.clusters]         radius, disc_ratio, overlap, size_ratio, number_ratio, spread, seed, count
//   [sample.preparation]      method (radius-growth | deposition | compaction | none), porosity,
//                             insertion_solid_fraction, friction, growth_steps, layers, fill_height,
//                             unit_weight_kN_m3, trim_above
//   [sample.preparation.settle] unbalanced_force, stress_tolerance, max_steps, check_every
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/bodies/cluster_fill.hpp"
#include "core/system/system_state.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/deck/soil_deck.hpp"

namespace geospar::io {

// Steps until the unbalanced-force ratio falls below a threshold and every servo
// wall's stress is within stress_tolerance of its target (checked every check_every
// steps), at most max_steps.
struct SettleCriterion {
  double unbalanced_force = 0.01;
  double stress_tolerance = 0.01;  // relative
  std::int64_t max_steps = 200000;
  std::int64_t check_every = 200;
};

// How a sample is densified; the keyword is the deck's and the outputs' name of it.
enum class PreparationMethod : std::uint8_t { radius_growth, deposition, compaction, none };

struct PreparationMethodName {
  PreparationMethod method;
  std::string_view keyword;
};
inline constexpr std::array<PreparationMethodName, 4> preparation_methods = {{
    {PreparationMethod::radius_growth, "radius-growth"},
    {PreparationMethod::deposition, "deposition"},
    {PreparationMethod::compaction, "compaction"},
    {PreparationMethod::none, "none"},
}};
std::string method_keyword(PreparationMethod method);
PreparationMethod preparation_method(const std::string& keyword);  // throws std::invalid_argument

struct SampleSpec {
  std::string name;
  std::string path;        // "sample[0]": where its deck errors point
  std::string where;       // "file:line: key 'sample[0].region'": placement errors point here
  core::ClusterFill fill;  // region, mix, seed, material; scale and count of the first insertion
  PreparationMethod method = PreparationMethod::none;
  double porosity = 0.0;  // radius-growth: the target; deposition: the estimate that sizes the count
  // The porosity the preparation must reach in the sample's bulk (within
  // porosity_tolerance): the soil's, when its material has a [soils.<material>] table.
  std::optional<double> target_porosity;
  double insertion_solid_fraction = 0.35;  // solid area / area where clusters are inserted at random
  std::int64_t count = 0;                  // clusters of the whole sample
  std::int64_t growth_steps = 0;
  int layers = 1;
  double fill_height = 0.0;            // deposition: the level the sample fills to, m
  std::optional<double> tan_friction;  // contact friction during preparation (default: the contact table's)
  // A deposit or a servo compaction with a target_porosity: the most preparations tried,
  // the friction searched from tan_friction on until its bulk porosity reaches the target
  // (1: no search).
  int friction_trials = 1;
  std::optional<double> unit_weight;  // N/m³: sets the solid density after preparation
  std::optional<double> trim_above;   // m: after densifying, bodies reaching above this level are removed
  // A trench dug in the prepared (levelled, measured) sample: its discs overlapping
  // `trench` are taken away (Engine::cut_bodies: a body across its face keeps the rest of
  // its discs), and the sample lies in `region` from then on (the
  // window of its later measures). The walls placed after it (Wall::placed_after) hold
  // the trench's faces.
  struct Excavation {
    core::Polygon trench;
    core::Polygon region;
  };
  std::optional<Excavation> excavation;
  // Where a laid sheet rests on this sample once it is levelled (its held nodes at or
  // above trim_above over it go free; core::release_laid_nodes_over). Default: its
  // region (after its excavation). A trench's backfill: the trench, whose lip it fills.
  std::optional<core::Polygon> sheet_ground;
  SettleCriterion settle;
  std::optional<int> edge_wall_material;  // segment walls of this material along the region's edges
  bool first_layer_placed = true;         // false: a later deposition, whose first layer its preparation inserts
  std::int64_t gid_first = 0;             // the sample's bodies have gids in [gid_first, gid_last)
  std::int64_t gid_last = 0;
  double largest_reach = 0.0;   // of any of its bodies at the end of preparation, m
  double largest_radius = 0.0;  // of any of its discs at the end of preparation, m
};

// What a generated sample (the pull-out's foundation and backfill) takes from its
// geometry rather than from its table: deposited in `layers`, no edge walls.
struct GeneratedSample {
  std::string name;
  std::string path;   // its messages' name ("sample[0]")
  std::string where;  // where its placement errors point
  core::Polygon region;
  std::uint64_t seed = 1;
  int layers = 1;
  double layer_thickness = 0.0;  // m
  double fill_height = 0.0;      // m
  double trim_above = 0.0;       // m
};

// Reads one [[sample]] table (index: its place in the deck, for the default name), or,
// with `generated`, a table of a sample's other keys (the pull-out's [soil]; it may be
// read more than once, its defaults are not written where they differ between samples).
// The soil state of its material (root's [soils.<material>]) gives its porosity, its
// preparation friction (the deposition's or the compaction's) and unit weight; the
// sample's own keys for them are then refused.
// Throws DeckError naming file, line and key.
SampleSpec read_sample(const DeckTable& root, const DeckTable& t, std::size_t index, const core::ContactTable& table,
                       const core::Vec2& gravity, const GeneratedSample* generated = nullptr);

// Reads every [[sample]] (a compaction only as the last).
std::vector<SampleSpec> read_samples(const DeckTable& root, const core::ContactTable& table, const core::Vec2& gravity);

// The builder's part: appends each sample's edge walls to `walls` (gids from next_gid),
// in sample order.
void add_edge_walls(const std::vector<SampleSpec>& samples, core::WallStore& walls, std::int64_t& next_gid);

}  // namespace geospar::io
