// The servo tests' packing (tests/core/system_fixture.hpp, add_servo_box) as an engine
// decomposed over MPI_COMM_WORLD, prepared, at 0.3 of the critical time step, its top
// wall switched to a servo of 50 kPa after prepare() (gain 0.3, at most 0.5 m/s).
// `also` edits the state before it is decomposed.
#pragma once

#include <functional>

#include "parallel/domain/mpi_domain.hpp"
#include "tests/core/system_fixture.hpp"

namespace geospar::test {

inline core::Engine servo_box_engine(const std::function<void(core::SystemState&)>& also = {}) {
  core::SystemState s;
  add_servo_box(s);  // the top wall 1 cm above the packing, fixed
  if (also) also(s);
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
  return engine;
}

}  // namespace geospar::test
