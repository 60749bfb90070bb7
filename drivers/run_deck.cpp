// geospar run DECK: read deck → materials and contact table → geometry → solver →
// run → report. Every rank reads the same deck and builds the same bodies; the
// decomposition then keeps on each rank the bodies of its cells.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/contact/bond_models.hpp"
#include "core/system/dem_system.hpp"
#include "drivers/commands.hpp"
#include "drivers/sample_preparation.hpp"
#include "geospar/build_info.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/deck/system_deck.hpp"
#include "io/log/progress.hpp"
#include "io/output/output_file.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/domain/parallel_system.hpp"
#include "parallel/mpi/errors.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace geospar::drivers {

namespace {

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

std::string default_output(const std::string& deck) {
  return (std::filesystem::path("out") / std::filesystem::path(deck).stem()).string() + ".h5";
}

// The decomposition must cover the samples' regions (bodies are inserted there later)
// and have cells for their bodies at full size (radius growth).
void size_for_samples(const std::vector<io::SampleSpec>& samples, double skin, parallel::DecompositionParams& p) {
  for (const io::SampleSpec& sample : samples) {
    core::Vec2 lo, hi;
    core::polygon_bounds(sample.fill.region, lo, hi);
    p.cover_lower = p.cover_lower.cwiseMin(lo);
    p.cover_upper = p.cover_upper.cwiseMax(hi);
    p.min_cell_side = std::max(p.min_cell_side, 2.0 * sample.largest_reach + skin);
  }
}

// The first cohesive pair of materials, or nullptr.
const core::ContactParams* cohesive_pair(const core::ContactTable& table) {
  for (int a = 0; a < table.count(); ++a)
    for (int b = a; b < table.count(); ++b)
      if (table.has_pair(a, b) && table(a, b).cohesive()) return &table(a, b);
  return nullptr;
}

// The step the deck asks for, or safety × critical; a deck dt above the critical
// estimate is refused (both numbers in the message).
double time_step(const io::RunControl& control, double dt_critical, const io::DeckTable& root, const char* when) {
  if (control.dt && *control.dt > dt_critical) {
    char msg[256];
    std::snprintf(msg, sizeof msg, "run.dt = %.6g s is above the critical time step estimate %.6g s %s", *control.dt,
                  dt_critical, when);
    throw root.error("run", msg);
  }
  return control.dt ? *control.dt : control.safety * dt_critical;
}

}  // namespace

int run_deck(const RunOptions& options, const parallel::MpiSession& mpi) {
  // ---- read deck: every rank reads and validates the same deck (collective errors) ----
  core::DemSystem system;
  std::vector<io::SampleSpec> samples;
  std::vector<PreparationReport> prepared;
  io::RunControl control;
  std::string resolved;
  std::string title;
  double dt_critical = 0.0;
  parallel::DecompositionParams decomposition;
  std::unique_ptr<parallel::ParallelSystem> domain;
  try {
    io::Deck deck = io::Deck::from_file(options.deck);
    for (const std::string& s : options.sets) deck.set(s);
    const io::DeckTable root = deck.root();
    root.choice("kind", {"simulation"}, "", "the kind of run (\"simulation\"; biaxial and pullout come later)");
    title = root.string_or("title", "", "a one-line description of the run");
    control = io::read_run_control(root);
    // ---- materials and contact table, geometry ----
    io::read_system(root, system, samples);
    decomposition = io::read_decomposition(root);
    size_for_samples(samples, system.params.skin, decomposition);
    deck.check_all_keys_used();
    // ---- solver: decomposition, contacts of the initial state, then the time step ----
    domain = std::make_unique<parallel::ParallelSystem>(mpi.world(), system, decomposition);
    domain->prepare();
    system.params.dt = time_step(control, domain->critical_time_step(), root, "(initial state)");
    // ---- sample preparation, then local cohesion and the time step of the run ----
    prepared = prepare_samples(*domain, samples, mpi.rank() == 0 && !options.quiet);
    if (std::any_of(system.walls.begin(), system.walls.end(), [](const core::Wall& w) { return w.formwork; }))
      domain->remove_formwork();
    if (cohesive_pair(system.table)) domain->activate_cohesion();
    dt_critical = domain->critical_time_step();
    system.params.dt = time_step(control, dt_critical, root, "(after preparation)");
    resolved = deck.resolved_toml();
  } catch (const io::DeckError& e) {
    parallel::report_collective_error(mpi.world(), e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    parallel::report_collective_error(mpi.world(), options.deck + ": " + e.what());
    return 2;
  }
  const std::int64_t prepare_steps = system.step_index();
  const std::int64_t last_step = prepare_steps + (options.steps ? *options.steps : control.steps);
  const bool talk = mpi.rank() == 0 && !options.quiet;
  const std::int64_t bodies = domain->total_bodies();
  if (talk) {
    std::printf("geospar %s (%s), %d rank(s) × %d thread(s)\n", build_info::version, build_info::git_sha, mpi.size(),
                thread_count());
    if (!title.empty()) std::printf("%s\n", title.c_str());
    std::printf("%lld bodies, %zu walls; dt = %.4g s (critical estimate %.4g s); %lld steps",
                static_cast<long long>(bodies), system.walls.size(), system.params.dt, dt_critical,
                static_cast<long long>(last_step - prepare_steps));
    if (prepare_steps > 0) std::printf(" after %lld preparation steps", static_cast<long long>(prepare_steps));
    if (system.bonds_created > 0)
      std::printf("; %lld bonds (%s model)", static_cast<long long>(system.bonds_created),
                  std::string(core::bond_model_name(cohesive_pair(system.table)->bond_holds)).c_str());
    std::printf("\n");
  }

  // ---- output ----
  const std::string path = options.output.empty() ? default_output(options.deck) : options.output;
  if (mpi.rank() == 0 && std::filesystem::path(path).has_parent_path())
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  io::RunMetadata meta;
  meta.deck_path = options.deck;
  meta.resolved_deck = resolved;
  meta.command_line = options.command_line;
  meta.kind = "simulation";
  meta.version = build_info::version;
  meta.git_sha = build_info::git_sha;
  meta.ranks = mpi.size();
  meta.threads = thread_count();
  char numbers[128];
  std::snprintf(numbers, sizeof numbers, "%.17g", system.params.dt);
  meta.extra = {{"dt", numbers}, {"title", title}};
  std::snprintf(numbers, sizeof numbers, "%.17g", system.params.local_damping);
  meta.extra.emplace_back("local_damping", numbers);
  meta.extra.emplace_back("bonds_created", std::to_string(system.bonds_created));
  for (const PreparationReport& r : prepared) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "method=%s clusters=%lld porosity=%.6f unit_weight_N_per_m3=%.6g density_kg_per_m3=%.6g "
                  "steps=%lld unbalanced_force=%.4g settled=%s",
                  r.method.c_str(), static_cast<long long>(r.clusters), r.porosity, r.unit_weight, r.density,
                  static_cast<long long>(r.steps), r.unbalanced_force, r.settled ? "yes" : "no");
    meta.extra.emplace_back("sample." + r.name, text);
  }
  io::OutputFile out(mpi.world(), path, meta);
  out.define_timeseries(io::series_names(system), io::series_units(system));
  io::SystemSnapshot snapshot;
  std::vector<double> row;
  core::Diagnostics last;  // of the last time-series row: the same on every rank
  auto record_series = [&] {
    last = domain->diagnostics();
    io::series_row(system, last, row);
    if (!std::isfinite(last.kinetic_energy))
      parallel::local_fatal("kinetic energy is not finite (the run diverged)", system.step_index());
    out.append_timeseries(row);
  };
  out.write_snapshot(system.step_index(), system.time(), snapshot.discs(system));
  record_series();

  // ---- run ----
  io::Progress progress(prepare_steps, last_step, talk);
  std::int64_t snapshots = 1;
  bool settled = false;
  while (system.step_index() < last_step && !settled) {
    domain->step();
    const std::int64_t step = system.step_index();
    if (step % control.series_every == 0) {
      record_series();
      settled = control.until_unbalanced_force && last.unbalanced_force < *control.until_unbalanced_force;
    }
    if (control.snapshot_every > 0 && step % control.snapshot_every == 0 && step < last_step) {
      out.write_snapshot(step, system.time(), snapshot.discs(system));
      ++snapshots;
    }
    // The kinetic energy of the last time-series row: no collective call on rank 0 alone.
    if (progress.due(step)) progress.print(step, system.time(), "kinetic energy", last.kinetic_energy);
  }
  if (system.step_index() % control.series_every != 0) record_series();
  out.write_snapshot(system.step_index(), system.time(), snapshot.discs(system));
  ++snapshots;
  out.close();

  // ---- report ----
  const core::Diagnostics d = domain->diagnostics();
  if (mpi.rank() == 0)
    std::printf(
        "geospar run: steps=%lld time_s=%.6g kinetic_energy_J_per_m=%.6g contacts_per_disc=%.3f "
        "list_builds=%lld repartitions=%d snapshots=%lld wall_s=%.1f output=%s xdmf=%s csv=%s\n",
        static_cast<long long>(system.step_index()), system.time(), d.kinetic_energy, d.contacts_per_disc,
        static_cast<long long>(system.list_builds()), domain->repartitions(), static_cast<long long>(snapshots),
        progress.elapsed_s(), out.path().c_str(), out.xdmf_path().c_str(), out.csv_path().c_str());
  return 0;
}

}  // namespace geospar::drivers
