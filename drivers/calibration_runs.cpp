// A calibration pass: the grid of biaxial tests on groups of ranks, and the fits.
#include "drivers/calibration_runs.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "core/storage/byte_archive.hpp"
#include "core/storage/units.hpp"
#include "drivers/grouped_runs.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "parallel/mpi/errors.hpp"
#include "parallel/mpi/mpi_check.hpp"

namespace geospar::drivers {

namespace {

using units::degree;
using units::kPa;

// The options of one row's biaxial test (quiet); its HDF5 file goes to `folder`.
RunOptions test_options(const CalibrationPlan& plan, const RunOptions& options, const std::filesystem::path& folder,
                        const CalibrationTest& test) {
  char text[96];
  std::snprintf(text, sizeof text, "sigma3-%g-seed-%lld.h5", test.sigma3_kPa, static_cast<long long>(test.seed));
  RunOptions run = member_options(options, plan.biaxial_deck, (folder / text).string(), !options.restart.empty());
  // A test's σ3 and seed are set in its spec (test_spec), not in the deck text a store's key
  // is made of (prepared_store.hpp): its sample is prepared every time.
  run.prepared = "none";
  return run;
}

constexpr const char* test_record_format = "geospar calibration test";

std::string result_record_path(const RunOptions& run) {
  return std::filesystem::path(run.output).replace_extension(".result.h5").string();
}

// BiaxialResult as a flat row of doubles for the reduction, and back.
constexpr int result_fields = 8;
void pack(const BiaxialResult& r, double* v) {
  const double values[result_fields] = {r.sigma3, r.peak_q,   r.peak_strain,     r.raw_peak_q,
                                        r.end_q,  r.porosity, r.inertial_number, r.bulk_porosity};
  std::copy(values, values + result_fields, v);
}
BiaxialResult unpack(const double* v) { return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]}; }

// A finished test's result, read back from its record on a restart (on `part`'s first
// rank, then shared): true when there is a record of this calibration and this test.
bool recorded_result(const CalibrationPlan& plan, const RunOptions& run, const parallel::Communicator& part,
                     CalibrationTest& test) {
  double row[result_fields + 1] = {};
  if (part.rank() == 0 && std::filesystem::exists(result_record_path(run))) {
    try {
      const io::Record record = io::read_record(result_record_path(run), test_record_format);
      core::ByteReader in(record.bytes, result_record_path(run));
      const auto sigma3_kPa = in.get<double>();
      const auto seed = in.get<std::int64_t>();
      for (int k = 0; k < result_fields; ++k) in.get(row[k + 1]);
      in.expect_end();
      row[0] = record.resolved_deck == plan.resolved && sigma3_kPa == test.sigma3_kPa && seed == test.seed;
    } catch (const std::exception&) {
      row[0] = 0.0;  // damaged: the test runs again (from its checkpoint, if it has one)
    }
  }
  GEOSPAR_MPI(MPI_Bcast(row, result_fields + 1, MPI_DOUBLE, 0, part.comm()));
  if (row[0] == 0.0) return false;
  test.result = unpack(row + 1);
  return true;
}

// The biaxial test of one row, on `part`; its result recorded when it ends (with
// checkpoints), or read back from its record (a restart).
int run_test(const CalibrationPlan& plan, const RunOptions& options, const std::filesystem::path& folder,
             const parallel::Communicator& part, CalibrationTest& test) {
  const RunOptions run = test_options(plan, options, folder, test);
  if (!options.restart.empty() && recorded_result(plan, run, part, test)) return 0;
  const int status = run_biaxial(run, part, test_spec(plan, test.sigma3_kPa, test.seed), &test.result);
  // Every finished test is recorded: a calibration stopped by a signal goes on from its
  // records and its tests' checkpoints.
  if (status == 0 && !options.check && part.rank() == 0) {
    core::ByteWriter out;
    out.put(test.sigma3_kPa);
    out.put(test.seed);
    double row[result_fields];
    pack(test.result, row);
    for (const double v : row) out.put(v);
    io::write_record(result_record_path(run), test_record_format, plan.resolved, out.bytes());
  }
  return status;
}

void print_fit(const char* state, const core::MohrCoulombFit& fit) {
  std::printf("%s: c = %.2f ± %.2f kPa, φ = %.2f ± %.2f° (%d samples)\n", state, fit.cohesion / kPa,
              fit.cohesion_stderr / kPa, fit.friction / degree, fit.friction_stderr / degree, fit.states);
}

}  // namespace

BiaxialDeck test_spec(const CalibrationPlan& plan, double sigma3_kPa, std::int64_t seed) {
  BiaxialDeck spec = plan.biaxial;
  spec.biaxial.sigma3 = sigma3_kPa * kPa;
  spec.run.samples.front().fill.seed = static_cast<std::uint64_t>(seed);
  return spec;
}

int check_calibration_plan(const CalibrationPlan& plan, const RunOptions& options, const parallel::Communicator& mpi) {
  for (const double s3 : plan.sigma3_kPa)
    for (const std::int64_t seed : plan.seeds) {
      const CalibrationTest test{s3, seed, {}};
      if (const int status = run_biaxial(test_options(plan, options, {}, test), mpi, test_spec(plan, s3, seed));
          status != 0)
        return status;
    }
  return 0;
}

int run_calibration_pass(const CalibrationPlan& plan, const RunOptions& options, const std::filesystem::path& folder,
                         const parallel::Communicator& mpi, CalibrationPass& pass) {
  pass.tests.clear();
  for (const double s3 : plan.sigma3_kPa)
    for (const std::int64_t seed : plan.seeds) pass.tests.push_back({s3, seed, {}});

  // ---- the tests, side by side ----
  const int tests = static_cast<int>(pass.tests.size());
  // Each result is written by its group's first rank, zeros elsewhere: the sum is exact.
  std::vector<double> results(static_cast<std::size_t>(tests * result_fields), 0.0);
  const int status = run_side_by_side(mpi, tests, [&](int i, const parallel::Communicator& part) {
    CalibrationTest& test = pass.tests[static_cast<std::size_t>(i)];
    const int test_status = run_test(plan, options, folder, part, test);
    if (test_status != 0 || part.rank() != 0) return test_status;
    pack(test.result, results.data() + i * result_fields);
    if (!options.quiet) {
      std::printf("  test %d/%d (σ3 = %g kPa, seed %lld) on %d rank(s): peak q = %.1f kPa\n", i + 1, tests,
                  test.sigma3_kPa, static_cast<long long>(test.seed), part.size(), test.result.peak_q / kPa);
      std::fflush(stdout);
    }
    return 0;
  });
  if (status != 0) return status;
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, results.data(), tests * result_fields, MPI_DOUBLE, MPI_SUM, mpi.comm()));
  for (int i = 0; i < tests; ++i)
    pass.tests[static_cast<std::size_t>(i)].result = unpack(results.data() + i * result_fields);

  // ---- the envelopes ----
  std::vector<core::FailureState> peaks, ends, raw_peaks;
  for (const CalibrationTest& t : pass.tests) {
    peaks.push_back({t.result.sigma3 + t.result.peak_q, t.result.sigma3});
    ends.push_back({t.result.sigma3 + t.result.end_q, t.result.sigma3});
    raw_peaks.push_back({t.result.sigma3 + t.result.raw_peak_q, t.result.sigma3});
  }
  try {
    pass.peak = core::fit_mohr_coulomb(peaks);
    pass.large_strain = core::fit_mohr_coulomb(ends);
    pass.raw_peak = core::fit_mohr_coulomb(raw_peaks);
  } catch (const std::invalid_argument& e) {
    parallel::report_collective_error(mpi.comm(), options.deck + ": " + e.what());
    return 2;
  }
  return 0;
}

void report_calibration_pass(const CalibrationPlan& plan, const CalibrationPass& pass,
                             const std::filesystem::path& folder) {
  const std::string csv = (folder / "states.csv").string();
  std::ofstream out(csv);
  out << "sigma3_kPa,seed,peak_sigma1_kPa,peak_axial_strain,end_sigma1_kPa,porosity,inertial_number,"
         "raw_peak_sigma1_kPa,bulk_porosity\n";
  std::printf(
      "\n  peak: the moving mean of the deviator over %.3g %% of axial strain; raw: the largest single step's;\n"
      "  porosity: in the box the walls closed to, after consolidation; bulk: the soil's measure, when prepared\n",
      100.0 * plan.biaxial.biaxial.peak_window);
  std::printf("  σ3 (kPa)  seed  porosity    bulk  peak σ1 (kPa)  at ε1    end σ1 (kPa)  raw peak σ1 (kPa)\n");
  double bias = 0.0;
  for (const CalibrationTest& t : pass.tests) {
    const BiaxialResult& r = t.result;
    const double peak_sigma1 = (r.sigma3 + r.peak_q) / kPa, end_sigma1 = (r.sigma3 + r.end_q) / kPa;
    const double raw_sigma1 = (r.sigma3 + r.raw_peak_q) / kPa;
    bias += (r.raw_peak_q / r.peak_q - 1.0) / static_cast<double>(pass.tests.size());
    std::printf("  %8.1f  %4lld  %8.4f  %6.4f  %13.1f  %6.4f  %13.1f  %17.1f\n", t.sigma3_kPa,
                static_cast<long long>(t.seed), r.porosity, r.bulk_porosity, peak_sigma1, r.peak_strain, end_sigma1,
                raw_sigma1);
    out << t.sigma3_kPa << ',' << t.seed << ',' << peak_sigma1 << ',' << r.peak_strain << ',' << end_sigma1 << ','
        << r.porosity << ',' << r.inertial_number << ',' << raw_sigma1 << ',' << r.bulk_porosity << '\n';
  }
  std::printf("  the raw maximum of q lies %.1f %% above its moving-mean peak (mean over the tests)\n", 100.0 * bias);
  for (const double s3 : plan.sigma3_kPa) {
    double mean = 0.0;
    for (const CalibrationTest& t : pass.tests)
      if (t.sigma3_kPa == s3)
        mean += (t.result.sigma3 + t.result.peak_q) / kPa / static_cast<double>(plan.seeds.size());
    std::printf("  mean peak σ1 at σ3 = %g kPa: %.1f kPa\n", s3, mean);
  }
  print_fit("peak", pass.peak);
  print_fit("large strain", pass.large_strain);
  print_fit("raw peak (single-step maxima, biased upward by the noise)", pass.raw_peak);
  std::printf("states: %s (Mohr circles: /usr/bin/python3 io/scripts/plot_mohr.py %s OUT.png)\n", csv.c_str(),
              csv.c_str());
}

}  // namespace geospar::drivers
