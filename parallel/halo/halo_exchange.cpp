// Migration, ghost creation and forward exchange of bodies between ranks.
#include "parallel/halo/halo_exchange.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "core/storage/rigid_layout.hpp"
#include "parallel/halo/field_policy.hpp"
#include "parallel/mpi/mpi_check.hpp"

namespace geospar::parallel {

namespace {

constexpr int tag_size = 101;
constexpr int tag_halo = 102;
constexpr int tag_forward = 103;
constexpr int tag_migrate = 105;

template <class T>
void put(std::vector<char>& buffer, const T& value) {
  const char* p = reinterpret_cast<const char*>(&value);
  buffer.insert(buffer.end(), p, p + sizeof(T));
}

template <class T>
T take(const char*& cursor) {
  T value;
  std::memcpy(&value, cursor, sizeof(T));
  cursor += sizeof(T);
  return value;
}

// Packs body k and its discs with the fields of `mode`.
void pack_body(core::SystemState& s, std::size_t k, Sync mode, std::vector<char>& buffer) {
  pack(body_fields, mode, s.bodies, k, buffer);
  const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
  for (std::size_t d = first; d < first + static_cast<std::size_t>(s.bodies.disc_count[k]); ++d)
    pack(disc_fields, mode, s.discs, d, buffer);
}

// Appends one body (and its discs) read at `cursor`; returns the new cursor.
const char* unpack_body(core::SystemState& s, Sync mode, const char* cursor) {
  const std::size_t k = s.bodies.size();
  s.bodies.resize(k + 1);
  cursor = unpack(body_fields, mode, s.bodies, k, cursor);
  s.bodies.force[k] = core::Vec2::Zero();
  s.bodies.torque[k] = 0.0;
  const std::size_t first = s.discs.size();
  s.bodies.disc_begin[k] = static_cast<std::int32_t>(first);
  s.discs.resize(first + static_cast<std::size_t>(s.bodies.disc_count[k]));
  for (std::size_t d = first; d < s.discs.size(); ++d) {
    cursor = unpack(disc_fields, mode, s.discs, d, cursor);
    s.discs.body[d] = static_cast<std::int32_t>(k);
  }
  core::place_body_discs(s.bodies, s.discs, k);
  return cursor;
}

}  // namespace

HaloExchange::HaloExchange(MPI_Comm comm, const DecompositionGrid& grid, const CellPartition& partition)
    : comm_(comm), grid_(grid), partition_(partition) {
  GEOSPAR_MPI(MPI_Comm_rank(comm_, &rank_));
  GEOSPAR_MPI(MPI_Comm_size(comm_, &size_));
  set_partition(partition);
}

void HaloExchange::set_partition(const CellPartition& partition) {
  partition_ = partition;
  neighbours_ = partition_.neighbour_ranks(rank_);
  send_list_.assign(neighbours_.size(), {});
  recv_first_.assign(neighbours_.size(), 0);
  recv_count_.assign(neighbours_.size(), 0);
  send_buffers_.assign(neighbours_.size(), {});
  recv_buffers_.assign(neighbours_.size(), {});
}

std::size_t HaloExchange::ghost_count(int source) const {
  const auto it = std::find(neighbours_.begin(), neighbours_.end(), source);
  return it == neighbours_.end() ? 0 : recv_count_[static_cast<std::size_t>(it - neighbours_.begin())];
}

void HaloExchange::keep_owned(core::SystemState& s) {
  std::vector<char> keep(s.bodies.size());
  for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = owner_of(s.bodies.x[k]) == rank_;
  std::vector<std::int32_t> order, disc_order;
  std::vector<char> scratch;
  core::keep_bodies(s.bodies, s.discs, keep, order, disc_order, scratch);
  s.owned_bodies = s.bodies.size();
}

void HaloExchange::insert_owned(core::SystemState& s, core::SystemState& incoming) {
  if (s.bodies.size() != s.owned_bodies) throw std::logic_error("insert_owned: drop the ghosts first");
  std::vector<char> buffer;
  for (std::size_t k = 0; k < incoming.bodies.size(); ++k) {
    if (owner_of(incoming.bodies.x[k]) != rank_) continue;
    buffer.clear();
    pack_body(incoming, k, on_migrate, buffer);
    unpack_body(s, on_migrate, buffer.data());
  }
  s.owned_bodies = s.bodies.size();
}

void HaloExchange::migrate(core::SystemState& s) {
  if (s.bodies.size() != s.owned_bodies) throw std::logic_error("migrate: drop the ghosts first");
  const std::size_t n = s.bodies.size();
  // Destination of every owned body, and of every disc gid (for the histories).
  std::vector<int> dest(n);
  std::vector<std::pair<std::int64_t, int>> leaving_discs;
  for (std::size_t k = 0; k < n; ++k) {
    dest[k] = owner_of(s.bodies.x[k]);
    if (dest[k] == rank_) continue;
    const auto first = static_cast<std::size_t>(s.bodies.disc_begin[k]);
    for (std::size_t d = first; d < first + static_cast<std::size_t>(s.bodies.disc_count[k]); ++d)
      leaving_discs.emplace_back(s.discs.gid[d], dest[k]);
  }
  std::sort(leaving_discs.begin(), leaving_discs.end());
  auto destination_of_disc = [&](std::int64_t gid) {
    const auto it = std::lower_bound(leaving_discs.begin(), leaving_discs.end(), std::pair{gid, -1});
    return (it != leaving_discs.end() && it->first == gid) ? it->second : -1;
  };

  // Messages: [body count][bodies with discs][history count][histories][sheet
  // history count][sheet histories].
  std::vector<std::vector<char>> bodies_out(static_cast<std::size_t>(size_)), histories_out(bodies_out.size()),
      sheet_out(bodies_out.size());
  std::vector<std::int64_t> body_count(bodies_out.size(), 0), history_count(bodies_out.size(), 0),
      sheet_count(bodies_out.size(), 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (dest[k] == rank_) continue;
    pack_body(s, k, on_migrate, bodies_out[static_cast<std::size_t>(dest[k])]);
    ++body_count[static_cast<std::size_t>(dest[k])];
  }
  // A disc's block of histories (its row's and its walls') goes with it, in its order.
  for (const core::KeyedHistory& h : s.pair_builder().remembered()) {
    const int d = destination_of_disc(h.first);
    if (d < 0) continue;
    pack_record(history_fields, h, histories_out[static_cast<std::size_t>(d)]);
    ++history_count[static_cast<std::size_t>(d)];
  }
  for (const core::KeyedSheetHistory& h : s.sheet_pair_builder().remembered()) {
    const int d = destination_of_disc(h.disc_gid);
    if (d < 0) continue;
    pack_record(sheet_history_fields, h, sheet_out[static_cast<std::size_t>(d)]);
    ++sheet_count[static_cast<std::size_t>(d)];
  }
  // Byte counts by all-to-all, then the payloads by non-blocking point-to-point
  // messages between the ranks that have something to say.
  std::vector<std::vector<char>> outgoing(bodies_out.size());
  std::vector<std::uint64_t> send_bytes(bodies_out.size(), 0), recv_bytes(bodies_out.size(), 0);
  for (std::size_t r = 0; r < bodies_out.size(); ++r) {
    if (static_cast<int>(r) == rank_ || body_count[r] + history_count[r] + sheet_count[r] == 0) continue;
    put(outgoing[r], body_count[r]);
    outgoing[r].insert(outgoing[r].end(), bodies_out[r].begin(), bodies_out[r].end());
    put(outgoing[r], history_count[r]);
    outgoing[r].insert(outgoing[r].end(), histories_out[r].begin(), histories_out[r].end());
    put(outgoing[r], sheet_count[r]);
    outgoing[r].insert(outgoing[r].end(), sheet_out[r].begin(), sheet_out[r].end());
    send_bytes[r] = outgoing[r].size();
  }
  GEOSPAR_MPI(MPI_Alltoall(send_bytes.data(), 1, MPI_UINT64_T, recv_bytes.data(), 1, MPI_UINT64_T, comm_));
  std::vector<std::vector<char>> incoming(bodies_out.size());
  requests_.clear();
  requests_.reserve(2 * bodies_out.size());
  for (std::size_t r = 0; r < bodies_out.size(); ++r) {
    if (recv_bytes[r] > 0) {
      incoming[r].resize(recv_bytes[r]);
      requests_.push_back(MPI_REQUEST_NULL);
      GEOSPAR_MPI(MPI_Irecv(incoming[r].data(), static_cast<int>(recv_bytes[r]), MPI_CHAR, static_cast<int>(r),
                            tag_migrate, comm_, &requests_.back()));
    }
    if (send_bytes[r] > 0) {
      requests_.push_back(MPI_REQUEST_NULL);
      GEOSPAR_MPI(MPI_Isend(outgoing[r].data(), static_cast<int>(send_bytes[r]), MPI_CHAR, static_cast<int>(r),
                            tag_migrate, comm_, &requests_.back()));
    }
  }
  GEOSPAR_MPI(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE));

  // Keep the bodies that stay, then append the arrivals in source-rank order.
  if (std::any_of(dest.begin(), dest.end(), [&](int d) { return d != rank_; })) {
    std::vector<char> keep(n);
    for (std::size_t k = 0; k < n; ++k) keep[k] = dest[k] == rank_;
    std::vector<std::int32_t> order, disc_order;
    std::vector<char> scratch;
    core::keep_bodies(s.bodies, s.discs, keep, order, disc_order, scratch);
  }
  auto& remembered = s.pair_builder().remembered();
  for (std::size_t r = 0; r < incoming.size(); ++r) {
    if (incoming[r].empty()) continue;
    const char* cursor = incoming[r].data();
    const auto bodies = take<std::int64_t>(cursor);
    for (std::int64_t b = 0; b < bodies; ++b) cursor = unpack_body(s, on_migrate, cursor);
    const auto histories = take<std::int64_t>(cursor);
    for (std::int64_t h = 0; h < histories; ++h) remembered.push_back(unpack_record(history_fields, cursor));
    const auto sheet_histories = take<std::int64_t>(cursor);
    for (std::int64_t h = 0; h < sheet_histories; ++h)
      s.sheet_pair_builder().remembered().push_back(unpack_record(sheet_history_fields, cursor));
  }
  s.owned_bodies = s.bodies.size();
}

void HaloExchange::exchange(std::vector<std::vector<char>>& send, std::vector<std::vector<char>>& receive, int tag) {
  // Sizes first, then the data; every neighbour sends to and receives from every other.
  const std::size_t m = neighbours_.size();
  std::vector<std::uint64_t> out_sizes(m), in_sizes(m);
  requests_.assign(2 * m, MPI_REQUEST_NULL);
  for (std::size_t q = 0; q < m; ++q) {
    out_sizes[q] = send[q].size();
    GEOSPAR_MPI(MPI_Irecv(&in_sizes[q], 1, MPI_UINT64_T, neighbours_[q], tag_size, comm_, &requests_[2 * q]));
    GEOSPAR_MPI(MPI_Isend(&out_sizes[q], 1, MPI_UINT64_T, neighbours_[q], tag_size, comm_, &requests_[2 * q + 1]));
  }
  GEOSPAR_MPI(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE));
  for (std::size_t q = 0; q < m; ++q) {
    receive[q].resize(in_sizes[q]);
    GEOSPAR_MPI(MPI_Irecv(receive[q].data(), static_cast<int>(in_sizes[q]), MPI_CHAR, neighbours_[q], tag, comm_,
                          &requests_[2 * q]));
    GEOSPAR_MPI(MPI_Isend(send[q].data(), static_cast<int>(out_sizes[q]), MPI_CHAR, neighbours_[q], tag, comm_,
                          &requests_[2 * q + 1]));
  }
  GEOSPAR_MPI(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE));
}

void HaloExchange::build_halo(core::SystemState& s) {
  if (s.bodies.size() != s.owned_bodies) throw std::logic_error("build_halo: drop the ghosts first");
  const std::size_t m = neighbours_.size();
  if (m == 0) return;  // one rank, or a part that touches no other: no ghosts
  std::vector<int> index_of(static_cast<std::size_t>(size_), -1);
  for (std::size_t q = 0; q < m; ++q) index_of[static_cast<std::size_t>(neighbours_[q])] = static_cast<int>(q);
  for (auto& list : send_list_) list.clear();
  for (std::size_t k = 0; k < s.owned_bodies; ++k) {
    const int cell = grid_.cell_of(s.bodies.x[k]);
    const int cx = cell % grid_.nx;
    const int cy = cell / grid_.nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx;
        const int y = cy + dy;
        if (x < 0 || y < 0 || x >= grid_.nx || y >= grid_.ny) continue;
        const int q = index_of[static_cast<std::size_t>(partition_.owner(y * grid_.nx + x))];
        if (q < 0) continue;  // this rank
        auto& list = send_list_[static_cast<std::size_t>(q)];
        if (list.empty() || list.back() != static_cast<std::int32_t>(k)) list.push_back(static_cast<std::int32_t>(k));
      }
  }
  for (std::size_t q = 0; q < m; ++q) {
    send_buffers_[q].clear();
    for (const std::int32_t k : send_list_[q]) pack_body(s, static_cast<std::size_t>(k), on_ghost, send_buffers_[q]);
  }
  exchange(send_buffers_, recv_buffers_, tag_halo);
  for (std::size_t q = 0; q < m; ++q) {
    recv_first_[q] = s.bodies.size();
    const char* cursor = recv_buffers_[q].data();
    const char* end = cursor + recv_buffers_[q].size();
    while (cursor < end) cursor = unpack_body(s, on_ghost, cursor);
    recv_count_[q] = s.bodies.size() - recv_first_[q];
  }
}

void HaloExchange::start_update(core::SystemState& s) {
  const std::size_t m = neighbours_.size();
  const std::size_t bytes = entry_bytes(body_fields, on_forward);
  requests_.assign(2 * m, MPI_REQUEST_NULL);
  for (std::size_t q = 0; q < m; ++q) {
    recv_buffers_[q].resize(recv_count_[q] * bytes);
    GEOSPAR_MPI(MPI_Irecv(recv_buffers_[q].data(), static_cast<int>(recv_buffers_[q].size()), MPI_CHAR, neighbours_[q],
                          tag_forward, comm_, &requests_[2 * q]));
    send_buffers_[q].clear();
    for (const std::int32_t k : send_list_[q])
      pack(body_fields, on_forward, s.bodies, static_cast<std::size_t>(k), send_buffers_[q]);
    GEOSPAR_MPI(MPI_Isend(send_buffers_[q].data(), static_cast<int>(send_buffers_[q].size()), MPI_CHAR, neighbours_[q],
                          tag_forward, comm_, &requests_[2 * q + 1]));
  }
}

void HaloExchange::finish_update(core::SystemState& s) {
  GEOSPAR_MPI(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE));
  for (std::size_t q = 0; q < neighbours_.size(); ++q) {
    const char* cursor = recv_buffers_[q].data();
    for (std::size_t k = recv_first_[q]; k < recv_first_[q] + recv_count_[q]; ++k)
      cursor = unpack(body_fields, on_forward, s.bodies, k, cursor);
  }
  s.place_ghost_discs();
}

}  // namespace geospar::parallel
