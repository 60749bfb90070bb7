// Engine::restore returns the engine to a state it held between two steps: the steps
// made after it are those made after that state the first time, bit for bit, on any
// number of ranks (a deposit's friction search deposits again from the same start).
// Reference: the engine's own first pass over the same steps.
#include <catch2/catch.hpp>

#include "tests/parallel/domain/servo_box_engine.hpp"
#include "tests/parallel/domain/state_digest.hpp"

using namespace geospar;

using test::digest;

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
