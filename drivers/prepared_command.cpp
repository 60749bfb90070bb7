// geospar prepared list|clean (commands.hpp).
#include <chrono>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <string>

#include "drivers/commands.hpp"
#include "drivers/prepared_store.hpp"

namespace geospar::drivers {

namespace {

// The root table's `title = "…"` line of a resolved deck (its root keys come before its
// first [table] line), or "".
std::string deck_title(const std::string& deck) {
  std::istringstream lines(deck);
  const std::string key = "title = ";
  for (std::string line; std::getline(lines, line) && (line.empty() || line.front() != '[');)
    if (line.compare(0, key.size(), key) == 0) return line.substr(key.size());
  return "";
}

std::string local_time(std::filesystem::file_time_type t) {
  const auto system = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
      t - std::filesystem::file_time_type::clock::now() + std::chrono::system_clock::now());
  const std::time_t c = std::chrono::system_clock::to_time_t(system);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M", std::localtime(&c));
  return text;
}

}  // namespace

int prepared_command(const PreparedOptions& options, const parallel::Communicator& mpi) {
  if (mpi.rank() != 0) return 0;
  const auto folder = prepared_store_folder(options.folder);
  if (!folder) {
    std::printf("geospar prepared: no store (--prepared none, GEOSPAR_PREPARED=none, or no home folder)\n");
    return 0;
  }
  const PreparedStore store(*folder, 0);
  if (options.action == "clean") {
    std::printf("geospar prepared: %zu file(s) removed from %s\n", store.clean(), folder->string().c_str());
    return 0;
  }
  const std::vector<PreparedEntry> entries = store.entries();
  std::uintmax_t total = 0;
  for (const PreparedEntry& e : entries) total += e.bytes;
  std::printf("geospar prepared: %s: %zu entr%s, %.1f MB\n", folder->string().c_str(), entries.size(),
              entries.size() == 1 ? "y" : "ies", static_cast<double>(total) / (1024.0 * 1024.0));
  for (const PreparedEntry& e : entries) {
    std::string what;
    try {
      const io::Checkpoint c = io::read_checkpoint(MPI_COMM_SELF, e.path.string());
      what = c.kind + ", step " + std::to_string(c.step) + ", " + deck_title(c.resolved_deck);
    } catch (const io::CheckpointError& error) {
      what = std::string("cannot be used: ") + error.what();
    }
    std::printf("  %s  %8.2f MB  used %s  %s\n", e.path.filename().string().c_str(),
                static_cast<double>(e.bytes) / (1024.0 * 1024.0), local_time(e.used).c_str(), what.c_str());
  }
  return 0;
}

}  // namespace geospar::drivers
