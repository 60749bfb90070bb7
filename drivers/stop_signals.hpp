// The signals that ask a run to stop where it can go on from: SIGTERM, SIGUSR1 and
// SIGINT (SLURM sends one before a job's time limit; mpirun forwards them to the
// ranks). The first sets a flag that the run loop polls: every rank finishes its step,
// a checkpoint is written and the run exits with status_checkpointed. A second one
// ends the process at once, with status 128 + the signal's number.
#pragma once

namespace geospar::drivers {

// The exit status of a run stopped by a signal after writing its checkpoint: not
// finished, to be restarted from it (geospar CMD DECK --restart CHECKPOINT).
inline constexpr int status_checkpointed = 75;

void install_stop_signals();
// The signal received on this rank since install_stop_signals (0: none).
int stop_signal();

}  // namespace geospar::drivers
