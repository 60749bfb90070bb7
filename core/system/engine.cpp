// The step, written once: the physics phases of SystemState in a fixed order around
// the verbs of the Domain; and the changes of state a driver may ask for between steps.
#include "core/system/engine.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/sheets/element_forces.hpp"

namespace geospar::core {

Engine::Engine(SystemState setup, std::unique_ptr<Domain> domain)
    : state_(std::move(setup)), domain_(std::move(domain)) {
  if (!domain_) throw std::invalid_argument("Engine: no domain");
}

void Engine::prepare() {
  SystemState& s = state_;
  if (!(s.params.skin > 0.0)) throw std::invalid_argument("the Verlet skin must be > 0");
  s.table.check_complete();
  s.owned_bodies = s.bodies.size();
  domain_->decompose(s);
  s.remember_contacts();
  build_lists();
  evaluate_contacts();
}

void Engine::resume(RememberedContacts contacts) {
  SystemState& s = state_;
  if (!(s.params.skin > 0.0)) throw std::invalid_argument("the Verlet skin must be > 0");
  s.table.check_complete();
  s.owned_bodies = s.bodies.size();
  domain_->decompose(s);
  s.pair_builder().remembered() = std::move(contacts.discs);
  s.sheet_pair_builder().remembered() = std::move(contacts.sheets);
  build_lists();
}

void Engine::step() {
  SystemState& s = state_;
  PhaseClock clock(true);
  // A disc that moved a whole skin since the build may have missed a partner, and a
  // NaN compares false: both are faults naming the disc.
  const double local_move = s.max_disc_move();
  if (!(local_move < s.params.skin))
    record_fault(
        std::isfinite(local_move)
            ? "a disc moved more than the Verlet skin between list builds (time step too large or skin too small)"
            : "a disc position is not finite (the run diverged)",
        s.farthest_moved_disc());
  // Walls are the same everywhere; sheet nodes are not (each rank holds its own).
  double moves[3] = {fault_ ? 0.0 : local_move, s.max_wall_move(), fault_ ? 1.0 : 0.0};
  domain_->max(moves);
  clock.lap(profile_.messages_s);
  if (moves[2] > 0.0) {
    if (fault_) domain_->report_local(fault_->what, fault_->step, fault_->gid);
    throw StepFault(fault_ ? fault_->what : "a fault on another rank (its line above)", s.step_index());
  }
  const bool stale = s.lists_stale(moves[0], moves[1]);
  if (stale) {
    rebuild();
    ++profile_.list_builds;
  }
  clock.lap(profile_.rebuild_s);
  compute_forces(!stale, clock);
  // Servo walls need this step's global resultants; otherwise they are summed only
  // when someone looks (diagnostics, outputs). Asked every step: a driver may switch a
  // wall to servo between steps (a consolidation, the pull-out's surcharge plate).
  if (std::any_of(s.walls.begin(), s.walls.end(), [](const Wall& w) { return w.motion == WallMotion::servo; }))
    refresh_walls();
  refresh_sheets();
  clock.lap(profile_.messages_s);
  s.integrate_owned();
  clock.lap(profile_.bodies_s);
  if (!s.sheets.chains.empty()) domain_->forward_sheet_nodes(s);
  clock.lap(profile_.messages_s);
  s.move_walls();
  s.advance_clock();
  clock.lap(profile_.bodies_s);
  ++profile_.steps;
}

void Engine::rebuild() {
  SystemState& s = state_;
  s.remember_contacts();
  s.drop_ghosts();
  domain_->migrate(s);
  build_lists();
}

void Engine::build_lists() {
  state_.sort_owned_bodies();
  domain_->build_halo(state_);
  state_.build_lists();
}

void Engine::evaluate_contacts() {
  PhaseClock between_steps(false);  // not a step: not in the profile
  compute_forces(false, between_steps);
  refresh_walls();
  refresh_sheets();
}

void Engine::evaluate_forces_of_state() {
  SystemState& s = state_;
  domain_->start_forward(s);
  domain_->finish_forward(s);
  SystemState::PairHistories kept = s.pair_histories();
  evaluate_contacts();
  s.restore_pair_histories(std::move(kept));
}

void Engine::rebuild_in_place(SystemState* incoming) {
  SystemState& s = state_;
  s.drop_ghosts();
  if (incoming) domain_->insert_owned(s, *incoming);
  build_lists();
  evaluate_contacts();
}

void Engine::compute_forces(bool forward_ghosts, PhaseClock& clock) {
  SystemState& s = state_;
  try {
    if (forward_ghosts) domain_->start_forward(s);
    clock.lap(profile_.messages_s);
    s.compute_interior_forces();
    clock.lap(profile_.contacts_s);
    if (forward_ghosts) domain_->finish_forward(s);
    clock.lap(profile_.messages_s);
    s.compute_ghost_forces();
    clock.lap(profile_.contacts_s);
  } catch (const MissingSheetNode& missing) {
    record_fault(missing.what(), missing.node_gid());
  }
}

void Engine::record_fault(const std::string& what, std::int64_t gid) {
  if (!fault_) fault_ = Fault{what, state_.step_index(), gid};
}

void Engine::refresh_walls() {
  state_.wall_partial_sums(wall_sums_);
  domain_->sum(wall_sums_);
  state_.set_wall_sums(wall_sums_);
}

void Engine::refresh_sheets() {
  if (state_.sheets.chains.empty()) return;
  domain_->reverse_sheet_sums(state_);
  state_.set_sheet_sums(state_.sheet_node_sums());
}

Diagnostics Engine::diagnostics() {
  SystemState& s = state_;
  domain_->start_forward(s);
  domain_->finish_forward(s);
  refresh_walls();
  DiagnosticSums sums = s.diagnostic_sums();
  domain_->sum(sums.exact);
  domain_->sum(sums.count);
  domain_->sum(sums.interface_normal);
  domain_->sum(sums.interface_contacts);
  domain_->sum(sums.interface_sliding);
  // Each chain is read by its owner, −∞ elsewhere: the max is the owner's value.
  constexpr double SheetReadout::*readout_fields[] = {&SheetReadout::pull_tension,
                                                      &SheetReadout::head_x,
                                                      &SheetReadout::head_y,
                                                      &SheetReadout::max_tension,
                                                      &SheetReadout::head_element_tension,
                                                      &SheetReadout::interface_resistance};
  static_assert(sizeof(SheetReadout) == std::size(readout_fields) * sizeof(double), "a readout field is not reduced");
  std::vector<double> readouts;
  for (const SheetReadout& r : sums.sheets)
    for (const auto field : readout_fields) readouts.push_back(r.*field);
  domain_->max(readouts);
  auto next = readouts.begin();
  for (SheetReadout& r : sums.sheets)
    for (const auto field : readout_fields) r.*field = *next++;
  return finish_diagnostics(sums, s.bonds_created);
}

void Engine::restore(SystemState earlier) {
  state_ = std::move(earlier);
  rebuild();
}

void Engine::activate_cohesion() {
  BondActivation made = state_.mark_bonds();
  domain_->sum(std::span(&made.bonds, 1));
  made.max_break_gap = domain_->max(made.max_break_gap);
  check_bond_gap(made.max_break_gap, state_.params.skin);
  state_.bonds_created += made.bonds;
}

void Engine::add_bodies(SystemState& incoming) {
  state_.remember_contacts();
  rebuild_in_place(&incoming);
}

int Engine::remove_formwork(const std::string& after_sample) {
  SystemState& s = state_;
  s.remember_contacts();  // wall contacts are keyed by wall gid: the removed walls' are never looked up
  const std::size_t before = s.walls.size();
  std::erase_if(s.walls, [&](const Wall& w) { return w.formwork && w.removed_after == after_sample; });
  const auto removed = static_cast<int>(before - s.walls.size());
  if (removed == 0) return 0;  // the same on every rank: every rank holds every wall
  rebuild_in_place(nullptr);
  return removed;
}

int Engine::lay_sheets(const std::string& after_sample) {
  SystemState& s = state_;
  int laid = 0;
  for (SheetChain& c : s.sheets.chains)  // every rank holds every chain's metadata
    if (!c.laid && c.laid_after == after_sample) {
      c.laid = true;
      ++laid;
    }
  if (laid == 0) return 0;
  s.remember_contacts();
  rebuild_in_place(nullptr);
  return laid;
}

int Engine::place_walls(const std::string& after_sample) {
  SystemState& s = state_;
  const std::size_t before = s.walls.size();
  WallStore still_waiting;
  for (Wall& w : s.waiting_walls) (w.placed_after == after_sample ? s.walls : still_waiting).push_back(std::move(w));
  s.waiting_walls = std::move(still_waiting);
  const auto placed = static_cast<int>(s.walls.size() - before);
  if (placed == 0) return 0;  // the same on every rank: every rank holds every wall
  s.remember_contacts();
  rebuild_in_place(nullptr);
  return placed;
}

namespace {

// 1 for each disc of the bodies with gid in [gid_first, gid_last) that `marks` holds for
// (its centre, its radius); with `whole_bodies`, for every disc of a body one of whose
// discs it holds for. The state holds no ghosts.
std::vector<char> marked_discs(const SystemState& s, std::int64_t gid_first, std::int64_t gid_last,
                               const std::function<bool(const Vec2&, double)>& marks, bool whole_bodies) {
  std::vector<char> marked(s.discs.size(), 0);
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    if (s.bodies.gid[k] < gid_first || s.bodies.gid[k] >= gid_last) continue;
    const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    const auto last = first + static_cast<std::size_t>(s.bodies.disc_count[k]);
    bool any = false;
    for (std::size_t d = first; d < last; ++d) {
      marked[d] = marks(s.discs.x[d], s.discs.radius[d]) ? 1 : 0;
      any = any || marked[d];
    }
    if (whole_bodies && any)
      std::fill(marked.begin() + static_cast<std::ptrdiff_t>(first), marked.begin() + static_cast<std::ptrdiff_t>(last),
                1);
  }
  return marked;
}

}  // namespace

CutCount Engine::take_discs(std::int64_t gid_first, std::int64_t gid_last,
                            const std::function<bool(const Vec2&, double)>& removes, bool whole_bodies) {
  SystemState& s = state_;
  s.remember_contacts();  // contacts are keyed by gids: the removed discs' are never looked up
  s.drop_ghosts();
  const CutCount local =
      core::cut_bodies(s.bodies, s.discs, marked_discs(s, gid_first, gid_last, removes, whole_bodies), s.table);
  s.owned_bodies = s.bodies.size();
  rebuild_in_place(nullptr);
  std::int64_t counts[2] = {local.removed, local.cut};
  domain_->sum(std::span(counts, 2));
  return {counts[0], counts[1]};
}

std::int64_t Engine::remove_bodies(std::int64_t gid_first, std::int64_t gid_last,
                                   const std::function<bool(const Vec2&, double)>& removes) {
  return take_discs(gid_first, gid_last, removes, true).removed;
}

CutCount Engine::cut_bodies(std::int64_t gid_first, std::int64_t gid_last,
                            const std::function<bool(const Vec2&, double)>& removes) {
  return take_discs(gid_first, gid_last, removes, false);
}

void Engine::scale_bodies(double factor, std::int64_t gid_first, std::int64_t gid_last) {
  state_.scale_bodies(factor, gid_first, gid_last);
}

void Engine::set_density(int material, double density, std::int64_t gid_first, std::int64_t gid_last) {
  if (!(density > 0.0)) throw std::invalid_argument("set_density: the density must be > 0");
  state_.scale_density(density / state_.table.density(material), gid_first, gid_last);
  state_.table.set_density(material, density);
}

void Engine::set_disc_material(int material, std::int64_t gid_first, std::int64_t gid_last) {
  if (material < 0 || material >= state_.table.count() || state_.table.density(material) == 0.0)
    throw std::invalid_argument("set_disc_material: not a disc material of the contact table");
  state_.set_disc_material(material, gid_first, gid_last);
}

void Engine::edit_walls(const std::function<void(WallStore&)>& edit) {
  const std::size_t count = state_.walls.size();
  edit(state_.walls);
  if (state_.walls.size() != count)
    throw std::logic_error("Engine::edit_walls: walls are added by the set-up and removed as formwork only");
  update_spanned_lengths(state_.walls);
}

void Engine::set_contact_table(const ContactTable& table) {
  table.check_complete();
  state_.table = table;
  state_.refresh_pair_dashpots();
}

void Engine::set_time_step(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("the time step must be > 0");
  state_.params.dt = dt;
}

void Engine::set_local_damping(double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0)) throw std::invalid_argument("local damping must lie in [0, 1)");
  state_.params.local_damping = alpha;
}

void Engine::release_held_nodes() { core::release_held_nodes(state_.sheets); }

void Engine::release_laid_nodes_over(const core::Polygon& deposit, double level) {
  core::release_laid_nodes_over(state_.sheets, deposit, level);
}

void Engine::start_pulls() { core::start_pulls(state_.sheets, state_.time()); }

double Engine::critical_time_step() const {
  // +∞ on a rank with no body and no free sheet node
  return -domain_->max(-state_.critical_time_step());
}

std::int64_t Engine::total_bodies() const {
  auto n = static_cast<std::int64_t>(state_.owned_bodies);
  domain_->sum(std::span(&n, 1));
  return n;
}

double Engine::imbalance() const {
  const double mine = static_cast<double>(state_.owned_bodies);
  const double most = domain_->max(mine);
  const auto total = static_cast<double>(total_bodies());
  return total > 0.0 ? most * domain_->ranks() / total : 1.0;
}

double Engine::global_sum(const ExactSum& local) const {
  ExactSum sum = local;
  domain_->sum(std::span(&sum, 1));
  return sum.value();
}

double Engine::top_of_bodies(std::int64_t gid_first, std::int64_t gid_last) const {
  const SystemState& s = state_;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.owned_bodies; ++k) {
    if (s.bodies.gid[k] < gid_first || s.bodies.gid[k] >= gid_last) continue;
    const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    for (std::size_t d = first; d < first + static_cast<std::size_t>(s.bodies.disc_count[k]); ++d)
      top = std::max(top, s.discs.x[d].y() + s.discs.radius[d]);
  }
  return global_max(top);
}

}  // namespace geospar::core
