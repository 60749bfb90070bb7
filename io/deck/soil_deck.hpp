// A soil's state, defined once beside its contacts (drivers/decks/soils/*.toml, included
// by the biaxial, calibration and pull-out decks that use it): the porosity every
// preparation of it must reach, the contact friction each preparation is first tried at
// and how often it may be tried again to reach it (servo compaction of a biaxial sample,
// gravity deposition of a pull-out's layers),
// its unit weight, and the Mohr–Coulomb c and φ its calibration gave at that porosity.
// Documented in io/deck/README.md ("[soils.<material>]").
//
//   [soils.<material>]  porosity, compaction_friction_deg, compaction_trials, deposition_friction_deg,
//                       deposition_trials, unit_weight_kN_m3, friction_angle_deg, cohesion_kPa
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/deck/deck_reader.hpp"

namespace geospar::io {

// How far a prepared sample's porosity may lie from its soil's before a warning.
inline constexpr double porosity_tolerance = 0.005;

// Where a deposit's search of its preparation friction ended (DESIGN §2.1): a pull-out's
// deposit of that sample, cluster radius and layer thickness is first tried at it, so
// that a deposit like one prepared before usually needs one trial.
struct FoundDepositFriction {
  std::string sample;      // foundation, trench_backfill, backfill
  double cluster_radius;   // m, the clusters' radius (equal to the deck's)
  double layer_thickness;  // m (equal to the deck's)
  double tan_friction;
};

struct SoilState {
  std::string where;                              // "file:line: key 'soils.sand'": where it is defined
  double porosity = 0.0;                          // the state every preparation reaches (±porosity_tolerance)
  std::optional<double> tan_compaction_friction;  // tan of the contact friction a compaction is first tried at
                                                  // (a radius growth's: not searched)
  int compaction_trials = 6;                      // servo compactions tried at most to reach `porosity` (1: no search)
  std::optional<double> tan_deposition_friction;  // tan of the contact friction a deposit is first tried at
  int deposition_trials = 6;                      // deposits tried at most to reach `porosity` (1: no search)
  std::vector<FoundDepositFriction> found_deposits;  // [[soils.<material>.found_deposits]]
  std::optional<double> unit_weight;                 // N/m³: sets the solid density after preparation
  std::optional<double> friction_angle;              // φ, rad, of its calibration at `porosity`
  std::optional<double> cohesion;                    // c, Pa, of its calibration at `porosity`
};

// The [soils.<material>] table of the deck, when it has one. Throws DeckError.
std::optional<SoilState> read_soil_state(const DeckTable& root, const std::string& material);

}  // namespace geospar::io
