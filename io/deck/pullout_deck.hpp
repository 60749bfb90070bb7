// The geometry of a pull-out deck (kind "pullout", drivers/pullout.cpp), expanded into
// specs: the box walls and the trench's formwork (WallSpecs, placed when the trench is
// dug), the foundation, the trench's backfill (an L or a V) and the cover (SampleSpecs:
// the user's [soil] read as a sample, deposited in layers and levelled off; the
// foundation in the whole box, its trench then dug), the sheet (a SheetLayout: the
// user's [sheet], laid on the levelled foundation). Every key is documented in io/deck/README.md ("Pull-out deck").
//
//   [anchorage]  shape (runout | L | V), runout_length, cover_height, soil_friction_deg
//   [trench]     depth, width
//   [box]        back_length, base_depth, wall_material
//   [pull]       speed, angle_deg, max_displacement, peak_window, peak_drop, peak_drop_distance,
//                profile_displacements, local_damping, [pull.equilibrium] unbalanced_force, max_steps
//   [surcharge]  stress_kPa, gain, integral_gain, max_speed: a servo plate on the cover (optional)
//   [sheet]      what a [[sheets]] table takes but points and pull (copied in)
//   [soil]       layer_thickness, and what a [[sample]] table takes but name, region and
//                the deposition's method, layers, fill_height, trim_above (copied into every sample;
//                the cover's seed is the foundation's + 1, the trench's backfill's + 2)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/anchorage/trench_geometry.hpp"
#include "core/diagnostics/peak_passed.hpp"
#include "core/walls/wall_store.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/deck/run_spec.hpp"
#include "io/deck/sample_deck.hpp"

namespace geospar::io {

struct PulloutSpec {
  core::AnchorageGeometry geometry;
  std::optional<double> soil_friction;  // φ, rad, for K0 in the estimate (trenches)
  double speed = 0.0;                   // m/s
  double head_angle = 0.0;              // β, rad: the pull direction (−cos β, sin β)
  double max_displacement = 0.0;        // m: the cap, when the peak is not passed before
  // T_peak's moving mean and the end of the pull once its peak is passed (m, fraction, m).
  core::PeakPassedCriterion peak{0.005, 0.1, 0.01};
  std::vector<double> profile_displacements;  // m: snapshots when the head passes them
  SettleCriterion equilibrium;                // before the pull
  std::optional<double> pull_damping;         // Cundall α during the pull (else [physics] local_damping)
  bool head_guided = true;                    // the head free across the pull (false: clamped on its line)
  // The surcharge q on the cover: the servo parameters of the plate "surcharge" (a line
  // wall made above the deposits, lowered onto the cover after preparation); none when absent.
  std::optional<core::ServoParams> surcharge;
  double sheet_offset = 0.0;  // m: the sheet's line above the levelled foundation
  // The soil whose displacement measures the mobilised mass: the trench, or the cover
  // over the run-out for a simple run-out.
  core::Vec2 zone_lower = core::Vec2::Zero(), zone_upper = core::Vec2::Zero();
};

// The names of what the expansion makes.
inline constexpr const char* pullout_sheet = "sheet";
inline constexpr const char* pullout_foundation = "foundation";
inline constexpr const char* pullout_trench_backfill = "trench_backfill";  // an L's or a V's
inline constexpr const char* pullout_backfill = "backfill";                // the cover
inline constexpr const char* pullout_surcharge = "surcharge";
inline constexpr const char* pullout_floor = "floor";

// A deck with its own [[walls]], [[sample]], [[sheets]] or [[lattice]] is refused
// (before the shared sections are read). Throws DeckError.
void refuse_own_tables(const DeckTable& root);

// Reads the pull-out tables of a deck whose shared sections are in `run` and appends
// the walls, samples and sheet they describe to it. Throws DeckError.
PulloutSpec expand_pullout(const DeckTable& root, RunSpec& run);

}  // namespace geospar::io
