// A run through the scalar row kernel and through the vectorised ones gives the same
// bits (pair_forces.hpp, RowKernel): a box of two-disc clusters falling under gravity,
// then bonded (local cohesion, so intact bonds take their lanes' scalar law) and pressed
// on, compared body by body after every phase.
#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "core/bodies/add_body.hpp"
#include "core/contact/disc_row_kernels.hpp"
#include "core/system/serial_domain.hpp"
#include "tests/core/system_fixture.hpp"

using namespace geospar;
using test::Vec2;

namespace {

core::SystemState cluster_box() {
  core::SystemState s;
  core::ContactParams grain_grain{1.0e6, 4.0e5, 0.6, 30.0, 5.0};
  grain_grain.cohesion_n = 4.0e4;
  grain_grain.cohesion_s = 2.0e4;
  const core::ContactParams grain_wall{1.0e6, 4.0e5, 0.3, 30.0, 0.0};
  const test::Materials m = test::add_materials(s, 2000.0, grain_grain, grain_wall);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::int64_t gid = 1;
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 8; ++ix) {
      const double r = 0.004 + 0.001 * u(rng);
      const Vec2 centre(0.012 + 0.022 * ix + 0.002 * u(rng), 0.012 + 0.02 * iy);
      const double angle = 3.0 * u(rng);
      const Vec2 half = 0.5 * r * Vec2(std::cos(angle), std::sin(angle));
      const core::DiscSpec discs[2] = {{gid, centre - 1.9 * half, r, m.grain},
                                       {gid + 1, centre + 1.9 * half, 0.9 * r, m.grain}};
      core::add_body(s.bodies, s.discs, gid, discs, s.table);
      gid += 2;
    }
  test::add_line_wall(s, 5000, Vec2(0.0, 0.0), Vec2(0.0, 1.0), m.wall);
  test::add_line_wall(s, 5001, Vec2(0.0, 0.0), Vec2(1.0, 0.0), m.wall);
  test::add_line_wall(s, 5002, Vec2(0.18, 0.0), Vec2(-1.0, 0.0), m.wall);
  s.params.skin = 0.001;
  s.params.dt = 2e-5;
  s.params.gravity = Vec2(0.0, -100.0);  // falls and packs within the run
  return s;
}

std::vector<std::uint64_t> body_bits(const core::SystemState& s) {
  std::vector<std::uint64_t> bits;
  for (std::int64_t gid = 1; gid < 160; gid += 2) {
    const std::size_t k = test::body_index(s, gid);
    for (const double value : {s.bodies.x[k].x(), s.bodies.x[k].y(), s.bodies.theta[k], s.bodies.v[k].x(),
                               s.bodies.v[k].y(), s.bodies.omega[k], s.bodies.force[k].x(), s.bodies.torque[k]})
      bits.push_back(std::bit_cast<std::uint64_t>(value));
  }
  return bits;
}

}  // namespace

TEST_CASE("the scalar and the vectorised row kernels run a box of clusters to the same bits", "[system][contact]") {
  if (!core::avx512_rows_available()) WARN("this build does not target AVX-512: that kernel is the scalar one");
  if (!core::avx2_rows_available()) WARN("this build does not target AVX2: that kernel is the scalar one");
  std::vector<core::Engine> engines;
  for (const core::RowKernel kernel : {core::RowKernel::scalar, core::RowKernel::avx2, core::RowKernel::avx512}) {
    core::SystemState s = cluster_box();
    s.params.row_kernel = kernel;
    engines.push_back(core::serial_engine(std::move(s)));
  }
  auto run = [&](int steps) {
    for (core::Engine& e : engines)
      for (int k = 0; k < steps; ++k) e.step();
    REQUIRE(body_bits(engines[0].state()) == body_bits(engines[1].state()));
    REQUIRE(body_bits(engines[0].state()) == body_bits(engines[2].state()));
  };
  run(6000);  // falling and packing
  const core::Diagnostics packed = engines[0].diagnostics();
  CHECK(packed.disc_contacts > 100);
  for (core::Engine& e : engines) e.activate_cohesion();
  REQUIRE(engines[0].state().bonds_created > 50);
  REQUIRE(engines[0].state().bonds_created == engines[1].state().bonds_created);
  REQUIRE(engines[0].state().bonds_created == engines[2].state().bonds_created);
  run(4000);  // bonded, under gravity: some bonds hold, some break
  const core::Diagnostics bonded = engines[0].diagnostics();
  CHECK(bonded.bonds_intact > 20);
  CHECK(bonded.bonds_intact == engines[1].diagnostics().bonds_intact);
  CHECK(bonded.bonds_intact == engines[2].diagnostics().bonds_intact);
}
