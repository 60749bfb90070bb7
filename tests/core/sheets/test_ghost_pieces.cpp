// Ghost pieces of another rank's chain (sheet_store.hpp): a piece holds the nodes it
// is given, sorted, with an element between consecutive gids only; owned chains keep
// their state; the joint rule on a piece that lacks a neighbour names the missing node.
#include <catch2/catch.hpp>

#include "core/sheets/element_forces.hpp"
#include "core/sheets/sheet_contact.hpp"

using namespace geospar;
using core::Vec2;

namespace {

// Two straight chains of 6 nodes (gids 0–5 and 10–15), 0.1 m elements.
core::SheetStore two_chains() {
  core::SheetStore s;
  core::SheetSpec spec;
  spec.stiffness = 1e5;
  spec.areal_mass = 1.0;
  spec.element_length = 0.1;
  spec.name = "near";
  core::add_sheet(s, {Vec2(0.0, 0.0), Vec2(0.5, 0.0)}, spec, 0, 0);
  spec.name = "far";
  core::add_sheet(s, {Vec2(0.0, 1.0), Vec2(0.5, 1.0)}, spec, 1, 10);
  return s;
}

core::GhostSheetNode ghost(const core::SheetStore& whole, std::size_t q) {
  core::GhostSheetNode g;
  g.gid = whole.node_gid[q];
  g.chain = whole.node_chain[q];
  g.x[0] = whole.x[q].x(), g.x[1] = whole.x[q].y();
  g.mass = whole.mass[q];
  g.next_rest_length = 0.1;
  return g;
}

}  // namespace

TEST_CASE("a ghost piece holds its nodes in gid order and elements between consecutive gids", "[sheets]") {
  const core::SheetStore whole = two_chains();
  core::SheetStore s = whole;
  s.chains[0].owned = false;  // "near" belongs to another rank
  s.x[7] = Vec2(0.1, 1.5);    // owned state survives the reassembly
  // Nodes 4, 1, 2 of "near" (out of order): elements 1–2 only; 4 stands alone.
  core::set_ghost_pieces(s, {ghost(whole, 4), ghost(whole, 1), ghost(whole, 2)});
  const core::SheetChain& near = s.chains[0];
  REQUIRE(near.node_end - near.node_begin == 3);
  CHECK(s.node_gid[0] == 1);
  CHECK(s.node_gid[1] == 2);
  CHECK(s.node_gid[2] == 4);
  REQUIRE(near.element_end - near.element_begin == 1);
  CHECK(s.element_gid[0] == 1);
  CHECK(s.rest_length[0] == 0.1);
  const core::SheetChain& far = s.chains[1];
  CHECK(far.node_end - far.node_begin == 6);
  CHECK(far.element_end - far.element_begin == 5);
  CHECK(s.node_gid[static_cast<std::size_t>(far.node_begin) + 1] == 11);
  CHECK(s.x[static_cast<std::size_t>(far.node_begin) + 1] == Vec2(0.1, 1.5));
  CHECK(core::node_index(s, 0, 4) == 2);
  CHECK_THROWS_AS(core::node_index(s, 0, 3), core::MissingSheetNode);

  core::drop_ghost_pieces(s);
  CHECK(s.chains[0].node_end == s.chains[0].node_begin);
  CHECK(s.nodes() == 6);
}

TEST_CASE("a ghost chain is never advanced here", "[sheets]") {
  core::SheetStore s = two_chains();
  s.chains[1].owned = false;
  const Vec2 before = s.x[8];
  core::update_element_tensions(s);
  core::sum_node_forces(s, Vec2(0.0, -9.81));
  core::integrate_nodes(s, 0.0, 1e-3, 0.0);
  CHECK(s.x[8] == before);  // the ghost chain stays where its owner put it
  CHECK(s.x[2].y() < 0.0);  // the owned chain falls
}

TEST_CASE("the joint rule on a piece without the next element names the missing node", "[sheets]") {
  const core::SheetStore whole = two_chains();
  core::SheetStore s = whole;
  s.chains[0].owned = false;
  core::set_ghost_pieces(s, {ghost(whole, 2), ghost(whole, 3)});  // element 2 only, from x = 0.2 to 0.3
  // A disc past the end of element 2 (u > 1): the next element (nodes 3–4) decides.
  try {
    (void)core::sheet_contact_geometry(s, 0, Vec2(0.31, 0.01), 0.02, 1);
    FAIL("no MissingSheetNode");
  } catch (const core::MissingSheetNode& missing) {
    CHECK(missing.node_gid() == 4);
    CHECK_THAT(missing.what(), Catch::Contains("sheet 'near'") && Catch::Contains("node 4"));
  }
  // Before its start the previous element (nodes 1–2) decides: node 1 is missing.
  CHECK_THROWS_WITH(core::sheet_contact_geometry(s, 0, Vec2(0.19, 0.01), 0.02, 1), Catch::Contains("node 1"));
  // Within the element nothing else is read.
  CHECK(core::sheet_contact_geometry(s, 0, Vec2(0.25, 0.01), 0.02, 1).handled);
}
