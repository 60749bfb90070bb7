// The typed spec of a run: what a deck (or a driver's generated geometry) asks for,
// checked once by the readers (system_deck.hpp), and the one builder that turns it into
// the core::SystemState an engine takes over. Drivers change specs, never deck text.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/bodies/lattice_fill.hpp"
#include "core/system/system_state.hpp"
#include "io/deck/sample_deck.hpp"
#include "parallel/domain/mpi_domain.hpp"

namespace geospar::io {

struct RunControl {
  std::int64_t steps = 0;           // steps run after the samples are prepared
  std::optional<double> dt;         // s; when absent: safety × critical estimate
  double safety = 0.3;              // fraction of the critical time step
  std::int64_t snapshot_every = 0;  // steps between snapshots (0: first and last only)
  std::int64_t series_every = 100;  // steps between time-series rows
  // [run.until]: the run also stops at a time-series row where the unbalanced-force
  // ratio is below this ("settle until").
  std::optional<double> until_unbalanced_force;
  std::string where;  // "file:line: key 'run'": where a refused time step points
};

// One wall: its geometry, material, motion and formwork (made by core::line_wall or
// core::segment_wall; its gid is the builder's).
struct WallSpec {
  core::Wall wall;
  // The names of two walls whose distance along this wall's tangent is its length
  // (resolved by the builder among the walls built before and with it).
  std::optional<std::array<std::string, 2>> length_between;
};

// One geosynthetic sheet ([[sheets]], or the pull-out's): its polyline and the nodes
// held or driven, node indices resolved (0 … nodes − 1).
struct SheetLayout {
  core::SheetSpec sheet;  // name, material, J, areal mass, thickness, element length, mass scale, α
  std::vector<core::Vec2> points;
  std::vector<std::size_t> fixed_nodes;
  struct Pull {
    std::size_t node = 0;
    core::Vec2 velocity = core::Vec2::Zero();  // m/s
    double start_after = 0.0;                  // s from the end of sample preparation
    bool free_across = false;                  // the node follows the soil across the pull
  };
  std::optional<Pull> pull;
  std::optional<std::string> laid_after;  // the sample after whose preparation it is laid
  bool held_while_preparing = false;
};

struct RunSpec {
  std::string kind;   // simulation | pullout | biaxial
  std::string title;  // one line
  RunControl control;
  core::SystemParams params;  // gravity, local damping, skin (dt: chosen after the decomposition)
  std::string skin_where;     // "file:line: key 'physics.skin'": where a skin too wide for the grains points
  core::ContactTable table;   // materials and pairs, complete once checked
  // The material pair of each [[contacts]] entry, in deck order (what calibration tunes).
  std::vector<std::pair<int, int>> contact_pairs;
  std::vector<WallSpec> walls;  // gids 1, 2, … in this order, before the samples' edge walls
  std::vector<SheetLayout> sheets;
  std::vector<SampleSpec> samples;
  std::vector<core::LatticeFill> lattices;
  // Walls whose gids follow every body's: a driver's walls around its sample (the biaxial box).
  std::vector<WallSpec> box_walls;
  parallel::DecompositionParams decomposition;  // [parallel]; sized for the samples by the driver
};

// What the builder makes: the state, and the samples with their gids, first insertion
// and largest reach (placement) filled in.
struct Setup {
  core::SystemState state;
  std::vector<SampleSpec> samples;
};

// Builds the set-up of a checked spec: params, contact table, walls (the spec's, then
// each sample's edge walls), sheets, lattices' bodies, the samples' first clusters,
// then the box walls. Gids: walls, lattices, samples, box walls; sheet nodes from 0.
// Throws DeckError (at the sample's region) when a sample's clusters do not fit, and
// (at the skin) when the skin does not suit the grains (skin_check.hpp).
Setup build_setup(const RunSpec& spec);

}  // namespace geospar::io
