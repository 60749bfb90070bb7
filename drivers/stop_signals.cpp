// Stop signals: an async-signal-safe flag, and _exit on the second (stop_signals.hpp).
#include "drivers/stop_signals.hpp"

#include <csignal>
#include <initializer_list>

#include <unistd.h>

namespace geospar::drivers {

namespace {

volatile std::sig_atomic_t received = 0;

extern "C" void on_stop_signal(int signal_number) {
  if (received != 0) _exit(128 + signal_number);
  received = signal_number;
}

}  // namespace

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (const int s : {SIGTERM, SIGUSR1, SIGINT}) sigaction(s, &action, nullptr);
}

int stop_signal() { return received; }

}  // namespace geospar::drivers
