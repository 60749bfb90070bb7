// The shared set-up of deck-driven runs: deck → system → decomposition → preparation
// → cohesion → time step, and the output metadata.
#include "drivers/run_support.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/contact/bond_models.hpp"
#include "core/sheets/element_forces.hpp"
#include "core/storage/units.hpp"
#include "drivers/prepared_store.hpp"
#include "drivers/run_loop.hpp"
#include "drivers/stop_signals.hpp"
#include "geospar/build_info.hpp"
#include "io/deck/deck_reader.hpp"
#include "io/deck/system_deck.hpp"
#include "io/output/exact_number.hpp"
#include "io/output/system_snapshot.hpp"
#include "parallel/mpi/errors.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace geospar::drivers {

namespace {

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
double time_step(const io::RunControl& control, double dt_critical, const char* when) {
  if (control.dt && *control.dt > dt_critical) {
    char msg[256];
    std::snprintf(msg, sizeof msg, "run.dt = %.6g s is above the critical time step estimate %.6g s %s", *control.dt,
                  dt_critical, when);
    throw io::DeckError(control.where + ": " + msg);
  }
  return control.dt ? *control.dt : control.safety * dt_critical;
}

}  // namespace

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

io::Deck open_deck(const RunOptions& options) {
  io::Deck deck = io::Deck::from_file(options.deck);
  for (const std::string& s : options.sets) deck.set(s);
  return deck;
}

io::RunSpec read_run_spec(io::Deck& deck, const std::string& kind, const RunHooks& hooks) {
  const io::DeckTable root = deck.root();
  root.choice("kind", {kind}, "", "the kind of run (\"" + kind + "\" for this command)");
  if (hooks.check_deck) hooks.check_deck(root);
  io::RunSpec spec = io::read_run_spec(root, kind);
  if (hooks.read_deck) hooks.read_deck(root, spec);
  io::check_run_spec(root, spec);
  deck.check_all_keys_used();
  return spec;
}

int collective_status(const RunOptions& options, const parallel::Communicator& mpi, const std::function<int()>& body) {
  try {
    return body();
  } catch (const io::DeckError& e) {
    parallel::report_collective_error(mpi.comm(), e.what());
  } catch (const std::invalid_argument& e) {
    parallel::report_collective_error(mpi.comm(), options.deck + ": " + e.what());
  } catch (const io::CheckpointError& e) {
    parallel::report_collective_error(mpi.comm(), e.what());
  }
  return 2;
}

namespace {

// The decomposition of a run: the deck's, covering its samples.
parallel::DecompositionParams decomposition_of(const io::RunSpec& spec, const std::vector<io::SampleSpec>& samples,
                                               double skin) {
  parallel::DecompositionParams decomposition = spec.decomposition;
  size_for_samples(samples, skin, decomposition);
  return decomposition;
}

// options.restart read into run.checkpoint and checked against this run (its kind and
// resolved deck); the restart's line printed. Throws io::CheckpointError.
const io::Checkpoint& read_restart(const RunOptions& options, const parallel::Communicator& mpi,
                                   const std::string& kind, const std::string& resolved, PreparedRun& run) {
  const io::Checkpoint& c = run.checkpoint.emplace(io::read_checkpoint(mpi.comm(), options.restart));
  if (c.kind != kind)
    throw io::CheckpointError("the checkpoint " + options.restart + " is of a " + c.kind + " run, not a " + kind);
  if (c.resolved_deck != resolved)
    throw io::CheckpointError("the checkpoint " + options.restart + " is of another deck than " + options.deck +
                              " (with its --set values)");
  if (mpi.rank() == 0 && !options.quiet) {
    std::printf("geospar: restart from %s (%s): step %lld, t = %.6g s, written on %d rank(s) by geospar %s (%s)\n",
                options.restart.c_str(), c.stage == io::CheckpointStage::run ? "in the run" : "in the preparation",
                static_cast<long long>(c.step), c.time, c.ranks, c.version.c_str(), c.git_sha.c_str());
    if (c.git_sha != build_info::git_sha)
      std::printf("geospar: warning: this is geospar %s (%s): the run goes on, but not bit for bit as the first\n",
                  build_info::version, build_info::git_sha);
  }
  return c;
}

// The reports of the samples a preparation checkpoint had prepared (its driver stream).
// Throws io::CheckpointError for a stream that does not read back.
std::vector<PreparationReport> prepared_reports(const io::Checkpoint& c, std::size_t samples) {
  core::ByteReader in(c.driver, "checkpoint /driver");
  try {
    std::vector<PreparationReport> prepared = read_reports(in);
    in.expect_end();
    if (prepared.size() > samples) in.fail("more samples prepared than the deck has");
    return prepared;
  } catch (const core::ArchiveError& e) {
    throw io::CheckpointError(e.what());
  }
}

// The checkpoint's engine state resumed on this run's ranks.
void resume_engine(const parallel::Communicator& mpi, const io::Checkpoint& c,
                   const parallel::DecompositionParams& decomposition, PreparedRun& run) {
  core::ResumedState state = c.state();
  run.engine.emplace(parallel::mpi_engine(mpi.comm(), std::move(state.setup), decomposition));
  run.engine->resume(std::move(state.contacts));
}

// The checkpoints of a preparation, each where a sample is prepared (SampleBoundary):
// written when a stop signal came, or when one is due (--checkpoint-every: a multiple
// of N steps passed since the last one; --checkpoint-minutes); every rank agrees
// through one max. After a stop signal's checkpoint the preparation stops there.
class PreparationCheckpoints {
 public:
  PreparationCheckpoints(const RunOptions& options, const parallel::Communicator& mpi, core::Engine& engine,
                         const std::string& kind, const std::string& resolved, std::string output, bool talk)
      : options_(options),
        mpi_(mpi),
        engine_(engine),
        kind_(kind),
        resolved_(resolved),
        output_(std::move(output)),
        talk_(talk),
        last_step_(engine.step_index()),
        last_time_(std::chrono::steady_clock::now()) {}

  bool operator()(const std::vector<PreparationReport>& prepared) {
    const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_time_).count() / 60.0;
    double flags[2] = {stop_signal() != 0 ? 1.0 : 0.0,
                       options_.checkpoint_minutes > 0.0 && minutes >= options_.checkpoint_minutes ? 1.0 : 0.0};
    engine_.global_max(flags);
    const std::int64_t step = engine_.step_index();
    const std::int64_t every = options_.checkpoint_every;
    const bool due = flags[1] > 0.0 || (every > 0 && step / every > last_step_ / every);
    stopped_ = flags[0] > 0.0;
    if (!due && !stopped_) return false;
    core::ByteWriter driver;
    write_reports(driver, prepared);
    const std::string path = io::checkpoint_path(output_, step);
    core::PhaseClock clock(true);
    io::write_preparation_checkpoint(mpi_.comm(), output_, path, kind_, resolved_, engine_.state(), driver.bytes());
    double seconds = 0.0;
    clock.lap(seconds);
    if (talk_) print_checkpoint_written(path, seconds);
    last_step_ = step;
    last_time_ = std::chrono::steady_clock::now();
    return stopped_;
  }
  bool stopped() const { return stopped_; }

 private:
  const RunOptions& options_;
  const parallel::Communicator& mpi_;
  core::Engine& engine_;
  const std::string& kind_;
  const std::string& resolved_;
  std::string output_;
  bool talk_;
  std::int64_t last_step_;
  std::chrono::steady_clock::time_point last_time_;
  bool stopped_ = false;
};

}  // namespace

int prepare_run(const RunOptions& options, const parallel::Communicator& mpi, const io::RunSpec& spec,
                const std::string& resolved, const std::string& preparation_deck, const RunHooks& hooks,
                PreparedRun& run) {
  const bool talk = mpi.rank() == 0 && !options.quiet;
  const int status = collective_status(options, mpi, [&] {
    run.title = spec.title;
    run.control = spec.control;
    run.resolved = resolved;
    // ---- materials and contact table, geometry (a restart: the samples as they were placed) ----
    io::Setup setup = io::build_setup(spec);
    run.samples = std::move(setup.samples);
    const parallel::DecompositionParams decomposition = decomposition_of(spec, run.samples, setup.state.params.skin);
    std::vector<PreparationReport> prepared;
    // The store of prepared states: not for a restart (its state is the checkpoint's) nor a check.
    std::optional<PreparedStore> store;
    std::filesystem::path entry;
    if (options.restart.empty() && !options.check)
      if (const auto folder = prepared_store_folder(options.prepared)) {
        store.emplace(*folder, static_cast<std::uintmax_t>(options.prepared_limit_mb * 1024.0 * 1024.0));
        entry = store->entry_path(spec.kind, preparation_deck);
      }
    std::optional<io::Checkpoint> stored;
    if (store) stored = find_prepared(mpi.comm(), *store, entry, spec.kind, preparation_deck, talk);
    if (stored) {
      resume_engine(mpi, *stored, decomposition, run);
      prepared = prepared_reports(*stored, run.samples.size());
      if (talk)
        std::printf("geospar prepare: the samples as prepared before, restored from %s (step %lld)\n",
                    entry.string().c_str(), static_cast<long long>(stored->step));
      run.output = std::filesystem::absolute(output_path(options, mpi)).string();
    } else if (!options.restart.empty()) {
      const io::Checkpoint& c = read_restart(options, mpi, spec.kind, resolved, run);
      resume_engine(mpi, c, decomposition, run);
      core::ByteReader& in = run.resume.emplace(c.driver, "checkpoint /driver");
      if (c.stage == io::CheckpointStage::preparation) {
        prepared = prepared_reports(c, run.samples.size());
      } else {
        try {
          in.get(run.prepare_steps);
          in.get(run.dt_critical);
        } catch (const core::ArchiveError& e) {
          throw io::CheckpointError(e.what());
        }
      }
      if (options.check && mpi.rank() == 0)
        std::printf("geospar check: %s: kind %s, checkpoint %s at step %lld: ok\n", options.deck.c_str(),
                    spec.kind.c_str(), options.restart.c_str(), static_cast<long long>(c.step));
      if (options.check || c.stage == io::CheckpointStage::run) return 0;
      // In the preparation: it goes on from the next sample, and the output begins as a
      // new run's would, where the checkpoint says.
      run.output = c.output.path;
      run.resume.reset();
      run.checkpoint.reset();
    } else {
      // ---- solver: decomposition, contacts of the initial state, then the time step ----
      run.engine.emplace(parallel::mpi_engine(mpi.comm(), std::move(setup.state), decomposition));
      run.engine->prepare();
      run.engine->set_time_step(time_step(run.control, run.engine->critical_time_step(), "(initial state)"));
      if (options.check) {
        if (mpi.rank() == 0)
          std::printf("geospar check: %s: kind %s, %zu sample(s), %zu wall(s), %zu sheet(s), dt %.4g s: ok\n",
                      options.deck.c_str(), spec.kind.c_str(), run.samples.size(), run.engine->state().walls.size(),
                      run.engine->state().sheets.chains.size(), run.engine->state().params.dt);
        return 0;
      }
      run.output = std::filesystem::absolute(output_path(options, mpi)).string();
    }
    core::Engine& engine = *run.engine;
    // ---- sample preparation, then local cohesion and the time step of the run ----
    PreparationCheckpoints checkpoints(options, mpi, engine, spec.kind, resolved, run.output, talk);
    run.prepared = prepare_samples(engine, run.samples, talk, std::move(prepared), std::ref(checkpoints));
    if (checkpoints.stopped()) return report_checkpointed("geospar prepare", engine, mpi, run.output);
    if (store && !stored) {
      core::ByteWriter reports;
      write_reports(reports, run.prepared);
      store_prepared(mpi.comm(), *store, entry, spec.kind, preparation_deck, engine.state(), reports.bytes(), talk);
    }
    // What the run reads before its first step (its first time-series row) is of the state
    // alone: the same whether it prepared, restored a stored preparation or restarted in one.
    engine.evaluate_forces_of_state();
    engine.remove_formwork();  // what is left of it
    if (hooks.after_preparation) hooks.after_preparation(run);
    if (cohesive_pair(engine.state().table)) engine.activate_cohesion();
    engine.start_pulls();  // each owner its chains
    run.dt_critical = engine.critical_time_step();
    engine.set_time_step(time_step(run.control, run.dt_critical, "(after preparation)"));
    run.prepare_steps = engine.step_index();
    return 0;
  });
  return status;
}

void write_run_values(core::ByteWriter& out, const PreparedRun& run) {
  out.put(run.prepare_steps);
  out.put(run.dt_critical);
}

LoopCheckpoints loop_checkpoints(const RunOptions& options, PreparedRun& run, const std::string& kind,
                                 core::ByteWriter prefix) {
  LoopCheckpoints c;
  c.every_steps = options.checkpoint_every;
  c.every_minutes = options.checkpoint_minutes;
  c.kind = kind;
  c.resolved_deck = run.resolved;
  c.driver_prefix = prefix.take();
  c.resume = run.resume ? &*run.resume : nullptr;
  return c;
}

std::unique_ptr<io::OutputFile> open_output(const RunOptions& options, const parallel::Communicator& mpi,
                                            const PreparedRun& run, const io::RunMetadata& meta) {
  if (!run.checkpoint)
    return std::make_unique<io::OutputFile>(mpi.comm(), run.output.empty() ? output_path(options, mpi) : run.output,
                                            meta);
  try {
    return std::make_unique<io::OutputFile>(mpi.comm(), run.checkpoint->output, run.resolved);
  } catch (const std::exception& e) {
    parallel::report_collective_error(mpi.comm(), "restart from " + options.restart + ": " + e.what());
    return nullptr;
  }
}

int report_checkpointed(const std::string& command, const core::Engine& engine, const parallel::Communicator& mpi,
                        const std::string& output) {
  if (mpi.rank() == 0)
    std::printf(
        "%s: stopped by signal %d at step %lld, checkpoint %s written: not finished (status %d); go on with "
        "--restart %s\n",
        command.c_str(), stop_signal(), static_cast<long long>(engine.step_index()),
        io::checkpoint_path(output, engine.step_index()).c_str(), status_checkpointed,
        io::checkpoint_path(output, engine.step_index()).c_str());
  return status_checkpointed;
}

void print_banner(const PreparedRun& run, const parallel::Communicator& mpi, bool talk) {
  const std::int64_t bodies = run.engine->total_bodies();  // collective: before the rank test
  if (!talk) return;
  const core::SystemState& s = run.engine->state();
  std::printf("geospar %s (%s), %d rank(s) × %d thread(s)\n", build_info::version, build_info::git_sha, mpi.size(),
              thread_count());
  if (!run.title.empty()) std::printf("%s\n", run.title.c_str());
  std::printf("%lld bodies, %zu walls; dt = %.4g s (critical estimate %.4g s)", static_cast<long long>(bodies),
              s.walls.size(), s.params.dt, run.dt_critical);
  if (run.prepare_steps > 0) std::printf(" after %lld preparation steps", static_cast<long long>(run.prepare_steps));
  if (s.bonds_created > 0)
    std::printf("; %lld bonds (%s model)", static_cast<long long>(s.bonds_created),
                std::string(core::bond_model_name(cohesive_pair(s.table)->bond_holds)).c_str());
  std::printf("\n");
  for (const core::SheetChain& c : s.sheets.chains)
    std::printf("sheet '%s': %d nodes, %d elements, J = %.4g N/m, node mass scale %g, node local damping %g%s\n",
                c.name.c_str(), c.node_count, c.node_count - 1, c.stiffness, c.mass_scale,
                c.local_damping.value_or(s.params.local_damping), c.local_damping ? " (its own)" : " (the run's)");
}

std::string output_path(const RunOptions& options, const parallel::Communicator& mpi) {
  // ".h5" is appended to a name without it, so that "-o out/rate-0.25" does not give
  // "out/rate-0.csv" and "out/rate-0.xdmf" beside it (the siblings replace the extension).
  std::string path = options.output.empty()
                         ? (std::filesystem::path("out") / std::filesystem::path(options.deck).stem()).string()
                         : options.output;
  if (std::filesystem::path(path).extension() != ".h5") path.append(".h5");
  if (mpi.rank() == 0 && std::filesystem::path(path).has_parent_path())
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  return path;
}

io::RunMetadata run_metadata(const RunOptions& options, const parallel::Communicator& mpi, const PreparedRun& run,
                             const std::string& kind) {
  io::RunMetadata meta;
  meta.deck_path = options.deck;
  meta.resolved_deck = run.resolved;
  meta.command_line = options.command_line;
  meta.kind = kind;
  meta.version = build_info::version;
  meta.git_sha = build_info::git_sha;
  meta.ranks = mpi.size();
  meta.threads = thread_count();
  const core::SystemState& s = run.engine->state();
  meta.extra = {{"dt", io::exact_number(s.params.dt)}, {"title", run.title}};
  meta.extra.emplace_back("local_damping", io::exact_number(s.params.local_damping));
  meta.extra.emplace_back("bonds_created", std::to_string(s.bonds_created));
  if (const core::ContactParams* c = cohesive_pair(s.table))
    meta.extra.emplace_back("bond_model", std::string(core::bond_model_name(c->bond_holds)));
  for (const PreparationReport& r : run.prepared) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "method=%s clusters=%lld porosity=%.6f unit_weight_N_per_m3=%.6g density_kg_per_m3=%.6g "
                  "steps=%lld unbalanced_force=%.4g settled=%s",
                  r.method.c_str(), static_cast<long long>(r.clusters), r.porosity, r.unit_weight, r.density,
                  static_cast<long long>(r.steps), r.unbalanced_force, r.settled ? "yes" : "no");
    std::string report = text;
    if (r.target_porosity) {
      std::snprintf(text, sizeof text, " bulk_porosity=%.6f target_porosity=%.6f preparation_friction_deg=%.6g %s=%d",
                    *r.bulk_porosity, *r.target_porosity, *r.preparation_friction / units::degree,
                    trials_key(io::preparation_method(r.method)), r.friction_trials);
      report += text;
    }
    if (r.excavated > 0 || r.cut > 0)
      report += " excavated=" + std::to_string(r.excavated) + " cut=" + std::to_string(r.cut);
    report += " gids=" + std::to_string(r.gid_first) + "-" + std::to_string(r.gid_last);
    meta.extra.emplace_back("sample." + r.name, report);
  }
  return meta;
}

}  // namespace geospar::drivers
