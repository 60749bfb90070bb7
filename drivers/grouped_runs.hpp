// Runs of one deck each made by a command that runs many (a calibration's biaxial
// tests, a study's cases): their folder, their options, and their loop side by side on
// groups of ranks.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "drivers/commands.hpp"
#include "parallel/mpi/communicator.hpp"

namespace geospar::drivers {

// The folder of the command's runs and records: -o, or out/<deck stem>.
std::filesystem::path runs_folder(const RunOptions& options);

// The options of one run of `deck` writing `output`: quiet and without its report
// lines (the command prints its own line per run), with the command's --check,
// command line and checkpoint options; with `resume`, a restart from the output's
// newest checkpoint when it has one.
RunOptions member_options(const RunOptions& options, const std::string& deck, const std::string& output, bool resume);

// Runs items 0 … count − 1 side by side: the ranks of `mpi` split into min(ranks,
// count) groups of adjacent ranks, and group g runs items g, g + groups, … in order,
// each as run(item, part) collectively over its part. An item begins only when no rank
// of the part has a stop signal (drivers/stop_signals.hpp); one has: the group runs no
// more, its status status_checkpointed. A nonzero status of run ends the group's loop.
// Collective over `mpi`; returns the largest status of the groups (0: every item ran).
int run_side_by_side(const parallel::Communicator& mpi, int count,
                     const std::function<int(int item, const parallel::Communicator& part)>& run);

}  // namespace geospar::drivers
