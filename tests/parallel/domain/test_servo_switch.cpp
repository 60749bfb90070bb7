// A wall a driver switches to servo after the decomposition is prepared (a biaxial
// consolidation, the pull-out's surcharge plate) steers on each step's global resultant:
// it brings the packing to its target stress within 1 % on any number of ranks. (It once
// read the resultant of the last diagnostics instead, and crushed the packing.)
#include <catch2/catch.hpp>

#include "parallel/domain/mpi_domain.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

TEST_CASE("a wall switched to servo after prepare() holds its target stress", "[parallel][walls]") {
  core::SystemState s;
  test::add_servo_box(s);  // the top wall 1 cm above the packing, fixed
  parallel::DecompositionParams decomposition;
  decomposition.cover_upper = Vec2(0.2, 0.27);
  decomposition.cover_lower = Vec2(0.0, 0.0);
  core::Engine engine = parallel::mpi_engine(MPI_COMM_WORLD, std::move(s), decomposition);
  engine.prepare();
  engine.set_time_step(0.3 * engine.critical_time_step());

  engine.edit_walls([](core::WallStore& walls) {
    core::Wall& top = walls.back();  // fixed until now
    top.motion = core::WallMotion::servo;
    top.servo.target_stress = 50.0e3;
    top.servo.gain = 0.3;
    top.servo.max_speed = 0.5;
  });
  for (int k = 0; k < 30000; ++k) engine.step();
  const core::Diagnostics d = engine.diagnostics();
  CHECK(d.wall_contacts > 10);
  CHECK(engine.state().walls.back().normal_stress() == Approx(50.0e3).epsilon(0.01));
  CHECK(engine.state().walls.front().normal_stress() == Approx(50.0e3).epsilon(0.01));  // carried through the packing
}
