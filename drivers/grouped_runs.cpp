#include "drivers/grouped_runs.hpp"

#include <algorithm>

#include "drivers/stop_signals.hpp"
#include "io/checkpoint/checkpoint_file.hpp"
#include "parallel/mpi/mpi_check.hpp"

namespace geospar::drivers {

std::filesystem::path runs_folder(const RunOptions& options) {
  return options.output.empty() ? std::filesystem::path("out") / std::filesystem::path(options.deck).stem()
                                : std::filesystem::path(options.output);
}

RunOptions member_options(const RunOptions& options, const std::string& deck, const std::string& output, bool resume) {
  RunOptions run;
  run.deck = deck;
  run.output = output;
  run.quiet = true;
  run.report = false;
  run.check = options.check;
  run.command_line = options.command_line;
  run.checkpoint_every = options.checkpoint_every;
  run.checkpoint_minutes = options.checkpoint_minutes;
  run.prepared = options.prepared;
  run.prepared_limit_mb = options.prepared_limit_mb;
  if (resume)
    if (const auto kept = io::checkpoints_of(run.output); !kept.empty()) run.restart = kept.back().second;
  return run;
}

int run_side_by_side(const parallel::Communicator& mpi, int count,
                     const std::function<int(int item, const parallel::Communicator& part)>& run) {
  const int groups = std::max(1, std::min(mpi.size(), count));
  const int group = mpi.rank() * groups / mpi.size();
  const parallel::Communicator part = mpi.split(group);
  int status = 0;
  for (int item = group; item < count && status == 0; item += groups) {
    double signalled = stop_signal() != 0 ? 1.0 : 0.0;
    GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &signalled, 1, MPI_DOUBLE, MPI_MAX, part.comm()));
    status = signalled > 0.0 ? status_checkpointed : run(item, part);
  }
  GEOSPAR_MPI(MPI_Allreduce(MPI_IN_PLACE, &status, 1, MPI_INT, MPI_MAX, mpi.comm()));
  return status;
}

}  // namespace geospar::drivers
