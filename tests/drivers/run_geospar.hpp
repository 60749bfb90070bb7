// Running the geospar executable from a driver test: its exit status and everything
// it printed; a fresh scratch folder; the last line of an output. GEOSPAR_EXE and GEOSPAR_MPIEXEC come from
// tests/drivers/CMakeLists.txt.
#pragma once

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace geospar::test {

struct CommandResult {
  int status;  // exit status, −1 when it did not exit normally
  std::string output;
};

// The environment of a direct run: an Open MPI singleton without a daemon (it starts in
// a tenth of the time), in a session folder of its own (daemon-free singletons side by
// side would all name theirs alike). The folder is made here and left in /tmp.
inline std::string singleton_environment() {
  char folder[] = "/tmp/geospar-singleton-XXXXXX";
  REQUIRE(mkdtemp(folder) != nullptr);
  return std::string("OMPI_MCA_ess_singleton_isolated=1 OMPI_MCA_pml=ob1 OMPI_MCA_btl=self TMPDIR=") + folder + " ";
}

// `geospar ARGS` directly (ranks = 0) or under mpirun on `ranks` ranks (waiting ranks
// yield the core: the tests run beside each other).
inline CommandResult run_geospar(const std::string& args, int ranks = 0) {
  const std::string launcher = ranks > 0 ? std::string(GEOSPAR_MPIEXEC) +
                                               " --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 -np " +
                                               std::to_string(ranks) + " "
                                         : singleton_environment();
  const std::string command = launcher + GEOSPAR_EXE + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string text;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
  const int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text};
}

// `geospar ARGS` that must succeed (status 0; its output is reported when it does not):
// its output.
inline std::string run_geospar_ok(const std::string& args, int ranks = 0) {
  const CommandResult r = run_geospar(args, ranks);
  INFO(r.output);
  REQUIRE(r.status == 0);
  return r.output;
}

// Several `geospar ARGS` side by side, one thread each, their outputs in `scratch` (which
// exists): a driver test holds two cores, and independent small serial runs end sooner
// together than one after the other (results do not depend on the thread count).
inline std::vector<CommandResult> run_geospar_side_by_side(const std::vector<std::string>& args,
                                                           const std::filesystem::path& scratch) {
  auto log = [&](std::size_t k) { return scratch / ("run" + std::to_string(k) + ".log"); };
  auto status = [&](std::size_t k) { return scratch / ("run" + std::to_string(k) + ".status"); };
  std::string command;
  for (std::size_t k = 0; k < args.size(); ++k) {
    for (const std::string& part :
         {std::string("("), singleton_environment(), std::string("OMP_NUM_THREADS=1 "), std::string(GEOSPAR_EXE),
          std::string(" "), args[k], std::string(" > '"), log(k).string(), std::string("' 2>&1; echo $? > '"),
          status(k).string(), std::string("') & ")})
      command.append(part);
  }
  command += "wait";
  REQUIRE(std::system(command.c_str()) == 0);
  std::vector<CommandResult> results;
  for (std::size_t k = 0; k < args.size(); ++k) {
    std::ifstream code(status(k)), text(log(k));
    CommandResult r{-1, {std::istreambuf_iterator<char>(text), std::istreambuf_iterator<char>()}};
    code >> r.status;
    results.push_back(r);
  }
  return results;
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

// The first line of a command's output that starts with `prefix`; empty when none does.
inline std::string line_starting(const std::string& output, const std::string& prefix) {
  for (std::size_t begin = 0; begin < output.size();) {
    const std::size_t end = std::min(output.find('\n', begin), output.size());
    if (output.compare(begin, prefix.size(), prefix) == 0) return output.substr(begin, end - begin);
    begin = end + 1;
  }
  return {};
}

}  // namespace geospar::test
