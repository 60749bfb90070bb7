// A wall a driver switches to servo after the decomposition is prepared (a biaxial
// consolidation, the pull-out's surcharge plate) steers on each step's global resultant:
// it brings the packing to its target stress within 1 % on any number of ranks. (It once
// read the resultant of the last diagnostics instead, and crushed the packing.)
#include <catch2/catch.hpp>

#include "tests/parallel/domain/servo_box_engine.hpp"

using namespace geospar;

TEST_CASE("a wall switched to servo after prepare() holds its target stress", "[parallel][walls]") {
  core::Engine engine = test::servo_box_engine();
  for (int k = 0; k < 30000; ++k) engine.step();
  const core::Diagnostics d = engine.diagnostics();
  CHECK(d.wall_contacts > 10);
  CHECK(engine.state().walls.back().normal_stress() == Approx(50.0e3).epsilon(0.01));
  CHECK(engine.state().walls.front().normal_stress() == Approx(50.0e3).epsilon(0.01));  // carried through the packing
}
