// Engine::restore returns the engine to a state it held between two steps: the steps
// made after it are those made after that state the first time, bit for bit, on any
// number of ranks (a deposit's friction search deposits again from the same start).
// Reference: the engine's own first pass over the same steps.
#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>

#include "tests/parallel/domain/servo_box_engine.hpp"

using namespace geospar;

namespace {

// An order-independent digest of every disc's position and every body's velocity over
// the ranks: Σ mix(gid, bits) mod 2⁶⁴ (a change of one bit anywhere changes it).
std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
  h ^= h >> 31;
  return h * 0xBF58476D1CE4E5B9ull;
}

std::uint64_t digest(const core::SystemState& s) {
  std::uint64_t local = 0;
  for (std::size_t d = 0; d < s.owned_discs(); ++d) {
    const auto gid = static_cast<std::uint64_t>(s.discs.gid[d]);
    local += mix(gid, std::bit_cast<std::uint64_t>(s.discs.x[d].x()));
    local += mix(gid + 1, std::bit_cast<std::uint64_t>(s.discs.x[d].y()));
  }
  for (std::size_t k = 0; k < s.owned_bodies; ++k)
    local += mix(static_cast<std::uint64_t>(s.bodies.gid[k]), std::bit_cast<std::uint64_t>(s.bodies.v[k].x()));
  std::uint64_t global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  return global;
}

}  // namespace

TEST_CASE("steps after a restore repeat the steps after the state restored", "[parallel][engine]") {
  core::Engine engine = test::servo_box_engine();  // the top wall closing on the packing: discs move, contacts slide
  for (int k = 0; k < 3000; ++k) engine.step();
  const core::SystemState saved = engine.state();
  const std::int64_t builds_before = engine.state().list_builds();
  for (int k = 0; k < 2000; ++k) engine.step();
  REQUIRE(engine.state().list_builds() > builds_before);  // the lists were rebuilt in between
  const std::uint64_t first = digest(engine.state());
  const double first_wall = engine.state().walls.back().a.y();
  const core::Diagnostics first_diagnostics = engine.diagnostics();
  REQUIRE(first_diagnostics.disc_contacts > 30);  // the wall has reached the packing
  REQUIRE(first_diagnostics.kinetic_energy > 0.0);

  engine.restore(saved);
  CHECK(engine.step_index() == saved.step_index());
  CHECK(digest(engine.state()) == digest(saved));
  for (int k = 0; k < 2000; ++k) engine.step();
  CHECK(digest(engine.state()) == first);
  CHECK(engine.state().walls.back().a.y() == first_wall);
  const core::Diagnostics again = engine.diagnostics();
  CHECK(again.kinetic_energy == first_diagnostics.kinetic_energy);
  CHECK(again.disc_contacts == first_diagnostics.disc_contacts);
}
