// The decomposed step: verbs in a fixed order around the physics phases of DemSystem.
#include "parallel/domain/parallel_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/storage/rigid_layout.hpp"
#include "parallel/mpi/errors.hpp"
#include "parallel/mpi/mpi_check.hpp"
#include "parallel/reduce/exact_allreduce.hpp"

namespace geospar::parallel {

namespace {

// Reach of a body: the farthest point of its discs from its centroid (the largest here).
double body_reach(const core::DemSystem& s) {
  double reach = 0.0;
  for (std::size_t d = 0; d < s.discs.size(); ++d)
    reach = std::max(reach, s.discs.offset[d].norm() + s.discs.radius[d]);
  return reach;
}

}  // namespace

ParallelSystem::ParallelSystem(MPI_Comm comm, core::DemSystem& system, const DecompositionParams& params)
    : comm_(comm), system_(system), params_(params), sheet_halo_(comm) {
  GEOSPAR_MPI(MPI_Comm_rank(comm_, &rank_));
  GEOSPAR_MPI(MPI_Comm_size(comm_, &size_));
}

std::vector<std::int64_t> ParallelSystem::cell_loads() const {
  std::vector<std::int32_t> cells(system_.owned_bodies);
  for (std::size_t k = 0; k < cells.size(); ++k) cells[k] = grid_.cell_of(system_.bodies.x[k]);
  return global_cell_loads(comm_, grid_, cells);
}

void ParallelSystem::prepare() {
  core::DemSystem& s = system_;
  if (!(s.params.skin > 0.0)) throw std::invalid_argument("the Verlet skin must be > 0");
  s.table.check_complete();
  s.owned_bodies = s.bodies.size();
  // Every rank holds the same bodies here: the grid and the loads are the same everywhere.
  core::Vec2 lo = params_.cover_lower;
  core::Vec2 hi = params_.cover_upper;
  for (const core::Vec2& x : s.bodies.x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (!(lo.x() <= hi.x() && lo.y() <= hi.y())) lo = hi = core::Vec2::Zero();  // no body, no cover box
  // Two bodies can touch within a skin only when their centroids are closer than
  // 2·reach + skin, so cells of that side make the 8 neighbour cells hold every
  // possible partner.
  reach_ = body_reach(s);
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &reach_, 1, MPI_DOUBLE, MPI_MAX, comm_));
  const double side = std::max(params_.min_cell_side, 2.0 * reach_ + s.params.skin);
  grid_ = make_decomposition_grid(lo - core::Vec2::Constant(side), hi + core::Vec2::Constant(side), side);
  std::vector<std::int64_t> loads(static_cast<std::size_t>(grid_.cells()), 0);
  for (const core::Vec2& x : s.bodies.x) ++loads[static_cast<std::size_t>(grid_.cell_of(x))];
  partition_ = std::make_unique<CellPartition>(CellPartition::compute(comm_, grid_, loads));
  halo_ = std::make_unique<HaloExchange>(comm_, grid_, *partition_);
  halo_->keep_owned(s);
  sheet_halo_.assign_owners(s.sheets, *partition_);
  s.remember_contacts();
  s.sort_owned_bodies();
  halo_->build_halo(s);
  build_sheet_ghosts();
  s.build_lists();
  compute_forces(false);
  refresh_walls();
  refresh_sheets();
}

void ParallelSystem::rebuild() {
  core::DemSystem& s = system_;
  s.remember_contacts();
  s.drop_ghosts();
  const std::vector<std::int64_t> loads = cell_loads();
  if (size_ > 1 && partition_->imbalance(loads) > params_.rebalance_threshold) {
    *partition_ = CellPartition::compute(comm_, grid_, loads);
    halo_->set_partition(*partition_);
    ++repartitions_;
  }
  halo_->migrate(s);
  s.sort_owned_bodies();
  halo_->build_halo(s);
  build_sheet_ghosts();
  s.build_lists();
}

void ParallelSystem::build_sheet_ghosts() {
  if (!system_.sheets.chains.empty()) sheet_halo_.build(system_.sheets, *partition_, reach_ + system_.params.skin);
}

void ParallelSystem::compute_forces(bool ghost_update) {
  core::DemSystem& s = system_;
  try {
    if (ghost_update) halo_->start_update(s);
    s.compute_interior_forces();
    if (ghost_update) halo_->finish_update(s);
    s.compute_ghost_forces();
  } catch (const core::MissingSheetNode& missing) {
    local_fatal(missing.what(), s.step_index(), missing.node_gid());
  }
}

void ParallelSystem::step() {
  core::DemSystem& s = system_;
  // A disc that moved a whole skin since the build may have missed a partner, and a
  // NaN compares false: both are local errors naming the disc.
  const double local_move = s.max_disc_move();
  if (!(local_move < s.params.skin))
    local_fatal(
        std::isfinite(local_move)
            ? "a disc moved more than the Verlet skin between list builds (time step too large or skin too small)"
            : "a disc position is not finite (the run diverged)",
        s.step_index(), s.farthest_moved_disc());
  // Walls are the same everywhere; sheet nodes are not (each rank holds its own).
  double moves[2] = {local_move, s.max_wall_move()};
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, moves, 2, MPI_DOUBLE, MPI_MAX, comm_));
  const bool stale = s.lists_stale(moves[0], moves[1]);
  if (stale) rebuild();
  compute_forces(!stale);
  // Servo walls need this step's global resultants; otherwise they are summed only
  // when someone looks (diagnostics, outputs). Asked every step: a driver may switch a
  // wall to servo between steps (a consolidation, the pull-out's surcharge plate).
  if (std::any_of(s.walls.begin(), s.walls.end(),
                  [](const core::Wall& w) { return w.motion == core::WallMotion::servo; }))
    refresh_walls();
  refresh_sheets();
  s.integrate_owned();
  if (!s.sheets.chains.empty()) sheet_halo_.forward(s.sheets);
  s.move_walls();
  s.advance_clock();
}

void ParallelSystem::refresh_walls() {
  system_.wall_partial_sums(wall_sums_);
  exact_allreduce(comm_, wall_sums_);
  system_.set_wall_sums(wall_sums_);
}

void ParallelSystem::refresh_sheets() {
  if (system_.sheets.chains.empty()) return;
  sheet_halo_.reverse(system_.sheet_node_sums());
  system_.set_sheet_sums(system_.sheet_node_sums());
}

core::Diagnostics ParallelSystem::diagnostics() {
  halo_->update_halo(system_);
  refresh_walls();
  core::DiagnosticSums sums = system_.diagnostic_sums();
  core::ExactSum exact[4] = {sums.kinetic_energy, sums.elastic_energy, sums.body_unbalance, sums.contact_force};
  exact_allreduce(comm_, exact);
  sums.kinetic_energy = exact[0];
  sums.elastic_energy = exact[1];
  sums.body_unbalance = exact[2];
  sums.contact_force = exact[3];
  std::int64_t counts[6] = {sums.disc_contacts, sums.wall_contacts, sums.sheet_contacts,
                            sums.discs,         sums.bodies,        sums.bonds_intact};
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, counts, 6, MPI_INT64_T, MPI_SUM, comm_));
  sums.disc_contacts = counts[0];
  sums.wall_contacts = counts[1];
  sums.sheet_contacts = counts[2];
  sums.discs = counts[3];
  sums.bodies = counts[4];
  sums.bonds_intact = counts[5];
  exact_allreduce(comm_, sums.interface_normal);
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, sums.interface_contacts.data(),
                            static_cast<int>(sums.interface_contacts.size()), MPI_INT64_T, MPI_SUM, comm_));
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, sums.interface_sliding.data(),
                            static_cast<int>(sums.interface_sliding.size()), MPI_INT64_T, MPI_SUM, comm_));
  // Each chain is read by its owner, −∞ elsewhere: the max is the owner's value.
  constexpr int readout_doubles = sizeof(core::SheetReadout) / sizeof(double);
  static_assert(sizeof(core::SheetReadout) == readout_doubles * sizeof(double));
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, sums.sheets.data(), readout_doubles * static_cast<int>(sums.sheets.size()),
                            MPI_DOUBLE, MPI_MAX, comm_));
  return core::finish_diagnostics(sums, system_.bonds_created);
}

void ParallelSystem::activate_cohesion() {
  core::BondActivation made = system_.mark_bonds();
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &made.bonds, 1, MPI_INT64_T, MPI_SUM, comm_));
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &made.max_break_gap, 1, MPI_DOUBLE, MPI_MAX, comm_));
  core::check_bond_gap(made.max_break_gap, system_.params.skin);
  system_.bonds_created += made.bonds;
}

void ParallelSystem::add_bodies(core::DemSystem& incoming) {
  core::DemSystem& s = system_;
  const double incoming_reach = body_reach(incoming);  // the same on every rank
  if (2.0 * incoming_reach + s.params.skin > grid_.side)
    throw std::invalid_argument(
        "new bodies are larger than the decomposition cells allow: set parallel.min_cell_side "
        "to at least 2·(body reach) + skin");
  reach_ = std::max(reach_, incoming_reach);
  s.remember_contacts();
  rebuild_in_place(&incoming);
}

int ParallelSystem::remove_formwork(const std::string& after_sample) {
  core::DemSystem& s = system_;
  s.remember_contacts();  // wall contacts are keyed by wall gid: the removed walls' are never looked up
  const std::size_t before = s.walls.size();
  std::erase_if(s.walls, [&](const core::Wall& w) { return w.formwork && w.removed_after == after_sample; });
  const auto removed = static_cast<int>(before - s.walls.size());
  if (removed == 0) return 0;  // the same on every rank: every rank holds every wall
  rebuild_in_place(nullptr);
  return removed;
}

int ParallelSystem::lay_sheets(const std::string& after_sample) {
  core::DemSystem& s = system_;
  int laid = 0;
  for (core::SheetChain& c : s.sheets.chains)  // every rank holds every chain's metadata
    if (!c.laid && c.laid_after == after_sample) {
      c.laid = true;
      ++laid;
    }
  if (laid == 0) return 0;
  s.remember_contacts();
  rebuild_in_place(nullptr);
  return laid;
}

std::int64_t ParallelSystem::remove_bodies_above(std::int64_t gid_first, std::int64_t gid_last, double level) {
  core::DemSystem& s = system_;
  s.remember_contacts();  // contacts are keyed by gids: the removed bodies' are never looked up
  s.drop_ghosts();
  std::vector<char> keep(s.bodies.size(), 1);
  std::int64_t removed = 0;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    if (s.bodies.gid[k] < gid_first || s.bodies.gid[k] >= gid_last) continue;
    const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    for (std::size_t d = first; d < first + static_cast<std::size_t>(s.bodies.disc_count[k]); ++d)
      if (s.discs.x[d].y() + s.discs.radius[d] > level) keep[k] = 0;
    removed += keep[k] ? 0 : 1;
  }
  std::vector<std::int32_t> order, disc_order;
  std::vector<char> scratch;
  core::keep_bodies(s.bodies, s.discs, keep, order, disc_order, scratch);
  s.owned_bodies = s.bodies.size();
  rebuild_in_place(nullptr);
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &removed, 1, MPI_INT64_T, MPI_SUM, comm_));
  return removed;
}

void ParallelSystem::rebuild_in_place(core::DemSystem* incoming) {
  core::DemSystem& s = system_;
  s.drop_ghosts();
  if (incoming) halo_->insert_owned(s, *incoming);
  s.sort_owned_bodies();
  halo_->build_halo(s);
  build_sheet_ghosts();
  s.build_lists();
  compute_forces(false);
  refresh_walls();
  refresh_sheets();
}

double ParallelSystem::global_sum(const core::ExactSum& local) const {
  core::ExactSum sum = local;
  exact_allreduce(comm_, std::span(&sum, 1));
  return sum.value();
}

double ParallelSystem::global_max(double local) const {
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &local, 1, MPI_DOUBLE, MPI_MAX, comm_));
  return local;
}

void ParallelSystem::global_max(std::span<double> local) const {
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, local.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_MAX, comm_));
}

double ParallelSystem::top_of_bodies(std::int64_t gid_first, std::int64_t gid_last) const {
  const core::DemSystem& s = system_;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.owned_bodies; ++k) {
    if (s.bodies.gid[k] < gid_first || s.bodies.gid[k] >= gid_last) continue;
    const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    for (std::size_t d = first; d < first + static_cast<std::size_t>(s.bodies.disc_count[k]); ++d)
      top = std::max(top, s.discs.x[d].y() + s.discs.radius[d]);
  }
  return global_max(top);
}

double ParallelSystem::critical_time_step() const {
  double dt = system_.critical_time_step();  // +∞ on a rank with no body and no free sheet node
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &dt, 1, MPI_DOUBLE, MPI_MIN, comm_));
  return dt;
}

std::int64_t ParallelSystem::total_bodies() const {
  auto n = static_cast<std::int64_t>(system_.owned_bodies);
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT64_T, MPI_SUM, comm_));
  return n;
}

double ParallelSystem::imbalance() const {
  auto n = static_cast<std::int64_t>(system_.owned_bodies);
  std::int64_t max_n = n;
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &max_n, 1, MPI_INT64_T, MPI_MAX, comm_));
  const std::int64_t total = total_bodies();
  return total > 0 ? static_cast<double>(max_n) * size_ / static_cast<double>(total) : 1.0;
}

}  // namespace geospar::parallel
