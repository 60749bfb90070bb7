// A study's results (drivers/study.cpp): each case's outcome, its record in the study's
// folder, and the table of every case (study.csv, study.h5).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "drivers/commands.hpp"
#include "io/deck/study_deck.hpp"

namespace geospar::drivers {

// What a case gave. status: its run's exit status (0 done; 1 and 2 failed, `message`
// saying why; 75 stopped by a signal after a checkpoint).
struct CaseOutcome {
  int status = 0;
  std::string message;
  PulloutResult result;  // a pull-out's (zeros for another kind)
  double wall_s = 0.0;   // the case's run, this process
};

// "done", "failed" or "interrupted".
const char* status_word(int status);

// The record of a case: `<folder>/<case>.result.h5` (io::write_record, the study's
// resolved deck beside the outcome).
std::filesystem::path case_record_path(const std::filesystem::path& folder, const io::StudyCase& c);
void write_case_record(const io::StudySpec& spec, const io::StudyCase& c, const std::filesystem::path& folder,
                       const CaseOutcome& outcome);
// The recorded outcome of a case of this study; none for a missing record, one of
// another study or a damaged one. Local.
std::optional<CaseOutcome> read_case_record(const io::StudySpec& spec, const io::StudyCase& c,
                                            const std::filesystem::path& folder);

// The table of the study from its records (rank 0): study.csv, one row per case (its
// values, seed, status, the pull-out's T_peak and T_max with their u, estimates, the
// soil's displacement ratio, what ended the pull and its last u, steps, run time, output, message; a case without a
// record is "not run"), and study.h5 (the same columns as datasets, an external link to each case's output under
// /cases). Returns the number of cases done.
int write_study_table(const io::StudySpec& spec, const std::filesystem::path& folder);

}  // namespace geospar::drivers
