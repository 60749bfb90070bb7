// The store of prepared states (prepared_store.hpp).
#include "drivers/prepared_store.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "io/checkpoint/fnv1a64.hpp"
#include "parallel/mpi/root_broadcast.hpp"

namespace geospar::drivers {

namespace {

// The FNV-1a hash of this process's executable, read once.
std::uint64_t build_hash() {
  static const std::uint64_t hash = [] {
    std::ifstream exe("/proc/self/exe", std::ios::binary);
    std::uint64_t h = io::fnv1a64_basis;
    char block[1 << 16];
    while (exe.read(block, sizeof block) || exe.gcount() > 0)
      h = io::fnv1a64({block, static_cast<std::size_t>(exe.gcount())}, h);
    return h;
  }();
  return hash;
}

std::string hex16(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

bool is_entry(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return name.size() == 19 && p.extension() == ".h5" && name.find_first_not_of("0123456789abcdef") == 16;
}

// A temporary of an entry's writer (io/checkpoint: <entry>.tmp-<host>-<pid>).
bool is_temporary(const std::filesystem::path& p) { return p.filename().string().find(".h5.tmp-") == 16; }

}  // namespace

std::string preparation_deck_text(const io::Deck& deck, const std::vector<std::string>& after_preparation) {
  std::vector<std::string> left_out = run_keys_after_preparation;
  left_out.insert(left_out.end(), after_preparation.begin(), after_preparation.end());
  return deck.resolved_toml_without(left_out);
}

std::optional<std::filesystem::path> prepared_store_folder(const std::string& option) {
  std::string chosen = option;
  if (chosen.empty())
    if (const char* env = std::getenv("GEOSPAR_PREPARED"); env && *env) chosen = env;
  if (chosen == "none") return std::nullopt;
  if (!chosen.empty()) return std::filesystem::path(chosen);
  if (const char* cache = std::getenv("XDG_CACHE_HOME"); cache && *cache)
    return std::filesystem::path(cache) / "geospar" / "prepared";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "geospar" / "prepared";
  return std::nullopt;
}

std::filesystem::path PreparedStore::entry_path(const std::string& kind, const std::string& deck_text) const {
  std::uint64_t h = io::fnv1a64(hex16(build_hash()));
  h = io::fnv1a64(kind + '\n', h);
  return folder_ / (hex16(io::fnv1a64(deck_text, h)) + ".h5");
}

void PreparedStore::mark_used(const std::filesystem::path& entry) const {
  std::error_code ignored;  // a store another run cleans meanwhile: nothing to mark
  std::filesystem::last_write_time(entry, std::filesystem::file_time_type::clock::now(), ignored);
}

void PreparedStore::commit(const std::filesystem::path& entry) const {
  mark_used(entry);
  std::vector<PreparedEntry> all = entries();
  std::uintmax_t total = 0;
  for (const PreparedEntry& e : all) total += e.bytes;
  for (auto e = all.rbegin(); e != all.rend() && total > limit_bytes_; ++e) {
    if (e->path == entry) continue;
    std::error_code ignored;  // another run's eviction may have taken it first
    if (std::filesystem::remove(e->path, ignored)) total -= e->bytes;
  }
}

std::vector<PreparedEntry> PreparedStore::entries() const {
  std::vector<PreparedEntry> found;
  std::error_code error;
  for (const auto& file : std::filesystem::directory_iterator(folder_, error)) {
    if (!is_entry(file.path())) continue;
    PreparedEntry e;
    e.path = file.path();
    e.bytes = file.file_size(error);
    e.used = file.last_write_time(error);
    if (!error) found.push_back(e);
  }
  std::sort(found.begin(), found.end(), [](const PreparedEntry& a, const PreparedEntry& b) { return a.used > b.used; });
  return found;
}

std::size_t PreparedStore::clean() const {
  std::size_t removed = 0;
  std::error_code error;
  for (const auto& file : std::filesystem::directory_iterator(folder_, error))
    if (is_entry(file.path()) || is_temporary(file.path())) removed += std::filesystem::remove(file.path(), error);
  return removed;
}

std::optional<io::Checkpoint> find_prepared(MPI_Comm comm, const PreparedStore& store,
                                            const std::filesystem::path& entry, const std::string& kind,
                                            const std::string& deck_text, bool talk) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::error_code error;
  if (!parallel::broadcast_flag(comm, rank == 0 && std::filesystem::exists(entry, error))) return std::nullopt;
  std::string refusal;
  try {
    io::Checkpoint c = io::read_checkpoint(comm, entry.string());
    if (c.stage == io::CheckpointStage::preparation && c.kind == kind && c.resolved_deck == deck_text) {
      if (rank == 0) store.mark_used(entry);
      return c;
    }
    refusal = "it holds another preparation under the same name";
  } catch (const io::CheckpointError& e) {
    refusal = e.what();
  }
  if (rank == 0) {
    if (talk)
      std::printf("geospar prepare: the stored preparation %s is not used (%s): it is removed, the samples prepared\n",
                  entry.string().c_str(), refusal.c_str());
    std::filesystem::remove(entry, error);
  }
  return std::nullopt;
}

void store_prepared(MPI_Comm comm, const PreparedStore& store, const std::filesystem::path& entry,
                    const std::string& kind, const std::string& deck_text, const core::SystemState& state,
                    const std::vector<char>& driver, bool talk) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) {
    std::error_code ignored;  // a folder that cannot be made fails the write below
    std::filesystem::create_directories(store.folder(), ignored);
  }
  std::string failure;
  try {
    io::write_preparation_checkpoint(comm, entry.string(), entry.string(), kind, deck_text, state, driver, 1);
    if (rank == 0) store.commit(entry);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (rank != 0) return;
  if (!failure.empty())
    std::fprintf(stderr, "geospar prepare: warning: the prepared state was not stored (%s); the run goes on\n",
                 failure.c_str());
  else if (talk)
    std::printf("geospar prepare: the prepared state stored as %s\n", entry.string().c_str());
}

}  // namespace geospar::drivers
