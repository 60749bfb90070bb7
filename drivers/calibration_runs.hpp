// One calibration pass (DESIGN §3, paper §3.2.1): a biaxial deck tested at every
// confining stress × seed, side by side on groups of the ranks, and the Mohr–Coulomb
// envelopes of the peak and large-strain states (and of the raw single-step maxima beside them, for the bias
// the smoothing of the peak removes). `geospar calibrate` runs one pass,
// or, in inverse mode, one pass per iteration of its parameter search.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/diagnostics/mohr_coulomb_fit.hpp"
#include "drivers/biaxial_test.hpp"
#include "drivers/commands.hpp"

namespace geospar::drivers {

struct CalibrationPlan {
  std::string biaxial_deck;            // path
  std::vector<double> sigma3_kPa;      // confining stresses
  std::vector<std::int64_t> seeds;     // cluster insertion seeds
  std::vector<std::string> overrides;  // the calibration deck's `set`: applied to the biaxial deck when read
  BiaxialDeck biaxial;                 // the biaxial deck's spec; each test a copy with its σ3 and seed
  std::string resolved;                // the calibration deck, resolved (its tests' records name it)
};

// The spec of one test of the plan: σ3 (kPa) and the sample's seed set on a copy.
BiaxialDeck test_spec(const CalibrationPlan& plan, double sigma3_kPa, std::int64_t seed);

struct CalibrationTest {
  double sigma3_kPa = 0.0;
  std::int64_t seed = 0;
  BiaxialResult result;
};

struct CalibrationPass {
  std::vector<CalibrationTest> tests;  // stress-major, seeds inner
  core::MohrCoulombFit peak;           // of the moving-mean peaks (the calibration's result)
  core::MohrCoulombFit large_strain;   // of the large-strain states
  core::MohrCoulombFit raw_peak;       // of the single-step maxima, for the smoothing's bias
};

// Runs the plan's tests (their HDF5 files into `folder`, which exists) and fits both
// envelopes; with options.quiet without a line per test. With options.checkpoint_every
// or checkpoint_minutes each test writes checkpoints of its shear and, when it ends
// (also on a restart), a record of its result (<test output stem>.result.h5); with options.restart (the
// folder's calibration checkpoint, checked by the caller) a test with a record is not
// run again, one with a checkpoint goes on from its newest. A stop signal ends the pass
// after every group has checkpointed its test or finished it: status_checkpointed. The ranks split into min(ranks,
// tests) groups of adjacent ranks; group g runs tests g, g + groups, …; every rank returns every result. A test's
// result does not depend on its group's size (decomposition invariance), so a pass gives the same numbers at any rank
// count. Returns 0, a failed test's status, or 2 after reporting a fit that is impossible (collective).
int run_calibration_pass(const CalibrationPlan& plan, const RunOptions& options, const std::filesystem::path& folder,
                         const parallel::Communicator& mpi, CalibrationPass& pass);

// `geospar calibrate --check`: checks the biaxial deck of every test of the plan (its
// overrides, stress and seed applied) on all ranks. Returns 0, or the first failing
// test's status (2, reported).
int check_calibration_plan(const CalibrationPlan& plan, const RunOptions& options, const parallel::Communicator& mpi);

// Rank 0's report of a pass: the table of states, the mean peak σ1 per stress, both
// fits; and `folder`/states.csv.
void report_calibration_pass(const CalibrationPlan& plan, const CalibrationPass& pass,
                             const std::filesystem::path& folder);

}  // namespace geospar::drivers
