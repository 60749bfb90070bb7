// Running the geospar executable from a driver test: its exit status and everything
// it printed; a fresh scratch folder; the last line of an output. GEOSPAR_EXE and GEOSPAR_MPIEXEC come from
// tests/drivers/CMakeLists.txt.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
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

// An empty folder <tmp>/geospar-test-NAME.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("geospar-test-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The last line of a command's output.
inline std::string last_line(const std::string& output) {
  const std::size_t end = output.find_last_not_of('\n');
  const std::size_t begin = output.rfind('\n', end);
  const std::size_t first = begin == std::string::npos ? 0 : begin + 1;
  return output.substr(first, end - first + 1);
}

}  // namespace geospar::test
