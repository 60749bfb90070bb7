// Limit-equilibrium estimates of an anchorage's pull-out capacity, of the frictional
// type (failure by slippage along every face of the sheet; the cohesive-soil mechanism
// of Villard & Chareyre, Can. Geotech. J. 41:1193–1205, 2004, whose own formulas we
// do not have). Assumptions: the soil stresses are those of its self-weight and the
// surcharge at rest, σv = γ·z + q at depth z below the cover's top, the lateral stress
// σh = K0·σv with Jaky's K0 = 1 − sin φ; every face slides (friction tan δ on both
// faces of every leg); no gain at the bends (no capstan effect) and no passive
// resistance of the backfill block; the head force has a horizontal component
// T·cos β and the normal stresses do not change with it.
//   run-out (both faces, z = H):       T_R = 2·(γ·H + q)·L·tan δ
//   L-shaped leg (vertical, depth D):  T_L = 2·K0·(γ·(H + D/2) + q)·D·tan δ
//   V-shaped legs (two, length ℓ = √(D² + B²/4), inclined θ = atan(2D/B)):
//                                      T_V = 2·2·ℓ·σn·tan δ,
//                                      σn = (γ·(H + D/2) + q)·(cos²θ + K0·sin²θ)
//   T = (T_R + T_legs) / cos β
// A second estimate, "with the bend gain", adds the belt-friction (capstan,
// Euler–Eytelwein) gain where the sheet is pulled against a convex edge of the in-situ
// soil, the trench's lip (the corner where the run-out turns into the trench): the
// tension coming from the trench is multiplied there by e^(tan δ·θ), θ the angle of the
// bend (L: π/2; V: θ_V, the legs' inclination), as if the edge were rigid. The V's apex
// gets no gain: there the pulled sheet presses into the backfill above it, which can
// lift, not into in-situ soil. Neither estimate bounds T_max: both are idealisations.
//   L: T = (T_R + e^(tan δ·π/2)·T_L) / cos β
//   V: T = (T_R + e^(tan δ·θ_V)·T_V) / cos β
//
// The same estimate restated with measured values in place of the assumed ones
// (frictional_capacity): a friction μ on every face in place of tan δ, and each leg's own
// K = σn / σv(mid-depth) in place of the assumed one (L: K0; V: cos²θ + K0·sin²θ), so
//   L: T_L = 2·K·σv·D·μ,   V: T_V = 2·ℓ·σv·(K_near + K_far)·μ,   σv = γ·(H + D/2) + q.
#pragma once

#include <array>

#include "core/anchorage/trench_geometry.hpp"

namespace geospar::core {

struct SoilStresses {
  double unit_weight = 0.0;    // γ, N/m³
  double surcharge = 0.0;      // q, Pa
  double soil_friction = 0.0;  // φ, rad (K0 = 1 − sin φ)
};

struct AnchorageCapacity {
  double runout = 0.0;          // T_R, N/m
  double legs = 0.0;            // T_L or T_V, N/m (0 for a run-out)
  double total = 0.0;           // the frictional estimate (T_R + legs)/cos β, N/m
  double with_bend_gain = 0.0;  // with the gain at the trench lip, N/m (= total for a run-out)
};

// tan_delta: the soil–sheet friction; head_angle: β, rad, |β| < π/2.
AnchorageCapacity anchorage_capacity(const AnchorageGeometry& g, const SoilStresses& soil, double tan_delta,
                                     double head_angle);

// The K = σn / σv at the legs' mid-depth that anchorage_capacity assumes on each trench
// leg: K0 = 1 − sin φ on the L's vertical leg, cos²θ + K0·sin²θ on a V's; 0 for a run-out.
double assumed_leg_pressure(const AnchorageGeometry& g, const SoilStresses& soil);

// The estimate with friction μ (a tan) on every face and leg_pressure[i] the K of leg i
// (the L's one leg: [0], [1] unused; the V's near and far legs); the gain at the lip is
// e^(μ·θ). anchorage_capacity(g, soil, tan δ, β) is this with μ = tan δ and both K
// assumed_leg_pressure(g, soil).
AnchorageCapacity frictional_capacity(const AnchorageGeometry& g, const SoilStresses& soil, double friction,
                                      const std::array<double, 2>& leg_pressure, double head_angle);

// The angle θ the sheet turns through at the trench's lip, rad: L: π/2; V: atan(2D/B);
// 0 for a run-out.
double lip_bend_angle(const AnchorageGeometry& g);

}  // namespace geospar::core
