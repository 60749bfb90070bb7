// Geosynthetic sheets as chains of dynamic spar elements (DESIGN §2.6; the paper's
// §2, eq. 1–3), in structure-of-arrays form. A chain is a contiguous run of nodes
// [node_begin, node_end) and of elements [element_begin, element_end); its element
// q joins its nodes q and q + 1 (one element fewer than nodes). Node masses are
// lumped: m_q = s·ρ_A·(l0_{q−1} + l0_q)/2, ρ_A the areal mass and s the chain's mass
// scale (≥ 1, dynamic relaxation: larger masses allow a larger time step).
//
// Ids: a node's gid is global across chains; an element's gid is its first node's
// gid (a chain's last node starts no element), so both are unique.
//
// Ownership (DESIGN §4): a rank advances the chains it owns and holds all their nodes;
// of another rank's chain it holds a ghost piece, the nodes near its cells, refreshed
// by the parallel layer (parallel/halo/sheet_halo.hpp). A piece may have gaps: its
// nodes are sorted by gid and its elements are those whose two nodes it holds.
// Serial runs own every chain.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/storage/vec2.hpp"

namespace geospar::core {

enum class NodeMotion : std::uint8_t {
  free,    // moves under its forces
  fixed,   // held in place
  driven,  // moves at a prescribed velocity (the pull-out head)
  held,    // held in place while the samples are prepared, free once the pulls start
  guided,  // a pulled node of a pull_free_across chain before its pull: held along the pull, free across it
};

struct SheetChain {
  std::int64_t gid = 0;
  std::string name;
  std::int64_t first_node_gid = 0;                  // the whole chain: node gids [first, first + node_count)
  std::int32_t node_count = 0;                      // nodes of the whole chain (≥ 2)
  bool owned = true;                                // this rank advances it (and holds all its nodes)
  std::int32_t node_begin = 0, node_end = 0;        // this rank's node indices of the chain
  std::int32_t element_begin = 0, element_end = 0;  // this rank's element indices of the chain
  int material = 0;                                 // row of the contact table
  double stiffness = 0.0;                           // J, N/m (tension per unit width per unit strain)
  double half_thickness = 0.0;                      // t/2, m: grains touch the sheet at this distance from its line
  double mass_scale = 1.0;                          // s ≥ 1 applied to every node mass
  std::optional<double> local_damping;              // Cundall α of its nodes; none: the run's α
  bool pull_free_across = false;                    // its driven node moves freely across the pull (guided along it)
  // A sheet laid during the preparation: until the sample named `laid_after` is prepared
  // it forms no grain contacts (the soil below it is deposited through it) and its
  // nodes are held; then it is laid (the same on every rank).
  bool laid = true;
  std::string laid_after;
  std::int64_t last_element_gid() const { return first_node_gid + node_count - 2; }
};

struct SheetStore {
  // ---- nodes ----
  std::vector<std::int64_t> node_gid;
  std::vector<std::int32_t> node_chain;  // index into chains
  std::vector<Vec2> x;                   // m
  std::vector<Vec2> v;                   // at t − dt/2, m/s
  std::vector<double> mass;              // kg per metre width
  std::vector<NodeMotion> motion;
  std::vector<Vec2> drive_velocity;       // driven nodes: the prescribed velocity, m/s
  std::vector<double> drive_start;        // driven nodes: held until this time, s (before start_pulls: the delay)
  std::vector<Vec2> contact_force;        // Σ ξ·(−f) of the grain contacts this step, N/m
  std::vector<Vec2> force;                // total this step: elements + contacts + m·g, N/m
  std::vector<Vec2> reaction;             // fixed and driven nodes: the force that holds them to their motion, N/m
  std::vector<double> contact_stiffness;  // Σ ξ·kn of this step's touching contacts, Pa (time step)

  // ---- elements (element e joins nodes element_node[e] and element_node[e] + 1) ----
  std::vector<std::int64_t> element_gid;
  std::vector<std::int32_t> element_node;
  std::vector<std::int32_t> element_chain;
  std::vector<double> rest_length;  // l0, m
  std::vector<double> strain;       // ε = (l − l0)/l0, this step
  std::vector<double> tension;      // T = max(J·ε, 0), N/m, this step

  std::vector<SheetChain> chains;

  std::size_t nodes() const { return node_gid.size(); }
  std::size_t elements() const { return element_gid.size(); }
  const SheetChain& chain_of_element(std::size_t e) const { return chains[static_cast<std::size_t>(element_chain[e])]; }
};

// A node a rank needs and does not hold: its ghost piece of another rank's chain is
// missing a neighbour of an element it holds (the parallel layer makes this a fatal
// error naming the rank and the step).
class MissingSheetNode : public std::runtime_error {
 public:
  MissingSheetNode(const std::string& chain, std::int64_t node_gid);
  std::int64_t node_gid() const { return node_gid_; }

 private:
  std::int64_t node_gid_;
};

// The element `direction` (±1) steps from e along its chain: e + direction when the
// chain continues there (element e is not its chain's first or last). Throws
// MissingSheetNode when this rank's piece does not hold it.
std::size_t adjacent_element(const SheetStore& sheets, std::size_t e, int direction);

// One node of a chain as it travels to a ghost piece: what grain contacts read of it
// and the rest length of the element it starts (used when the piece holds the next
// node too). Ghost nodes are never advanced here: their motion stays `free`.
struct GhostSheetNode {
  std::int64_t gid = 0;
  std::int32_t chain = 0;  // index into chains (the same on every rank)
  double x[2] = {0.0, 0.0}, v[2] = {0.0, 0.0};
  double mass = 0.0;
  double next_rest_length = 0.0;
};

// Drops the nodes and elements of every chain this rank does not own.
void drop_ghost_pieces(SheetStore& sheets);
// Replaces the ghost pieces by `nodes` (of chains not owned here; any order, no
// duplicates): each chain's nodes sorted by gid, an element between every two
// consecutive gids held. Owned chains keep their nodes and state.
void set_ghost_pieces(SheetStore& sheets, std::vector<GhostSheetNode> nodes);
// Index of the node `gid` of chain c held here; throws MissingSheetNode if none.
std::size_t node_index(const SheetStore& sheets, std::size_t c, std::int64_t gid);

// What a deck says of one sheet.
struct SheetSpec {
  std::string name;
  int material = 0;
  double stiffness = 0.0;               // J, N/m (> 0)
  double areal_mass = 0.0;              // ρ_A, kg/m² (> 0)
  double thickness = 0.0;               // t, m (≥ 0)
  double element_length = 0.0;          // largest element length, m (> 0)
  double mass_scale = 1.0;              // ≥ 1
  std::optional<double> local_damping;  // α of the nodes in [0, 1); none: the run's
};

// Lays a chain along `polyline` (two or more distinct vertices): each polyline
// segment is split into ⌈length / element_length⌉ equal elements at rest (l0 = their
// length), every vertex is a node; all nodes free and at rest. Node gids
// first_node_gid, first_node_gid + 1, … along the chain. Returns the chain's index.
// Throws std::invalid_argument for a bad spec or a degenerate polyline.
std::size_t add_sheet(SheetStore& sheets, const std::vector<Vec2>& polyline, const SheetSpec& spec,
                      std::int64_t chain_gid, std::int64_t first_node_gid);

}  // namespace geospar::core
