// Owners, ghost pieces and the per-step exchanges of the sheet nodes.
#include "parallel/halo/sheet_halo.hpp"

#include <algorithm>
#include <array>
#include <span>

#include "core/system/system_state.hpp"
#include "parallel/halo/field_policy.hpp"
#include "parallel/mpi/mpi_check.hpp"

namespace geospar::parallel {

namespace {

constexpr int tag_sheet_build = 111;
constexpr int tag_sheet_reverse = 112;
constexpr int tag_sheet_forward = 113;
constexpr std::size_t state_doubles = 4;  // x, y, vx, vy
constexpr std::size_t sums_per_node = core::SystemState::node_sum_count;

// Posts a receive for every `in` buffer from its link's rank (a message may be
// shorter than its buffer) and a send of the first out_words[k] words of every `out`
// buffer to its link's rank, then waits for all.
template <class T, class Link>
void swap_buffers(MPI_Comm comm, const std::vector<Link>& out_links, const std::vector<std::vector<T>>& out,
                  std::span<const std::size_t> out_words, const std::vector<Link>& in_links,
                  std::vector<std::vector<T>>& in, MPI_Datatype type, int tag, std::vector<MPI_Request>& requests) {
  requests.assign(in_links.size() + out_links.size(), MPI_REQUEST_NULL);
  for (std::size_t k = 0; k < in_links.size(); ++k)
    GEOSPAR_MPI(
        MPI_Irecv(in[k].data(), static_cast<int>(in[k].size()), type, in_links[k].rank, tag, comm, &requests[k]));
  for (std::size_t k = 0; k < out_links.size(); ++k)
    GEOSPAR_MPI(MPI_Isend(out[k].data(), static_cast<int>(out_words[k]), type, out_links[k].rank, tag, comm,
                          &requests[in_links.size() + k]));
  GEOSPAR_MPI(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE));
}

}  // namespace

SheetHalo::SheetHalo(MPI_Comm comm) : comm_(comm) {
  GEOSPAR_MPI(MPI_Comm_rank(comm_, &rank_));
  GEOSPAR_MPI(MPI_Comm_size(comm_, &size_));
}

void SheetHalo::assign_owners(core::SheetStore& s, const CellPartition& partition) {
  owner_.assign(s.chains.size(), 0);
  for (std::size_t c = 0; c < s.chains.size(); ++c) {
    core::SheetChain& chain = s.chains[c];
    const auto middle = static_cast<std::size_t>(chain.node_begin + chain.node_count / 2);
    owner_[c] = partition.owner(partition.grid().cell_of(s.x[middle]));
    chain.owned = owner_[c] == rank_;
  }
  core::drop_ghost_pieces(s);
}

void SheetHalo::build(core::SheetStore& s, const CellPartition& partition, double margin) {
  const DecompositionGrid& grid = partition.grid();
  // 1. Owner side: which of its elements each rank needs, padded by one element.
  std::vector<std::vector<core::GhostSheetNode>> outgoing(static_cast<std::size_t>(size_));
  owned_.clear();
  std::vector<std::vector<std::pair<std::size_t, std::int64_t>>> sent(static_cast<std::size_t>(size_));  // (chain, gid)
  std::vector<std::uint8_t> wanted;  // per element of the chain: the rank being filled wants it
  for (std::size_t c = 0; c < s.chains.size(); ++c) {
    const core::SheetChain& chain = s.chains[c];
    if (!chain.owned) continue;
    const auto e0 = static_cast<std::size_t>(chain.element_begin);
    const std::size_t elements = static_cast<std::size_t>(chain.element_end) - e0;
    // Ranks met by each element's reach box, as (rank, element offset) pairs.
    std::vector<std::pair<int, std::size_t>> met;
    const double box = margin + chain.half_thickness;
    for (std::size_t k = 0; k < elements; ++k) {
      const auto q = static_cast<std::size_t>(s.element_node[e0 + k]);
      const core::Vec2 lo = s.x[q].cwiseMin(s.x[q + 1]) - core::Vec2(box, box);
      const core::Vec2 hi = s.x[q].cwiseMax(s.x[q + 1]) + core::Vec2(box, box);
      const int c0 = grid.cell_of(lo), c1 = grid.cell_of(hi);
      for (int cy = grid.iy(c0); cy <= grid.iy(c1); ++cy)
        for (int cx = grid.ix(c0); cx <= grid.ix(c1); ++cx) {
          const int r = partition.owner(grid.cell_at(cx, cy));
          if (r != rank_) met.emplace_back(r, k);
        }
    }
    std::sort(met.begin(), met.end());
    met.erase(std::unique(met.begin(), met.end()), met.end());
    for (std::size_t m = 0; m < met.size();) {
      const int r = met[m].first;
      wanted.assign(elements, 0);
      for (; m < met.size() && met[m].first == r; ++m) {
        const std::size_t k = met[m].second;
        wanted[k] = 1;
        if (k > 0) wanted[k - 1] = 1;
        if (k + 1 < elements) wanted[k + 1] = 1;
      }
      // The nodes of the wanted elements, in gid order.
      for (std::size_t n = 0; n <= elements; ++n) {
        const bool held = (n < elements && wanted[n]) || (n > 0 && wanted[n - 1]);
        if (!held) continue;
        const auto q = static_cast<std::size_t>(chain.node_begin) + n;
        core::GhostSheetNode g;
        g.gid = s.node_gid[q];
        g.chain = static_cast<std::int32_t>(c);
        g.x[0] = s.x[q].x(), g.x[1] = s.x[q].y(), g.v[0] = s.v[q].x(), g.v[1] = s.v[q].y();
        g.mass = s.mass[q];
        g.next_rest_length = n < elements ? s.rest_length[e0 + n] : 0.0;
        outgoing[static_cast<std::size_t>(r)].push_back(g);
        sent[static_cast<std::size_t>(r)].emplace_back(c, g.gid);
      }
    }
  }
  // 2. All to all: the pieces (any rank may own a chain crossing this rank's cells),
  //    each node as its record (field_policy.hpp).
  constexpr std::size_t node_bytes = record_bytes(ghost_node_fields);
  std::vector<std::vector<char>> out_bytes(outgoing.size()), in_bytes(outgoing.size());
  std::vector<int> send_counts(static_cast<std::size_t>(size_)), recv_counts(static_cast<std::size_t>(size_));
  for (std::size_t r = 0; r < outgoing.size(); ++r) {
    for (core::GhostSheetNode& g : outgoing[r]) pack_record(ghost_node_fields, g, out_bytes[r]);
    send_counts[r] = static_cast<int>(out_bytes[r].size());
  }
  GEOSPAR_MPI(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm_));
  requests_.clear();
  for (std::size_t r = 0; r < in_bytes.size(); ++r) {
    if (recv_counts[r] == 0) continue;
    in_bytes[r].resize(static_cast<std::size_t>(recv_counts[r]));
    requests_.emplace_back();
    GEOSPAR_MPI(MPI_Irecv(in_bytes[r].data(), recv_counts[r], MPI_BYTE, static_cast<int>(r), tag_sheet_build, comm_,
                          &requests_.back()));
  }
  for (std::size_t r = 0; r < out_bytes.size(); ++r) {
    if (send_counts[r] == 0) continue;
    requests_.emplace_back();
    GEOSPAR_MPI(MPI_Isend(out_bytes[r].data(), send_counts[r], MPI_BYTE, static_cast<int>(r), tag_sheet_build, comm_,
                          &requests_.back()));
  }
  GEOSPAR_MPI(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE));
  std::vector<std::vector<core::GhostSheetNode>> incoming(static_cast<std::size_t>(size_));
  for (std::size_t r = 0; r < in_bytes.size(); ++r) {
    const char* cursor = in_bytes[r].data();
    for (std::size_t k = 0; k < in_bytes[r].size() / node_bytes; ++k)
      incoming[r].push_back(unpack_record(ghost_node_fields, cursor));
  }
  // 3. Ghost side: the new pieces, then the links in wire order (owners ascending).
  std::vector<core::GhostSheetNode> pieces;
  for (const auto& from : incoming) pieces.insert(pieces.end(), from.begin(), from.end());
  core::set_ghost_pieces(s, pieces);
  // Node indices only now: the new pieces moved the owned chains' nodes too.
  ghosts_.clear();
  for (std::size_t r = 0; r < incoming.size(); ++r) {
    if (incoming[r].empty()) continue;
    Link link{static_cast<int>(r), {}};
    for (const core::GhostSheetNode& g : incoming[r])
      link.nodes.push_back(static_cast<std::int32_t>(core::node_index(s, static_cast<std::size_t>(g.chain), g.gid)));
    ghosts_.push_back(std::move(link));
  }
  for (std::size_t r = 0; r < sent.size(); ++r) {
    if (sent[r].empty()) continue;
    Link link{static_cast<int>(r), {}};
    for (const auto& [chain, gid] : sent[r])
      link.nodes.push_back(static_cast<std::int32_t>(core::node_index(s, chain, gid)));
    owned_.push_back(std::move(link));
  }
  state_out_.resize(owned_.size());
  sums_in_.resize(owned_.size());
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    state_out_[k].resize(state_doubles * owned_[k].nodes.size());
    sums_in_[k].resize(sums_per_node * core::ExactSum::max_packed_words * owned_[k].nodes.size());
  }
  state_in_.resize(ghosts_.size());
  sums_out_.resize(ghosts_.size());
  for (std::size_t k = 0; k < ghosts_.size(); ++k) {
    state_in_[k].resize(state_doubles * ghosts_[k].nodes.size());
    sums_out_[k].resize(sums_per_node * core::ExactSum::max_packed_words * ghosts_[k].nodes.size());
  }
}

void SheetHalo::reverse(std::vector<core::ExactSum>& node_sums) {
  // The partial sums travel packed (ExactSum::pack: a few words each), so a message
  // is as long as its sums need; the buffers hold the longest possible.
  sums_out_words_.resize(ghosts_.size());
  for (std::size_t k = 0; k < ghosts_.size(); ++k) {
    std::int64_t* out = sums_out_[k].data();
    for (const std::int32_t q : ghosts_[k].nodes)
      for (std::size_t j = 0; j < sums_per_node; ++j)
        out += node_sums[sums_per_node * static_cast<std::size_t>(q) + j].pack(out);
    sums_out_words_[k] = static_cast<std::size_t>(out - sums_out_[k].data());
  }
  swap_buffers(comm_, ghosts_, sums_out_, sums_out_words_, owned_, sums_in_, MPI_INT64_T, tag_sheet_reverse, requests_);
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    const std::int64_t* in = sums_in_[k].data();
    for (const std::int32_t q : owned_[k].nodes)
      for (std::size_t j = 0; j < sums_per_node; ++j)
        in = node_sums[sums_per_node * static_cast<std::size_t>(q) + j].add_packed(in);
  }
}

void SheetHalo::forward(core::SheetStore& s) {
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    double* out = state_out_[k].data();
    for (const std::int32_t q : owned_[k].nodes) {
      const auto uq = static_cast<std::size_t>(q);
      *out++ = s.x[uq].x(), *out++ = s.x[uq].y(), *out++ = s.v[uq].x(), *out++ = s.v[uq].y();
    }
  }
  state_out_words_.resize(owned_.size());
  for (std::size_t k = 0; k < owned_.size(); ++k) state_out_words_[k] = state_out_[k].size();
  swap_buffers(comm_, owned_, state_out_, state_out_words_, ghosts_, state_in_, MPI_DOUBLE, tag_sheet_forward,
               requests_);
  for (std::size_t k = 0; k < ghosts_.size(); ++k) {
    const double* in = state_in_[k].data();
    for (const std::int32_t q : ghosts_[k].nodes) {
      const auto uq = static_cast<std::size_t>(q);
      s.x[uq] = core::Vec2(in[0], in[1]);
      s.v[uq] = core::Vec2(in[2], in[3]);
      in += state_doubles;
    }
  }
}

std::size_t SheetHalo::ghost_nodes() const {
  std::size_t n = 0;
  for (const Link& link : ghosts_) n += link.nodes.size();
  return n;
}

}  // namespace geospar::parallel
