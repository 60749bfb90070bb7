// Writing and reading a checkpoint file (checkpoint_file.hpp).
#include "io/checkpoint/checkpoint_file.hpp"

#include <hdf5.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <regex>

#include <fcntl.h>
#include <unistd.h>

#include "geospar/build_info.hpp"
#include "io/checkpoint/fnv1a64.hpp"
#include "io/output/h5_attributes.hpp"
#include "io/output/h5_check.hpp"
#include "parallel/mpi/mpi_check.hpp"
#include "parallel/mpi/root_broadcast.hpp"

namespace geospar::io {

namespace {

constexpr const char* checkpoint_format = "geospar checkpoint";

std::string_view view(const std::vector<char>& bytes) { return {bytes.data(), bytes.size()}; }

void write_bytes(hid_t parent, const std::string& name, const std::vector<char>& bytes) {
  const hsize_t size = bytes.size();
  H5Id space{GEOSPAR_H5(H5Screate_simple(1, &size, nullptr)), H5Sclose};
  H5Id dataset{
      GEOSPAR_H5(H5Dcreate2(parent, name.c_str(), H5T_STD_U8LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)),
      H5Dclose};
  if (size > 0) GEOSPAR_H5(H5Dwrite(dataset.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()));
  write_scalar_attribute(dataset.get(), "fnv1a64", H5T_STD_U64LE, H5T_NATIVE_UINT64, fnv1a64(view(bytes)));
}

std::vector<char> read_bytes(hid_t parent, const std::string& name) {
  if (GEOSPAR_H5(H5Lexists(parent, name.c_str(), H5P_DEFAULT)) <= 0) throw CheckpointError("no dataset " + name);
  H5Id dataset{GEOSPAR_H5(H5Dopen2(parent, name.c_str(), H5P_DEFAULT)), H5Dclose};
  H5Id space{GEOSPAR_H5(H5Dget_space(dataset.get())), H5Sclose};
  hsize_t size = 0;
  if (H5Sget_simple_extent_ndims(space.get()) != 1) throw CheckpointError(name + " is not a byte string");
  GEOSPAR_H5(H5Sget_simple_extent_dims(space.get(), &size, nullptr));
  std::vector<char> bytes(size);
  if (size > 0) GEOSPAR_H5(H5Dread(dataset.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()));
  if (read_scalar_attribute<std::uint64_t>(dataset.get(), "fnv1a64", H5T_NATIVE_UINT64) != fnv1a64(view(bytes)))
    throw CheckpointError(name + " does not match its checksum");
  return bytes;
}

// Each rank's piece on rank 0, in rank order.
std::vector<std::vector<char>> gather_pieces(MPI_Comm comm, const std::vector<char>& mine) {
  int rank = 0, size = 1;
  GEOSPAR_MPI(MPI_Comm_rank(comm, &rank));
  GEOSPAR_MPI(MPI_Comm_size(comm, &size));
  if (mine.size() > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("checkpoint: a rank's state exceeds 2 GiB");
  const int sent = static_cast<int>(mine.size());
  std::vector<int> sizes(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size), 0);
  GEOSPAR_MPI(MPI_Gather(&sent, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, comm));
  long long total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = static_cast<int>(std::min<long long>(total, INT_MAX));
    total += sizes[r];
  }
  if (rank == 0 && total > INT_MAX) throw std::runtime_error("checkpoint: the state exceeds 2 GiB");
  std::vector<char> joined(rank == 0 ? static_cast<std::size_t>(total) : 0);
  GEOSPAR_MPI(MPI_Gatherv(mine.data(), sent, MPI_CHAR, joined.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, comm));
  std::vector<std::vector<char>> pieces;
  if (rank == 0)
    for (std::size_t r = 0; r < sizes.size(); ++r)
      pieces.emplace_back(joined.begin() + offsets[r], joined.begin() + offsets[r] + sizes[r]);
  return pieces;
}

// A file's bytes on the disk before its name changes.
void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("checkpoint: cannot reopen " + path + " to flush it");
  const int synced = ::fsync(fd);
  ::close(fd);
  if (synced != 0) throw std::runtime_error("checkpoint: cannot flush " + path);
}

// HDF5's error stack off while a file that may be damaged is read: one message, not its stack.
struct SilentErrors {
  H5E_auto2_t handler = nullptr;
  void* data = nullptr;
  SilentErrors() {
    H5Eget_auto2(H5E_DEFAULT, &handler, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~SilentErrors() { H5Eset_auto2(H5E_DEFAULT, handler, data); }
  SilentErrors(const SilentErrors&) = delete;
  SilentErrors& operator=(const SilentErrors&) = delete;
};

// A new file with its `format` and `layout` attributes.
H5Id create_with_format(const std::string& path, const char* format) {
  H5Id file{GEOSPAR_H5(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)), H5Fclose};
  write_string_attribute(file.get(), "format", format);
  write_scalar_attribute(file.get(), "layout", H5T_STD_I32LE, H5T_NATIVE_INT, checkpoint_layout);
  return file;
}

// The file opened read-only, its format and layout checked. Throws CheckpointError.
H5Id open_checked(const std::string& path, const std::string& format) {
  if (!std::filesystem::is_regular_file(path)) throw CheckpointError("no such file");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw CheckpointError("not an HDF5 file, or a damaged one");
  H5Id file{id, H5Fclose};
  try {
    const hid_t root = file.get();
    if (GEOSPAR_H5(H5Aexists(root, "format")) <= 0 || read_string_attribute(root, "format") != format)
      throw CheckpointError("not a " + format);
    const int layout = read_scalar_attribute<int>(root, "layout", H5T_NATIVE_INT);
    if (layout == 1 || layout == 2)
      throw CheckpointError("of layout " + std::to_string(layout) +
                            ", whose contact histories are shear vectors; this geospar (" + build_info::version +
                            ") keeps a scalar along the tangent and reads layout " + std::to_string(checkpoint_layout) +
                            " only: run the deck again from its start");
    if (layout != checkpoint_layout)
      throw CheckpointError("of layout " + std::to_string(layout) + "; this geospar (" + build_info::version +
                            ") reads layout " + std::to_string(checkpoint_layout) + " only");
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(e.what());
  }
  return file;
}

// `write` fills a file created at path.tmp-<host>-<pid>, which is then flushed and
// renamed to path. The temporary is the writer's own: two jobs that write one file at
// once (the record of a study folder that two array tasks claim) each rename a whole
// file, the last one staying.
template <class Write>
void write_atomically(const std::string& path, const char* format, Write write) {
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  const std::string temporary = path + ".tmp-" + host + "-" + std::to_string(getpid());
  try {
    {
      H5Id file = create_with_format(temporary, format);
      write(file.get());
      file.close("H5Fclose");
    }
    sync_file(temporary);
    std::filesystem::rename(temporary, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

const char* stage_name(CheckpointStage stage) { return stage == CheckpointStage::preparation ? "preparation" : "run"; }

CheckpointStage stage_of(const std::string& name) {
  if (name == "preparation") return CheckpointStage::preparation;
  if (name == "run") return CheckpointStage::run;
  throw CheckpointError("of an unknown stage '" + name + "'");
}

void write_file(hid_t root, const Checkpoint& c) {
  write_string_attribute(root, "version", c.version);
  write_string_attribute(root, "git_sha", c.git_sha);
  write_string_attribute(root, "kind", c.kind);
  write_string_attribute(root, "stage", stage_name(c.stage));
  write_scalar_attribute(root, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, c.step);
  write_scalar_attribute(root, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, c.time);
  write_scalar_attribute(root, "ranks", H5T_STD_I32LE, H5T_NATIVE_INT, c.ranks);
  write_bytes(root, "deck_resolved", std::vector<char>(c.resolved_deck.begin(), c.resolved_deck.end()));
  H5Id state{GEOSPAR_H5(H5Gcreate2(root, "state", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)), H5Gclose};
  write_bytes(state.get(), "shared", c.shared);
  for (std::size_t r = 0; r < c.pieces.size(); ++r) write_bytes(state.get(), "piece_" + std::to_string(r), c.pieces[r]);
  write_bytes(root, "driver", c.driver);
  core::ByteWriter output;
  write_progress(output, c.output);
  write_bytes(root, "output", output.bytes());
  state.close("H5Gclose(/state)");
}

Checkpoint read_file(const std::string& path) {
  const SilentErrors silent;
  H5Id file = open_checked(path, checkpoint_format);
  const hid_t root = file.get();
  Checkpoint c;
  try {
    c.version = read_string_attribute(root, "version");
    c.git_sha = read_string_attribute(root, "git_sha");
    c.kind = read_string_attribute(root, "kind");
    c.stage = stage_of(read_string_attribute(root, "stage"));
    c.step = read_scalar_attribute<std::int64_t>(root, "step", H5T_NATIVE_INT64);
    c.time = read_scalar_attribute<double>(root, "time", H5T_NATIVE_DOUBLE);
    c.ranks = read_scalar_attribute<int>(root, "ranks", H5T_NATIVE_INT);
    if (c.ranks < 1) throw CheckpointError("written by " + std::to_string(c.ranks) + " ranks");
    const std::vector<char> deck = read_bytes(root, "deck_resolved");
    c.resolved_deck.assign(deck.begin(), deck.end());
    if (GEOSPAR_H5(H5Lexists(root, "state", H5P_DEFAULT)) <= 0) throw CheckpointError("no group /state");
    H5Id state{GEOSPAR_H5(H5Gopen2(root, "state", H5P_DEFAULT)), H5Gclose};
    c.shared = read_bytes(state.get(), "shared");
    for (int r = 0; r < c.ranks; ++r) c.pieces.push_back(read_bytes(state.get(), "piece_" + std::to_string(r)));
    c.driver = read_bytes(root, "driver");
    const std::vector<char> output = read_bytes(root, "output");
    core::ByteReader in(output, "output progress");
    c.output = read_progress(in);
    in.expect_end();
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {  // a missing attribute, an HDF5 call that failed, a stream cut short
    throw CheckpointError(e.what());
  }
  return c;
}

void put_checkpoint(core::ByteWriter& out, const Checkpoint& c) {
  out.put(c.kind);
  out.put(c.stage);
  out.put(c.resolved_deck);
  out.put(c.version);
  out.put(c.git_sha);
  out.put(c.step);
  out.put(c.time);
  out.put(c.ranks);
  out.put(c.shared);
  out.put(static_cast<std::uint64_t>(c.pieces.size()));
  for (const std::vector<char>& p : c.pieces) out.put(p);
  out.put(c.driver);
  write_progress(out, c.output);
}

Checkpoint get_checkpoint(core::ByteReader& in) {
  Checkpoint c;
  in.get(c.kind);
  in.get(c.stage);
  in.get(c.resolved_deck);
  in.get(c.version);
  in.get(c.git_sha);
  in.get(c.step);
  in.get(c.time);
  in.get(c.ranks);
  in.get(c.shared);
  c.pieces.resize(in.get<std::uint64_t>());
  for (std::vector<char>& p : c.pieces) in.get(p);
  in.get(c.driver);
  c.output = read_progress(in);
  return c;
}

}  // namespace

core::ResumedState Checkpoint::state() const {
  try {
    core::ByteReader shared_in(shared, "checkpoint /state/shared");
    std::vector<core::ByteReader> piece_in;
    for (std::size_t r = 0; r < pieces.size(); ++r)
      piece_in.emplace_back(pieces[r], "checkpoint /state/piece_" + std::to_string(r));
    return core::read_state(shared_in, piece_in);
  } catch (const core::ArchiveError& e) {
    throw CheckpointError(e.what());
  }
}

std::string checkpoint_path(const std::string& output_path, std::int64_t step) {
  std::filesystem::path p(output_path);
  p.replace_extension();
  return p.string() + ".ckpt-" + std::to_string(step) + ".h5";
}

std::vector<std::pair<std::int64_t, std::string>> checkpoints_of(const std::string& output_path) {
  std::filesystem::path p(output_path);
  const std::filesystem::path folder = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  const std::string stem = p.stem().string();
  std::vector<std::pair<std::int64_t, std::string>> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = stem + ".ckpt-";
    if (name.size() <= prefix.size() + 3 || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - 3, 3, ".h5") != 0)
      continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 3);
    if (digits.empty() || digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    found.emplace_back(std::stoll(digits), entry.path().string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

namespace {

// write_checkpoint's work: `output` is the output's progress at the step (rank 0's).
void write_checkpoint_at(MPI_Comm comm, OutputProgress output, CheckpointStage stage, const std::string& path,
                         const std::string& kind, const std::string& resolved_deck, const core::SystemState& state,
                         const std::vector<char>& driver, int keep) {
  int rank = 0, size = 1;
  GEOSPAR_MPI(MPI_Comm_rank(comm, &rank));
  GEOSPAR_MPI(MPI_Comm_size(comm, &size));
  core::ByteWriter piece;
  core::write_owned_state(piece, state);
  Checkpoint c;
  c.pieces = gather_pieces(comm, piece.bytes());
  std::string failure;
  if (rank == 0) {
    c.kind = kind;
    c.stage = stage;
    c.resolved_deck = resolved_deck;
    c.version = build_info::version;
    c.git_sha = build_info::git_sha;
    c.step = state.step_index();
    c.time = state.time();
    c.ranks = size;
    core::ByteWriter shared;
    core::write_shared_state(shared, state);
    c.shared = shared.take();
    c.driver = driver;
    c.output = std::move(output);
    try {
      write_atomically(path, checkpoint_format, [&c](hid_t root) { write_file(root, c); });
      const auto all = checkpoints_of(c.output.path);
      for (std::size_t k = 0; k + static_cast<std::size_t>(keep) < all.size(); ++k)
        if (all[k].second != path) std::filesystem::remove(all[k].second);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  std::vector<char> message(failure.begin(), failure.end());
  parallel::broadcast_bytes(comm, message);
  if (!message.empty())
    throw std::runtime_error("cannot write the checkpoint " + path + ": " +
                             std::string(message.begin(), message.end()));
}

}  // namespace

void write_checkpoint(OutputFile& out, const std::string& path, const std::string& kind,
                      const std::string& resolved_deck, const core::SystemState& state, const std::vector<char>& driver,
                      int keep) {
  write_checkpoint_at(out.comm(), out.progress(), CheckpointStage::run, path, kind, resolved_deck, state, driver, keep);
}

void write_preparation_checkpoint(MPI_Comm comm, const std::string& output, const std::string& path,
                                  const std::string& kind, const std::string& resolved_deck,
                                  const core::SystemState& state, const std::vector<char>& driver, int keep) {
  OutputProgress begun;
  begun.path = output;
  write_checkpoint_at(comm, std::move(begun), CheckpointStage::preparation, path, kind, resolved_deck, state, driver,
                      keep);
}

Checkpoint read_checkpoint(MPI_Comm comm, const std::string& path) {
  int rank = 0;
  GEOSPAR_MPI(MPI_Comm_rank(comm, &rank));
  std::vector<char> bytes;
  std::string failure;
  if (rank == 0) {
    try {
      core::ByteWriter out;
      put_checkpoint(out, read_file(path));
      bytes = out.take();
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  std::vector<char> message(failure.begin(), failure.end());
  parallel::broadcast_bytes(comm, message);
  if (!message.empty())
    throw CheckpointError("the checkpoint " + path + " cannot be used: " + std::string(message.begin(), message.end()));
  parallel::broadcast_bytes(comm, bytes);
  core::ByteReader in(bytes, "checkpoint");
  return get_checkpoint(in);
}

void write_record(const std::string& path, const std::string& format, const std::string& resolved_deck,
                  const std::vector<char>& bytes) {
  write_atomically(path, format.c_str(), [&](hid_t root) {
    write_bytes(root, "deck_resolved", std::vector<char>(resolved_deck.begin(), resolved_deck.end()));
    write_bytes(root, "record", bytes);
  });
}

Record read_record(const std::string& path, const std::string& format) {
  const SilentErrors silent;
  H5Id file = open_checked(path, format);
  Record r;
  try {
    const std::vector<char> deck = read_bytes(file.get(), "deck_resolved");
    r.resolved_deck.assign(deck.begin(), deck.end());
    r.bytes = read_bytes(file.get(), "record");
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(e.what());
  }
  return r;
}

}  // namespace geospar::io
