// The engine: the one owner of a run's state (a SystemState) and the one step. A
// single-rank run and a decomposed run are the same engine on another Domain
// (core::SerialDomain, parallel::MpiDomain). Drivers read the state through state()
// and change it only through the verbs below, between steps, identically on every
// rank; each verb re-establishes what the step relies on (lists, ghosts, wall lengths).
// Results do not depend on the number of ranks or threads (DESIGN §4).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/bodies/cut_bodies.hpp"
#include "core/system/domain.hpp"
#include "core/system/state_archive.hpp"
#include "core/system/step_profile.hpp"
#include "core/system/system_state.hpp"

namespace geospar::core {

// A run-time fault that stops the run (thrown by Engine::step on every rank alike, after
// the rank that found it printed it with its rank, step and gid through the Domain): a
// disc that moved a whole skin between list builds, a position that is not finite, a
// ghost sheet node missing. The state is the one the last step left.
class StepFault : public std::runtime_error {
 public:
  StepFault(const std::string& what, std::int64_t step) : std::runtime_error(what), step_(step) {}
  std::int64_t step() const { return step_; }

 private:
  std::int64_t step_;
};

class Engine {
 public:
  // Takes the set-up (the same complete set of bodies, walls and chains on every rank).
  Engine(SystemState setup, std::unique_ptr<Domain> domain);

  // Collective: decompose, build halos and lists, evaluate the initial contacts (no
  // motion), so critical_time_step() sees them. Throws std::invalid_argument (every
  // rank alike) for a skin ≤ 0 or an incomplete contact table.
  void prepare();
  // Collective, instead of prepare() for a state saved between two steps and read back
  // as a set-up (state_archive.hpp): decompose, the lists built with `contacts`' histories,
  // no force evaluated (the next step evaluates them as it would have). The steps after
  // it are those that followed the saved state, bit for bit, on any number of ranks.
  void resume(RememberedContacts contacts);

  // One step. The verbs, in this order:
  //   1. rebuild check: the largest displacement of discs, walls and sheet nodes since
  //      the last build, and whether a rank found a fault, over the ranks; a disc that
  //      moved a whole skin or is not finite is a fault naming it; a fault found on any
  //      rank (here, or in the last step's forces) is a StepFault on every rank;
  //      stale → remember contacts, drop ghosts, migrate, sort owned bodies,
  //              build_halo (bodies, then the sheets' ghost pieces), build lists,
  //              then every contact force;
  //      else  → forward started; interior forces (owned–owned, walls, sheets) while
  //              the messages fly; forward finished; forces of the pairs with a ghost;
  //   2. wall resultants summed over the ranks (this step only when a servo needs them);
  //      reverse: the ghost sheet nodes' contact sums into their owners;
  //   3. integrate owned bodies and owned chains; forward: the advanced sheet nodes to
  //      their ghosts; walls move; the clock advances.
  // Disc pairs need no reverse: each pair with an owned disc is computed on every rank
  // that holds it, in canonical orientation. A missing ghost sheet node is a fault naming
  // the chain, the node gid, the rank and the step (raised at the next step's check).
  void step();

  // Global, exact. Refreshes the ghosts (the elastic energy of a pair with a ghost
  // needs its current position) and the wall resultants first. Collective.
  Diagnostics diagnostics();

  // Every contact force, touching flag, wall resultant and sheet node sum evaluated at the
  // current state, the ghosts refreshed first, the contact histories left as they were: what
  // was derived from the last step's forces becomes a function of the state alone, so an
  // engine that took steps and one resumed from its saved state (whose lists are new and
  // whose pair forces are not saved) read the same from here on. Collective.
  void evaluate_forces_of_state();

  // ---- changes of state between steps (collective; the same arguments on every rank) ----
  // Local cohesion on every touching cohesive pair (DESIGN §2.3); a bond that could
  // outstretch half the skin is std::invalid_argument on every rank.
  void activate_cohesion();
  // Adds the bodies of `incoming` (the same set on every rank, gids new); rebuilds.
  void add_bodies(SystemState& incoming);
  // Takes away the formwork walls whose removed_after is `after_sample` (empty: those
  // removed when every sample is prepared); rebuilds. Returns how many went.
  int remove_formwork(const std::string& after_sample = "");
  // Lays the sheets waiting for `after_sample` (SheetChain::laid_after); rebuilds.
  int lay_sheets(const std::string& after_sample);
  // Places the waiting walls whose placed_after is `after_sample` (in their order, after
  // the walls there are); rebuilds. Returns how many were placed.
  int place_walls(const std::string& after_sample);
  // Removes the bodies with gid in [gid_first, gid_last) of which a disc (centre, radius)
  // satisfies `removes` (a deposit levelled off, a trench excavated); rebuilds. Returns
  // the global number removed.
  std::int64_t remove_bodies(std::int64_t gid_first, std::int64_t gid_last,
                             const std::function<bool(const Vec2& centre, double radius)>& removes);
  // Takes away the discs of the bodies with gid in [gid_first, gid_last) that satisfy
  // `removes` (a trench dug through the grains that straddle its face): a body that
  // loses every disc goes, one that loses some is what is left of it (core::cut_bodies:
  // its gid, the mass properties of its discs left); rebuilds. Returns the global counts.
  CutCount cut_bodies(std::int64_t gid_first, std::int64_t gid_last,
                      const std::function<bool(const Vec2& centre, double radius)>& removes);
  // Growth of the bodies with gid in [gid_first, gid_last) by `factor` in every length
  // (SystemState::scale_bodies); the lists are rebuilt when the growth closes the skin.
  void scale_bodies(double factor, std::int64_t gid_first, std::int64_t gid_last);
  // A new solid density of `material`: the table's density and the mass and inertia of
  // the bodies with gid in [gid_first, gid_last) scale by density / old density.
  void set_density(int material, double density, std::int64_t gid_first, std::int64_t gid_last);
  // The discs of the bodies with gid in [gid_first, gid_last) take `material`, a row of
  // the contact table of the same density (a sample prepared as a material of its own).
  void set_disc_material(int material, std::int64_t gid_first, std::int64_t gid_last);
  // Walls edited by `edit` (motion, velocity, servo, position); their spanned lengths
  // are updated after it. Walls may not be added or removed here.
  void edit_walls(const std::function<void(WallStore&)>& edit);
  // A new contact table (e.g. a preparation friction); checked complete.
  void set_contact_table(const ContactTable& table);
  void set_time_step(double dt);         // s, > 0
  void set_local_damping(double alpha);  // Cundall α ∈ [0, 1)
  void release_held_nodes();             // sheet nodes held until the preparation ends go free
  // A laid sheet's held nodes at or above level over the deposit go free (release_laid_nodes_over).
  void release_laid_nodes_over(const core::Polygon& deposit, double level);
  void start_pulls();  // the driven sheet nodes' pull clocks start now
  // Back to a state this engine held between two steps: `earlier` is a copy of state()
  // taken then on this rank (the clock, bodies, contact histories, walls and sheets of
  // then). Rebuilds (its bodies migrate if the cells have moved since); its forces are
  // those it had, so the steps after it are those that followed it then, bit for bit.
  void restore(SystemState earlier);

  // ---- reads ----
  const SystemState& state() const { return state_; }
  const Domain& domain() const { return *domain_; }
  const StepProfile& profile() const { return profile_; }  // this rank's steps so far
  void reset_profile() { profile_ = {}; }
  std::int64_t step_index() const { return state_.step_index(); }
  double time() const { return state_.time(); }
  double critical_time_step() const;  // global minimum, s
  std::int64_t total_bodies() const;
  double imbalance() const;  // max/mean owned bodies per rank
  // Collective reductions for drivers (which never see a rank): an exact sum, a max, a min.
  double global_sum(const ExactSum& local) const;
  void global_sum(std::span<ExactSum> local) const { domain_->sum(local); }  // element-wise, in place
  double global_max(double local) const { return domain_->max(local); }
  void global_max(std::span<double> local) const { domain_->max(local); }
  double global_min(double local) const { return -domain_->max(-local); }
  // The largest y of a disc surface of the bodies with gid in [first, last) (−∞ if none).
  double top_of_bodies(std::int64_t gid_first, std::int64_t gid_last) const;

 private:
  void rebuild();                                // migrate and build everything
  void rebuild_in_place(SystemState* incoming);  // bodies where they are (+ incoming), then the forces
  // remove_bodies (whole_bodies) and cut_bodies: the discs `removes` marks taken away; rebuilds.
  CutCount take_discs(std::int64_t gid_first, std::int64_t gid_last,
                      const std::function<bool(const Vec2& centre, double radius)>& removes, bool whole_bodies);
  void build_lists();        // owned bodies final: sort them, build the halo (bodies, sheet pieces), the lists
  void evaluate_contacts();  // every contact force (no forward), the wall resultants, the sheet node sums
  void compute_forces(bool forward_ghosts, PhaseClock& clock);  // the contact phase
  void refresh_walls();                                         // wall resultants summed over the ranks
  void refresh_sheets();                                        // sheet node sums, ghosts into owners
  SystemState state_;
  std::unique_ptr<Domain> domain_;
  std::vector<ExactSum> wall_sums_;  // scratch: SystemState::wall_sum_count per wall
  StepProfile profile_;
  // A fault this rank found, raised on every rank at the next rebuild check.
  struct Fault {
    std::string what;
    std::int64_t step = -1, gid = -1;
  };
  std::optional<Fault> fault_;
  void record_fault(const std::string& what, std::int64_t gid);
};

}  // namespace geospar::core
