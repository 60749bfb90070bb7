// The mechanisms of an anchorage's pull-out resistance, read from the state of its sheet
// and of the grains on it: the shear the soil exerts on the run-out's upper and lower
// faces, the tensions either side of the trench's lip, the normal force and shear on each
// trench leg, and the front wall's force on the cover.
//
// The parts of the sheet are the segments of its laid polyline (sheet_path): the run-out
// (head → lip), then the legs (L: the near face; V: the near and the far face). A sheet
// element belongs to the segment nearest its midpoint now (the first of equal ones), so
// the sheet drawn round the lip counts where it lies, not where it was laid. The lip node
// is the first node of the first element of a leg (in chain order; node gids grow from the
// head). A contact pair's force goes to its element's nodes q, q + 1 with the weights
// 1 − s and s (as the sheet feels it, sheet_pairs.hpp); a share on a node before the lip
// node is the run-out's, one past it the legs' (its element's part, the near leg for a
// run-out element past the lip), and one on the lip node is the bend's: the lip's
// reaction, which turns T_out into T_in, counted in neither. So the run-out's nodes hold
//   T_head = R_upper + R_lower + T_in,   and the legs' T_out = R_near + R_far,
// up to the sheet's inertia and its nodes' damping. With f a share's force on the disc, d̂ its part's segment
// direction (away from the head), ℓ̂ = (−d̂_y, d̂_x) its left normal (the backfill's side)
// and σ = ±1 the side of ℓ̂ the contact's normal points to (the side the disc is on):
//   resistance R = Σ −f·d̂    (the grains' force on the sheet against its pull, along the face),
//   normal     N = Σ σ·f·ℓ̂   (across the face, compression positive).
// Along the face, not along each element: the normal forces on a sheet that waves at the
// grains' scale resist the pull too (with the shear, they are what the face holds). On the
// run-out the upper face is σ = +1, the lower face σ = −1. The lip's tensions are those of
// the element before the lip node (the run-out side, T_in) and of the one it starts (T_out).
//
// Ownership: the lip node and the lip's tensions are read by the chain's owner (−∞ on other
// ranks) and combine by max, as the sheet readouts (SheetReadout) are; the pair sums are
// this rank's pairs (each on its disc's owner), given the lip node, and combine by sum.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/anchorage/anchorage_capacity.hpp"
#include "core/diagnostics/exact_sum.hpp"
#include "core/grid/contact_pairs.hpp"
#include "core/sheets/sheet_pairs.hpp"
#include "core/sheets/sheet_store.hpp"
#include "core/storage/disc_store.hpp"
#include "core/walls/wall_store.hpp"

namespace geospar::core {

// Where the mechanisms are read.
struct MechanismSites {
  std::vector<Vec2> path;      // the sheet's laid polyline: head, lip, [apex], end (≤ 3 segments)
  std::size_t chain = 0;       // the sheet's chain
  std::size_t front_wall = 0;  // index of the front wall in the walls
  double cover_base = 0.0;     // y of the foundation's surface s: a disc centred above it is the cover's, m
};

// The mechanisms of one state, global (every rank's share combined), N/m.
struct Mechanisms {
  double upper_resistance = 0.0, lower_resistance = 0.0;    // R of the run-out's faces
  double upper_normal = 0.0, lower_normal = 0.0;            // N of the run-out's faces
  double lip_tension_runout = 0.0;                          // T_in, on the run-out side of the lip node
  double lip_tension_trench = 0.0;                          // T_out, past it down the trench face
  double near_leg_normal = 0.0, near_leg_resistance = 0.0;  // the leg from the lip (both faces)
  double far_leg_normal = 0.0, far_leg_resistance = 0.0;    // a V's second leg (0 otherwise)
  double front_wall_on_cover = 0.0;  // Σ f_x of the front wall on the cover's discs (into the box)
};
// Every field, in one order (window means, checkpoints, attributes).
inline constexpr double Mechanisms::*mechanism_fields[] = {
    &Mechanisms::upper_resistance,   &Mechanisms::lower_resistance,    &Mechanisms::upper_normal,
    &Mechanisms::lower_normal,       &Mechanisms::lip_tension_runout,  &Mechanisms::lip_tension_trench,
    &Mechanisms::near_leg_normal,    &Mechanisms::near_leg_resistance, &Mechanisms::far_leg_normal,
    &Mechanisms::far_leg_resistance, &Mechanisms::front_wall_on_cover};
static_assert(sizeof(Mechanisms) == std::size(mechanism_fields) * sizeof(double), "a mechanism field is not listed");

// The fields as values in mechanism_fields' order, and back (pre: as many values).
std::vector<double> mechanism_values(const Mechanisms& m);
Mechanisms mechanisms_from_values(const std::vector<double>& values);

// This rank's share of the mechanisms.
struct MechanismSums {
  enum Exact : std::size_t {
    upper_resistance,
    lower_resistance,
    upper_normal,
    lower_normal,
    near_leg_normal,
    near_leg_resistance,
    far_leg_normal,
    far_leg_resistance,
    front_wall_on_cover,
    exact_entries
  };
  std::array<ExactSum, exact_entries> exact{};  // combine by sum
  std::array<double, 2> lip{};                  // T_in, T_out: the owner's, −∞ elsewhere (combine by max)
};

// The part of the sheet an element belongs to: the index of the segment of `path`
// nearest its midpoint (0: the run-out).
std::size_t sheet_part(const SheetStore& sheets, std::size_t e, const std::vector<Vec2>& path);

// The lip node's gid on the chain's owner (+∞ without a leg: every node is the run-out's),
// −∞ on other ranks.
double lip_node_gid(const SheetStore& sheets, const MechanismSites& sites);

// This rank's share, from its touching sheet pairs and front-wall pairs given the lip node
// (lip_node_gid, combined) and, on the chain's owner, its element tensions (T_in = T_out =
// 0 without a leg).
MechanismSums mechanism_sums(const SheetStore& sheets, const SheetPairs& sheet_pairs, const DiscStore& discs,
                             const WallPairs& wall_pairs, const MechanismSites& sites, double lip_gid);
// The global mechanisms from the combined sums.
Mechanisms combined_mechanisms(const MechanismSums& combined);

// What the mechanisms say against the frictional estimate's assumptions.
struct MechanismReadouts {
  double face_estimate = 0.0;            // (γ·H + q)·L·tan δ: what each run-out face holds in the estimate, N/m
  double lip_ratio = 0.0;                // T_in / T_out (0 without a leg or without T_out)
  double lip_gain_estimate = 1.0;        // e^(θ·tan δ), θ the lip's bend angle
  std::array<double, 2> leg_pressure{};  // K = σn / σv at mid-depth, σn = N / (2·ℓ) (ℓ the leg's length)
  double assumed_leg_pressure = 0.0;     // the estimate's K (L: K0; V: cos²θ + K0·sin²θ)
  double mobilised_friction = 0.0;       // μ = ΣR / ΣN over the run-out and the legs (0 without normal force)
  // R_upper + R_lower + (T_in / T_out)·(R_near + R_far): the pull the measured components
  // make along the run-out (the legs' shear carried round the lip at its measured gain), N/m.
  double components_sum = 0.0;
  AnchorageCapacity restated;  // frictional_capacity with μ and the measured K
};
MechanismReadouts read_mechanisms(const Mechanisms& m, const AnchorageGeometry& g, const SoilStresses& soil,
                                  double tan_delta, double head_angle);

}  // namespace geospar::core
