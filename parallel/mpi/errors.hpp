// The two kinds of errors (STYLE.md, Parallel):
// - collective: raised identically on every rank (bad deck, set-up); printed once by
//   rank 0, then every rank leaves with the same exit status;
// - local: one rank found it (NaN, body moved too far, lost ghost); printed with the
//   rank, step and gid, then MPI_Abort. Never a hang.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>

namespace geospar::parallel {

// Prints `message` on rank 0 of `comm` (every rank must call this with the same
// message); the caller then returns `status` from main on every rank.
void report_collective_error(MPI_Comm comm, const std::string& message);
// The message of this process's last report_collective_error ("" if none): what a
// driver that runs others (geospar study) keeps of a run that failed.
const std::string& last_collective_error();

// Prints "geospar: rank R, step S, gid G: message" on this rank's stderr.
void report_local_error(const std::string& message, std::int64_t step = -1, std::int64_t gid = -1);

// Prints it (report_local_error) and aborts every rank.
[[noreturn]] void local_fatal(const std::string& message, std::int64_t step = -1, std::int64_t gid = -1);

}  // namespace geospar::parallel
