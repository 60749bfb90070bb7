// geospar calibrate DECK: the paper's "macroscopic analogy" (§3.2.1; DESIGN §3). read
// deck → a calibration pass (calibration_runs.hpp: biaxial tests at every confining
// stress × seed, side by side on groups of the ranks; Mohr–Coulomb envelopes of the
// peak and large-strain states) → table, states.csv, and one line `c_kPa=… phi_deg=…
// c_stderr_kPa=… phi_stderr_deg=… samples=…` (peak states).
//
// Inverse mode ([calibration.inverse], beyond the paper): given target c and φ, search
// the contact friction angle μ and the local cohesions (Cs/Cn fixed) of one [[contacts]]
// entry of the biaxial deck, one calibration pass per iteration. φ is driven mostly by
// μ and c by Cn, so each parameter follows the secant of its own pair:
//   μ ← μ + (φ* − φ)/sφ,   Cn ← max(Cn + (c* − c)/sc, 0),   Cs = ratio·Cn,
// the slopes sφ = dφ/dμ and sc = dc/dCn starting at 1 and 0.07 (the paper's silt:
// c/Cn = 13/192) and replaced by the measured secant once two passes exist, when it
// is positive (a noisy secant of the wrong sign keeps the previous slope). μ moves at
// most 10° per iteration; a parameter whose measure is within its tolerance is left
// alone. It stops when |φ − φ*| and |c − c*| are both within tolerance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/storage/units.hpp"
#include "drivers/calibration_runs.hpp"
#include "drivers/commands.hpp"
#include "drivers/grouped_runs.hpp"
#include "drivers/run_support.hpp"
#include "drivers/stop_signals.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "io/deck/deck_limits.hpp"
#include "io/deck/deck_reader.hpp"
#include "parallel/mpi/errors.hpp"
#include "parallel/mpi/root_broadcast.hpp"

namespace geospar::drivers {

namespace {

using units::degree;
using units::kPa;

// The tuned parameters of one [[contacts]] entry.
struct ContactParameters {
  double friction_deg = 0.0;
  double cohesion_normal_kPa = 0.0;
  double cohesion_shear_kPa = 0.0;
};

struct InverseSearch {
  double target_c_kPa = 0.0;
  double target_phi_deg = 0.0;
  double c_tolerance_kPa = 2.0;
  double phi_tolerance_deg = 1.0;
  int max_iterations = 8;
  int contact = 0;           // index into the biaxial deck's [[contacts]]
  double shear_ratio = 0.5;  // Cs/Cn
  ContactParameters start;
};

struct CalibrationDeck {
  CalibrationPlan plan;
  std::string title;
  std::optional<InverseSearch> inverse;
};

// The starting contact parameters, read from the biaxial deck (the plan's overrides applied).
void read_start(io::Deck& biaxial, InverseSearch& search, const io::DeckTable& inverse) {
  const std::vector<io::DeckTable> contacts = biaxial.root().array_of_tables("contacts");
  if (search.contact >= static_cast<int>(contacts.size()))
    throw inverse.error("contact", "the biaxial deck has " + std::to_string(contacts.size()) + " [[contacts]] entries");
  const io::DeckTable& c = contacts[static_cast<std::size_t>(search.contact)];
  const io::Range any = io::Range::non_negative();
  search.start.friction_deg = c.real_unit("friction", "deg", degree, any, "the contact friction angle") / degree;
  search.start.cohesion_normal_kPa =
      c.real_unit_opt("cohesion_normal", "kPa", kPa, any, "the local normal cohesion").value_or(0.0) / kPa;
  search.start.cohesion_shear_kPa =
      c.real_unit_opt("cohesion_shear", "kPa", kPa, any, "the local shear cohesion").value_or(0.0) / kPa;
  if (search.start.cohesion_normal_kPa > 0.0)
    search.shear_ratio = search.start.cohesion_shear_kPa / search.start.cohesion_normal_kPa;
  search.shear_ratio = inverse.real_or("cohesion_shear_ratio", search.shear_ratio, io::Range::non_negative(),
                                       "Cs/Cn, fixed during the search (default: the deck's, else 0.5)");
}

InverseSearch read_inverse(const io::DeckTable& t, io::Deck& biaxial) {
  InverseSearch s;
  s.target_c_kPa = t.real("target_c_kPa", io::Range::non_negative(), "the target cohesion c in kPa");
  s.target_phi_deg =
      t.real("target_phi_deg", io::Range{0.0, 90.0, true, true}, "the target friction angle φ in degrees");
  s.c_tolerance_kPa =
      t.real_or("c_tolerance_kPa", s.c_tolerance_kPa, io::Range::positive(), "the accepted |c − target| in kPa");
  s.phi_tolerance_deg = t.real_or("phi_tolerance_deg", s.phi_tolerance_deg, io::Range::positive(),
                                  "the accepted |φ − target| in degrees");
  s.max_iterations = static_cast<int>(
      t.integer_or("max_iterations", s.max_iterations, 1, 100, "the largest number of calibration passes"));
  s.contact = static_cast<int>(t.integer_or("contact", 0, 0, 1000, "the index of the tuned [[contacts]] entry"));
  read_start(biaxial, s, t);
  return s;
}

CalibrationDeck read_calibration_deck(const RunOptions& options, io::Deck& deck) {
  const io::DeckTable root = deck.root();
  root.choice("kind", {"calibration"}, "", "the kind of run (\"calibration\" for this command)");
  CalibrationDeck out;
  CalibrationPlan& plan = out.plan;
  out.title = root.string_or("title", "", "a one-line description of the calibration");
  const io::DeckTable c = root.table("calibration", "the biaxial deck and the tests to run");
  const std::string name = c.string("biaxial_deck", "the biaxial deck, relative to this deck's folder");
  plan.biaxial_deck = (std::filesystem::path(options.deck).parent_path() / name).string();
  if (!std::filesystem::exists(plan.biaxial_deck)) throw c.error("biaxial_deck", "no file '" + plan.biaxial_deck + "'");
  plan.sigma3_kPa = c.reals("confining_stresses_kPa", "the confining stresses in kPa");
  if (plan.sigma3_kPa.size() < 2) throw c.error("confining_stresses_kPa", "give two or more confining stresses");
  for (const double s : plan.sigma3_kPa)
    if (!(s > 0.0 && s * kPa <= io::limits::stress))
      throw c.error("confining_stresses_kPa",
                    "every confining stress is in (0, " + io::limits::text(io::limits::stress / kPa) + "] kPa");
  for (const double s : c.reals("seeds", "the seeds of the samples (one sample per seed and stress)")) {
    if (!(s >= 0.0 && s <= 0x1p53) || s != std::floor(s)) throw c.error("seeds", "seeds are integers in [0, 2^53]");
    plan.seeds.push_back(static_cast<std::int64_t>(s));
  }
  if (plan.seeds.empty()) throw c.error("seeds", "give at least one seed");
  if (c.has("set")) plan.overrides = c.strings("set", "deck overrides of every biaxial run, \"key=value\"");
  // The biaxial deck, read once with the overrides; the tests change copies of its spec.
  io::Deck biaxial = io::Deck::from_file(plan.biaxial_deck);
  for (const std::string& s : plan.overrides) biaxial.set(s);
  plan.biaxial = read_biaxial_deck(biaxial);
  if (const auto inverse = c.table_opt("inverse")) out.inverse = read_inverse(*inverse, biaxial);
  deck.check_all_keys_used();
  plan.resolved = deck.resolved_toml();
  return out;
}

// The calibration's checkpoint: a record, in its folder, that the folder's tests are
// this calibration's (io/checkpoint/checkpoint_file.hpp); its tests' records and
// checkpoints sit beside it.
constexpr const char* calibration_record_format = "geospar calibration checkpoint";
std::string calibration_checkpoint(const std::filesystem::path& folder) {
  return (folder / "calibration.ckpt.h5").string();
}

void print_result_line(const core::MohrCoulombFit& fit) {
  std::printf("c_kPa=%.4g phi_deg=%.4g c_stderr_kPa=%.4g phi_stderr_deg=%.4g samples=%d\n", fit.cohesion / kPa,
              fit.friction / degree, fit.cohesion_stderr / kPa, fit.friction_stderr / degree, fit.states);
}

// The plan whose biaxial spec has the tuned [[contacts]] entry at `p`. Throws
// std::invalid_argument for a value the contact table refuses.
CalibrationPlan with_contact(const CalibrationPlan& plan, const InverseSearch& s, const ContactParameters& p) {
  CalibrationPlan changed = plan;
  io::RunSpec& spec = changed.biaxial.run;
  const auto [a, b] = spec.contact_pairs[static_cast<std::size_t>(s.contact)];
  core::ContactParams c = spec.table(a, b);
  c.tan_friction = std::tan(p.friction_deg * degree);
  c.cohesion_n = p.cohesion_normal_kPa * kPa;
  c.cohesion_s = p.cohesion_shear_kPa * kPa;
  spec.table.set_pair(a, b, c);
  return changed;
}

// The secant slope of one (parameter, measure) pair, or `previous` when the pair did
// not move or the secant has the wrong sign.
double secant_slope(double dx, double dy, double previous) {
  if (std::abs(dx) < 1e-12) return previous;
  const double slope = dy / dx;
  return slope > 0.0 ? slope : previous;
}

// The inverse search where an iteration begins: what a restart needs to run it, and
// those after it, as the search never interrupted would. Kept in the calibration's
// checkpoint (calibration_checkpoint) at every iteration's start.
struct SearchState {
  int iteration = 0;  // the iteration about to run, from 1
  ContactParameters p, previous;
  double slope_phi = 1.0, slope_c = 0.07;
  double previous_phi = 0.0, previous_c = 0.0;
};

template <class State, class Visit>
void visit_search(State& s, Visit&& visit) {
  visit(s.iteration);
  visit(s.p);
  visit(s.previous);
  visit(s.slope_phi);
  visit(s.slope_c);
  visit(s.previous_phi);
  visit(s.previous_c);
}

std::vector<char> save_search(const SearchState& state) {
  core::ByteWriter out;
  visit_search(state, [&out](const auto& field) { out.put(field); });
  return out.take();
}

// Throws io::CheckpointError for a stream that is not a search's state.
SearchState load_search(const std::vector<char>& bytes, const std::string& path) {
  SearchState state;
  try {
    core::ByteReader in(bytes, path);
    visit_search(state, [&in](auto& field) { in.get(field); });
    in.expect_end();
  } catch (const core::ArchiveError& e) {
    throw io::CheckpointError(std::string("not an inverse calibration's: ") + e.what());
  }
  if (state.iteration < 1)
    throw io::CheckpointError("an inverse search at iteration " + std::to_string(state.iteration));
  return state;
}

// The inverse search, from its first iteration or from `resumed` (a restart). Rank 0
// writes the search's state into the calibration's checkpoint as each iteration begins;
// each pass records its tests in its folder and checkpoints them (run_calibration_pass).
int run_inverse(const CalibrationDeck& deck, const RunOptions& options, const std::filesystem::path& folder,
                const parallel::Communicator& mpi, std::optional<SearchState> resumed) {
  const InverseSearch& s = *deck.inverse;
  const bool talk = mpi.rank() == 0;
  if (talk)
    std::printf("inverse: target c = %g kPa (± %g), φ = %g° (± %g), tuning [[contacts]] %d with Cs/Cn = %g\n",
                s.target_c_kPa, s.c_tolerance_kPa, s.target_phi_deg, s.phi_tolerance_deg, s.contact, s.shear_ratio);
  SearchState state;
  state.iteration = 1;
  state.p = s.start;
  state.p.cohesion_shear_kPa = s.shear_ratio * state.p.cohesion_normal_kPa;
  if (resumed) {
    state = *resumed;
    if (talk) std::printf("inverse: going on from iteration %d\n", state.iteration);
  }
  ContactParameters& p = state.p;
  ContactParameters& previous = state.previous;
  double& slope_phi = state.slope_phi;
  double& slope_c = state.slope_c;
  double& previous_phi = state.previous_phi;
  double& previous_c = state.previous_c;
  CalibrationPass pass;
  bool reached = false;
  int iteration = state.iteration - 1;
  while (iteration < s.max_iterations && !reached) {
    ++iteration;
    state.iteration = iteration;
    if (talk)
      io::write_record(calibration_checkpoint(folder), calibration_record_format, deck.plan.resolved,
                       save_search(state));
    CalibrationPlan plan;
    try {
      plan = with_contact(deck.plan, s, p);
    } catch (const std::invalid_argument& e) {
      parallel::report_collective_error(mpi.comm(), deck.plan.biaxial_deck + ": " + e.what());
      return 2;
    }
    const std::filesystem::path here = folder / ("iteration-" + std::to_string(iteration));
    if (talk) std::filesystem::create_directories(here);
    MPI_Barrier(mpi.comm());
    if (const int status = run_calibration_pass(plan, options, here, mpi, pass); status != 0) return status;
    const double phi = pass.peak.friction / degree, c = pass.peak.cohesion / kPa;
    if (talk)
      std::printf(
          "iteration %d: friction_deg=%.6g cohesion_normal_kPa=%.6g cohesion_shear_kPa=%.6g → c = %.2f ± %.2f "
          "kPa, φ = %.2f ± %.2f°\n",
          iteration, p.friction_deg, p.cohesion_normal_kPa, p.cohesion_shear_kPa, c, pass.peak.cohesion_stderr / kPa,
          phi, pass.peak.friction_stderr / degree);
    std::fflush(stdout);
    const bool phi_reached = std::abs(phi - s.target_phi_deg) <= s.phi_tolerance_deg;
    const bool c_reached = std::abs(c - s.target_c_kPa) <= s.c_tolerance_kPa;
    reached = phi_reached && c_reached;
    if (reached || iteration == s.max_iterations) break;
    if (iteration > 1) {
      slope_phi = secant_slope(p.friction_deg - previous.friction_deg, phi - previous_phi, slope_phi);
      slope_c = secant_slope(p.cohesion_normal_kPa - previous.cohesion_normal_kPa, c - previous_c, slope_c);
    }
    previous = p;
    previous_phi = phi;
    previous_c = c;
    if (!phi_reached) {
      p.friction_deg += std::clamp((s.target_phi_deg - phi) / slope_phi, -10.0, 10.0);
      p.friction_deg = std::clamp(p.friction_deg, 1.0, 85.0);
    }
    if (!c_reached) {
      p.cohesion_normal_kPa = std::max(p.cohesion_normal_kPa + (s.target_c_kPa - c) / slope_c, 0.0);
      p.cohesion_shear_kPa = s.shear_ratio * p.cohesion_normal_kPa;
    }
  }
  if (talk) {
    report_calibration_pass(deck.plan, pass, folder / ("iteration-" + std::to_string(iteration)));
    std::printf(
        "inverse: %s after %d iteration(s): friction_deg=%.6g cohesion_normal_kPa=%.6g cohesion_shear_kPa=%.6g\n",
        reached ? "target reached" : "target NOT reached", iteration, p.friction_deg, p.cohesion_normal_kPa,
        p.cohesion_shear_kPa);
    print_result_line(pass.peak);
  }
  return reached ? 0 : 1;
}

}  // namespace

int calibrate(const RunOptions& options, const parallel::Communicator& mpi) {
  std::optional<io::Deck> deck;
  if (const int status = collective_status(options, mpi, [&] { return deck.emplace(open_deck(options)), 0; });
      status != 0)
    return status;
  return calibrate(options, mpi, *deck);
}

int calibrate(const RunOptions& options, const parallel::Communicator& mpi, io::Deck& calibration) {
  // ---- read deck (and the biaxial deck it names) ----
  CalibrationDeck deck;
  if (const int status =
          collective_status(options, mpi, [&] { return deck = read_calibration_deck(options, calibration), 0; });
      status != 0)
    return status;
  if (options.check) return check_calibration_plan(deck.plan, options, mpi);
  const bool talk = mpi.rank() == 0;
  // A restart goes on in the folder of its calibration checkpoint.
  const std::filesystem::path folder =
      options.restart.empty() ? runs_folder(options) : std::filesystem::path(options.restart).parent_path();
  std::optional<SearchState> resumed;  // an inverse search's, on a restart
  if (!options.restart.empty()) {
    std::string problem;
    std::vector<char> search;
    if (talk) {
      try {
        io::Record record = io::read_record(options.restart, calibration_record_format);
        if (record.resolved_deck != deck.plan.resolved)
          problem = "it is of another calibration deck than " + options.deck + " (with its --set values)";
        else if (deck.inverse)
          load_search(record.bytes, options.restart);  // checked here, read on every rank below
        search = std::move(record.bytes);
      } catch (const io::CheckpointError& e) {
        problem = e.what();
      }
    }
    parallel::broadcast_text(mpi.comm(), problem);
    if (!problem.empty()) {
      parallel::report_collective_error(
          mpi.comm(), "the calibration checkpoint " + options.restart + " cannot be used: " + problem);
      return 2;
    }
    if (deck.inverse) {
      parallel::broadcast_bytes(mpi.comm(), search);
      resumed = load_search(search, options.restart);
    }
  }
  if (talk) {
    std::filesystem::create_directories(folder);
    if (!deck.title.empty()) std::printf("%s\n", deck.title.c_str());
    std::printf("calibration: %zu confining stresses × %zu seeds of %s on %d rank(s)\n", deck.plan.sigma3_kPa.size(),
                deck.plan.seeds.size(), deck.plan.biaxial_deck.c_str(), mpi.size());
    if (options.restart.empty() && !deck.inverse)  // the inverse search writes its own
      io::write_record(calibration_checkpoint(folder), calibration_record_format, deck.plan.resolved, {});
  }
  MPI_Barrier(mpi.comm());
  // ---- run and report ----
  const auto stopped = [&](int status) {
    if (status == status_checkpointed && talk)
      std::printf(
          "calibrate: stopped by signal %d: the tests left checkpoints; not finished (status %d); go on with "
          "--restart %s\n",
          stop_signal(), status, calibration_checkpoint(folder).c_str());
    return status;
  };
  if (deck.inverse) return stopped(run_inverse(deck, options, folder, mpi, resumed));
  CalibrationPass pass;
  if (const int status = run_calibration_pass(deck.plan, options, folder, mpi, pass); status != 0)
    return stopped(status);
  if (talk) {
    report_calibration_pass(deck.plan, pass, folder);
    print_result_line(pass.peak);
  }
  return 0;
}

}  // namespace geospar::drivers
