// A state saved between two steps (core/system/state_archive.hpp) and resumed
// (Engine::resume) steps on as the saved engine did, bit for bit: on the same ranks,
// and on one rank from the pieces of all of them. Reference: the saved engine's own
// steps after the save.
#include <catch2/catch.hpp>

#include <mpi.h>

#include <vector>

#include "tests/parallel/domain/servo_box_engine.hpp"
#include "tests/parallel/domain/state_digest.hpp"

using namespace geospar;

namespace {

// Every rank's piece, gathered on every rank.
std::vector<std::vector<char>> all_pieces(const core::SystemState& s) {
  core::ByteWriter piece;
  core::write_owned_state(piece, s);
  const std::vector<char>& mine = piece.bytes();
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const int size = static_cast<int>(mine.size());
  std::vector<int> sizes(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks), 0);
  MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (std::size_t r = 1; r < sizes.size(); ++r) offsets[r] = offsets[r - 1] + sizes[r - 1];
  std::vector<char> joined(static_cast<std::size_t>(offsets.back() + sizes.back()));
  MPI_Allgatherv(mine.data(), size, MPI_CHAR, joined.data(), sizes.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD);
  std::vector<std::vector<char>> pieces;
  for (std::size_t r = 0; r < sizes.size(); ++r)
    pieces.emplace_back(joined.begin() + offsets[r], joined.begin() + offsets[r] + sizes[r]);
  return pieces;
}

core::Engine resumed_engine(const std::vector<char>& shared_bytes, const std::vector<std::vector<char>>& piece_bytes,
                            MPI_Comm comm) {
  core::ByteReader shared(shared_bytes, "shared state");
  std::vector<core::ByteReader> pieces;
  for (const std::vector<char>& p : piece_bytes) pieces.emplace_back(p, "state piece");
  core::ResumedState resumed = core::read_state(shared, pieces);
  parallel::DecompositionParams decomposition;
  decomposition.cover_upper = core::Vec2(0.2, 0.27);
  decomposition.cover_lower = core::Vec2(0.0, 0.0);
  core::Engine engine = parallel::mpi_engine(comm, std::move(resumed.setup), decomposition);
  engine.resume(std::move(resumed.contacts));
  return engine;
}

}  // namespace

TEST_CASE("a resumed state steps on as the saved one, on these ranks and on one", "[parallel][engine]") {
  core::Engine engine = test::servo_box_engine();  // the top wall closing on the packing: discs move, contacts slide
  for (int k = 0; k < 3000; ++k) engine.step();
  core::ByteWriter shared;
  core::write_shared_state(shared, engine.state());
  const std::vector<std::vector<char>> pieces = all_pieces(engine.state());
  const std::uint64_t saved = test::digest(engine.state());
  const std::int64_t builds_before = engine.state().list_builds();
  for (int k = 0; k < 2000; ++k) engine.step();
  REQUIRE(engine.state().list_builds() > builds_before);  // the lists were rebuilt in between
  const std::uint64_t first = test::digest(engine.state());
  const double first_wall = engine.state().walls.back().a.y();
  const core::Diagnostics first_diagnostics = engine.diagnostics();
  REQUIRE(first_diagnostics.disc_contacts > 30);  // the wall has reached the packing
  REQUIRE(first_diagnostics.kinetic_energy > 0.0);

  SECTION("on the same ranks") {
    core::Engine resumed = resumed_engine(shared.bytes(), pieces, MPI_COMM_WORLD);
    CHECK(resumed.step_index() == 3000);
    CHECK(test::digest(resumed.state()) == saved);
    for (int k = 0; k < 2000; ++k) resumed.step();
    CHECK(test::digest(resumed.state()) == first);
    CHECK(resumed.state().walls.back().a.y() == first_wall);
    const core::Diagnostics again = resumed.diagnostics();
    CHECK(again.kinetic_energy == first_diagnostics.kinetic_energy);
    CHECK(again.elastic_energy == first_diagnostics.elastic_energy);
    CHECK(again.disc_contacts == first_diagnostics.disc_contacts);
  }
  SECTION("on one rank, each rank alone") {
    core::Engine resumed = resumed_engine(shared.bytes(), pieces, MPI_COMM_SELF);
    for (int k = 0; k < 2000; ++k) resumed.step();
    CHECK(test::digest(resumed.state(), MPI_COMM_SELF) == first);
    CHECK(resumed.diagnostics().kinetic_energy == first_diagnostics.kinetic_energy);
  }
}

TEST_CASE("a damaged or foreign state stream is refused, not read past its end", "[parallel][engine]") {
  core::Engine engine = test::servo_box_engine();
  core::ByteWriter shared;
  core::write_shared_state(shared, engine.state());
  std::vector<std::vector<char>> pieces = all_pieces(engine.state());
  std::vector<char> cut = pieces.front();
  cut.resize(cut.size() / 2);
  std::vector<char> longer = pieces.front();
  longer.push_back('x');
  for (const std::vector<char>& bad : {cut, longer}) {
    std::vector<std::vector<char>> damaged = pieces;
    damaged.front() = bad;
    CHECK_THROWS_AS(resumed_engine(shared.bytes(), damaged, MPI_COMM_WORLD), core::ArchiveError);
  }
  REQUIRE(shared.bytes().size() > 3);
  const std::vector<char> shared_cut(shared.bytes().begin(), shared.bytes().end() - 3);
  CHECK_THROWS_AS(resumed_engine(shared_cut, pieces, MPI_COMM_WORLD), core::ArchiveError);
}
