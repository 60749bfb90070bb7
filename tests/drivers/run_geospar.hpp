// Running the geospar executable from a driver test: its exit status and everything
// it printed. GEOSPAR_EXE and GEOSPAR_MPIEXEC come from tests/drivers/CMakeLists.txt.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

namespace geospar::test {

struct CommandResult {
  int status;  // exit status, −1 when it did not exit normally
  std::string output;
};

// `geospar ARGS` directly (ranks = 0) or under mpirun on `ranks` ranks.
inline CommandResult run_geospar(const std::string& args, int ranks = 0) {
  const std::string launcher = ranks > 0 ? std::string(GEOSPAR_MPIEXEC) + " --allow-run-as-root --oversubscribe -np " +
                                               std::to_string(ranks) + " "
                                         : std::string();
  const std::string command = launcher + GEOSPAR_EXE + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string text;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
  const int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text};
}

}  // namespace geospar::test
