// geospar calibrate DECK: the paper's "macroscopic analogy" (§3.2.1; DESIGN §3). read
// deck → for every confining stress × seed, a biaxial test of the named biaxial deck
// (one after the other, each on all ranks) → the Mohr–Coulomb envelope of the peak
// states and of the large-strain states (least squares in the s–t plane) → table,
// CSV of the states, and one line `c_kPa=… phi_deg=… c_stderr_kPa=… phi_stderr_deg=…
// samples=…` (peak states).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "core/diagnostics/mohr_coulomb_fit.hpp"
#include "drivers/commands.hpp"
#include "io/deck/deck_reader.hpp"
#include "parallel/mpi/errors.hpp"

namespace geospar::drivers {

namespace {

constexpr double kPa = 1.0e3;
constexpr double degree = std::numbers::pi / 180.0;

struct CalibrationPlan {
  std::string biaxial_deck;            // path
  std::vector<double> sigma3_kPa;      // confining stresses
  std::vector<std::int64_t> seeds;     // cluster insertion seeds
  std::vector<std::string> overrides;  // --set of every biaxial run
  std::string title;
};

CalibrationPlan read_plan(const RunOptions& options) {
  io::Deck deck = io::Deck::from_file(options.deck);
  for (const std::string& s : options.sets) deck.set(s);
  const io::DeckTable root = deck.root();
  root.choice("kind", {"calibration"}, "", "the kind of run (\"calibration\" for this command)");
  CalibrationPlan plan;
  plan.title = root.string_or("title", "", "a one-line description of the calibration");
  const io::DeckTable c = root.table("calibration", "the biaxial deck and the tests to run");
  const std::string name = c.string("biaxial_deck", "the biaxial deck, relative to this deck's folder");
  plan.biaxial_deck = (std::filesystem::path(options.deck).parent_path() / name).string();
  if (!std::filesystem::exists(plan.biaxial_deck)) throw c.error("biaxial_deck", "no file '" + plan.biaxial_deck + "'");
  plan.sigma3_kPa = c.reals("confining_stresses_kPa", "the confining stresses in kPa");
  if (plan.sigma3_kPa.size() < 2) throw c.error("confining_stresses_kPa", "give two or more confining stresses");
  for (const double s : plan.sigma3_kPa)
    if (!(s > 0.0)) throw c.error("confining_stresses_kPa", "every confining stress must be > 0");
  for (const double s : c.reals("seeds", "the seeds of the samples (one sample per seed and stress)")) {
    if (!(s >= 0.0) || s != std::floor(s)) throw c.error("seeds", "seeds are non-negative integers");
    plan.seeds.push_back(static_cast<std::int64_t>(s));
  }
  if (plan.seeds.empty()) throw c.error("seeds", "give at least one seed");
  if (c.has("set")) plan.overrides = c.strings("set", "deck overrides of every biaxial run, \"key=value\"");
  deck.check_all_keys_used();
  return plan;
}

void print_fit(const char* state, const core::MohrCoulombFit& fit) {
  std::printf("%s: c = %.2f ± %.2f kPa, φ = %.2f ± %.2f° (%d samples)\n", state, fit.cohesion / kPa,
              fit.cohesion_stderr / kPa, fit.friction / degree, fit.friction_stderr / degree, fit.states);
}

}  // namespace

int calibrate(const RunOptions& options, const parallel::MpiSession& mpi) {
  // ---- read deck ----
  CalibrationPlan plan;
  try {
    plan = read_plan(options);
  } catch (const io::DeckError& e) {
    parallel::report_collective_error(mpi.world(), e.what());
    return 2;
  }
  const bool talk = mpi.rank() == 0;
  const std::filesystem::path folder = options.output.empty()
                                           ? std::filesystem::path("out") / std::filesystem::path(options.deck).stem()
                                           : std::filesystem::path(options.output);
  if (talk) {
    std::filesystem::create_directories(folder);
    if (!plan.title.empty()) std::printf("%s\n", plan.title.c_str());
    std::printf("calibration: %zu confining stresses × %zu seeds of %s\n", plan.sigma3_kPa.size(), plan.seeds.size(),
                plan.biaxial_deck.c_str());
  }

  // ---- run: one biaxial test per stress and seed ----
  struct Row {
    double sigma3_kPa;
    std::int64_t seed;
    BiaxialResult result;
  };
  std::vector<Row> rows;
  for (const double s3 : plan.sigma3_kPa)
    for (const std::int64_t seed : plan.seeds) {
      RunOptions run;
      run.deck = plan.biaxial_deck;
      run.quiet = true;
      run.command_line = options.command_line;
      run.sets = plan.overrides;
      char set[96];
      std::snprintf(set, sizeof set, "biaxial.confining_stress_kPa=%.17g", s3);
      run.sets.emplace_back(set);
      run.sets.push_back("sample[0].clusters.seed=" + std::to_string(seed));
      std::snprintf(set, sizeof set, "sigma3-%g-seed-%lld.h5", s3, static_cast<long long>(seed));
      run.output = (folder / set).string();
      BiaxialResult r;
      if (const int status = biaxial_test(run, mpi, &r); status != 0) return status;
      rows.push_back({s3, seed, r});
    }

  // ---- report: table, fits, CSV ----
  std::vector<core::FailureState> peaks, ends;
  for (const Row& row : rows) {
    peaks.push_back({row.result.sigma3 + row.result.peak_q, row.result.sigma3});
    ends.push_back({row.result.sigma3 + row.result.end_q, row.result.sigma3});
  }
  core::MohrCoulombFit peak_fit, end_fit;
  try {
    peak_fit = core::fit_mohr_coulomb(peaks);
    end_fit = core::fit_mohr_coulomb(ends);
  } catch (const std::invalid_argument& e) {
    parallel::report_collective_error(mpi.world(), options.deck + ": " + e.what());
    return 2;
  }
  if (talk) {
    const std::string csv = (folder / "states.csv").string();
    std::ofstream out(csv);
    out << "sigma3_kPa,seed,peak_sigma1_kPa,peak_axial_strain,end_sigma1_kPa,porosity,inertial_number\n";
    std::printf("\n  σ3 (kPa)  seed  porosity  peak σ1 (kPa)  at ε1    end σ1 (kPa)\n");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const BiaxialResult& r = rows[i].result;
      std::printf("  %8.1f  %4lld  %8.4f  %13.1f  %6.4f  %13.1f\n", rows[i].sigma3_kPa,
                  static_cast<long long>(rows[i].seed), r.porosity, peaks[i].sigma1 / kPa, r.peak_strain,
                  ends[i].sigma1 / kPa);
      out << rows[i].sigma3_kPa << ',' << rows[i].seed << ',' << peaks[i].sigma1 / kPa << ',' << r.peak_strain << ','
          << ends[i].sigma1 / kPa << ',' << r.porosity << ',' << r.inertial_number << '\n';
    }
    for (const double s3 : plan.sigma3_kPa) {
      double mean = 0.0;
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (rows[i].sigma3_kPa == s3) mean += peaks[i].sigma1 / kPa / static_cast<double>(plan.seeds.size());
      std::printf("  mean peak σ1 at σ3 = %g kPa: %.1f kPa\n", s3, mean);
    }
    print_fit("peak", peak_fit);
    print_fit("large strain", end_fit);
    std::printf("states: %s (Mohr circles: /usr/bin/python3 io/scripts/plot_mohr.py %s OUT.png)\n", csv.c_str(),
                csv.c_str());
    std::printf("c_kPa=%.4g phi_deg=%.4g c_stderr_kPa=%.4g phi_stderr_deg=%.4g samples=%d\n", peak_fit.cohesion / kPa,
                peak_fit.friction / degree, peak_fit.cohesion_stderr / kPa, peak_fit.friction_stderr / degree,
                peak_fit.states);
  }
  return 0;
}

}  // namespace geospar::drivers
