// Spar element tension and the motion of sheet nodes (DESIGN §2.6; the paper's eq. 1–3):
//   ε_q = (l_q − l0_q)/l0_q,   T_q = max(J·ε_q, 0)        (tension only, eq. 1)
//   m_q·a_q = T_{q−1}·(−e_{q−1}) + T_q·e_q + m_q·g + Σ ξ_k·f_k   (eq. 2–3)
// with e_q the unit vector from node q to q + 1 and f_k the grain contacts' forces on
// the sheet (ξ = 1 − s on the element's first node, s on its second). No bending:
// the nodes are frictionless hinges.
#pragma once

#include "core/bodies/polygon.hpp"
#include "core/sheets/sheet_store.hpp"

namespace geospar::core {

// Strain and tension of every element held (ghost pieces too) at the current node positions.
void update_element_tensions(SheetStore& sheets);

// force_q = T_q·e_q − T_{q−1}·e_{q−1} + contact_force_q + (m_q/s)·g for every node of the
// owned chains (the element before first, then the element after: one fixed order
// per node); m_q/s is the true mass: the chain's mass scale s adds inertia, not weight.
void sum_node_forces(SheetStore& sheets, const Vec2& gravity);

// Leap-frog of the owned chains' nodes from `time` to time + dt with Cundall's local damping α (as
// the bodies, leapfrog.hpp), the chain's own α if it has one, else run_alpha: free nodes
// move under their force; fixed and held nodes stay; driven nodes move at their
// prescribed velocity once time ≥ drive_start and stay before. Fixed, held and driven
// nodes get reaction = −force, the force that holds them to their motion (a driven node
// moves at constant velocity: no inertial term). On a chain with pull_free_across the
// driven node is guided only: its velocity along the pull direction e is prescribed,
// across it (n ⟂ e) it moves under f·n, damped like a free node, and its reaction is
// −(f·e)·e. A guided node is such a driven node whose pull has not started.
void integrate_nodes(SheetStore& sheets, double run_alpha, double dt, double time);

// Ends the preparation of the sheets at `time` (decks hold a pulled node fixed while
// the samples are prepared, with its delay in drive_start): on the owned chains every
// held node is released (release_held_nodes), and every fixed or guided node with a
// drive velocity becomes driven, starting at time + its delay. Returns how many pulls
// were armed.
int start_pulls(SheetStore& sheets, double time);

// The sheets take their place before the pulls start: on the owned chains every held
// node becomes free, and the fixed pulled node (drive velocity ≠ 0) of a chain with
// pull_free_across becomes guided (it settles with the soil, holding no overburden).
// Returns how many held nodes were freed.
int release_held_nodes(SheetStore& sheets);

// A sheet laid on a levelled deposit rests on it: on the owned, laid chains every held
// node at or above `level` whose point (x, level) lies inside `deposit` becomes free.
// The others stay held (until release_held_nodes, or a later deposit they rest on):
// those down a trench face (below the level) and those over a trench's cut, at its lip,
// until its backfill is levelled (resting on no grains, the backfill would press them
// into the cut's edge behind the face's formwork). Returns how many were freed.
int release_laid_nodes_over(SheetStore& sheets, const Polygon& deposit, double level);

// The unit drive direction of node q: its drive velocity over its speed; zero for a
// node without a drive velocity.
Vec2 pull_direction(const SheetStore& sheets, std::size_t node);

// The pull-out tension at a driven node: its reaction along the drive direction
// (positive when it pulls the sheet that way), also while it is held before its
// start; 0 for a node without a drive velocity.
double pull_tension(const SheetStore& sheets, std::size_t node);

// Critical time step of the free and held (free later) nodes of owned chain c: min sqrt(m_q / K_q), K_q =
// J/l0_{q−1} + J/l0_q (its elements) + the larger of its contacts' Σ ξ·kn this step
// and `contact_kn` (the stiffest grain contact the sheet can form: a contact that may
// come). +∞ without free nodes or for a chain not owned here.
double node_critical_time_step(const SheetStore& sheets, std::size_t c, double contact_kn);

// What the time series shows of an owned chain: the pull-out tension at its head
// (the pulled node, or its first node without a pull), the head's position, the
// largest element tension and the tension of the element at the head.
struct SheetReadout {
  double pull_tension = 0.0;          // N/m
  double head_x = 0.0, head_y = 0.0;  // m
  double max_tension = 0.0;           // N/m
  double head_element_tension = 0.0;  // N/m
  // −Σ_q contact_force_q·û over the chain's nodes, û the pull direction: the grains'
  // resistance to the pull, N/m (0 without a pull). The pull tension less it is the
  // sheet's inertia and its nodes' local damping: equal to it in a slow undamped pull.
  double interface_resistance = 0.0;
};
SheetReadout read_sheet(const SheetStore& sheets, std::size_t c);

}  // namespace geospar::core
