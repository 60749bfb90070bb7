// The step allocates nothing between list rebuilds: once the lists have been built,
// a step reuses every buffer (DESIGN §4). Counted by replacing the global operator new
// of this test executable; counting is switched on only around the steps.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>

#include <catch2/catch.hpp>

#include "tests/core/system_fixture.hpp"

// The replacement pair is matched (malloc and free); GCC's -Wmismatched-new-delete
// sees the inlined free() behind operator delete and warns anyway.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// Every replaceable non-aligned form, so that no allocation of the executable pairs
// this malloc with another library's delete (address sanitizer checks the pairing).
namespace {
void* counted_malloc(std::size_t size) noexcept {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* counted_malloc_or_throw(std::size_t size) {
  if (void* p = counted_malloc(size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_malloc_or_throw(size); }
void* operator new[](std::size_t size) { return counted_malloc_or_throw(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

using namespace geospar;
using test::Vec2;

TEST_CASE("steps between list rebuilds allocate nothing", "[system]") {
  // The servo box (four walls, servo-driven top) with its discs in motion: contacts,
  // wall contacts and the servo's exact sums every step, and list rebuilds now and then.
  core::SystemState s;
  test::add_servo_box(s);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t k = 0; k < s.bodies.size(); ++k) s.bodies.v[k] = Vec2(u(rng), u(rng));
  s.walls.back().motion = core::WallMotion::servo;
  s.walls.back().servo.target_stress = 1.0e4;
  s.walls.back().servo.max_speed = 0.05;
  s.params.dt = 1.0e-5;
  core::Engine e = core::serial_engine(std::move(s));
  for (int k = 0; k < 2000; ++k) e.step();  // the lists reach their working sizes

  // The counter itself: one new, one count.
  allocations = 0;
  counting = true;
  const int* probe = new int(1);
  counting = false;
  delete probe;
  REQUIRE(allocations == 1);

  long quiet_steps = 0;
  long allocations_in_quiet_steps = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto builds = e.profile().list_builds;
    allocations = 0;
    counting = true;
    e.step();
    counting = false;
    if (e.profile().list_builds != builds) continue;  // a rebuild may grow a list
    ++quiet_steps;
    allocations_in_quiet_steps += allocations;
  }
  std::printf("steps between rebuilds: %ld of 3000, %ld allocations in them\n", quiet_steps,
              allocations_in_quiet_steps);
  REQUIRE(quiet_steps > 1000);
  CHECK(allocations_in_quiet_steps == 0);
}
