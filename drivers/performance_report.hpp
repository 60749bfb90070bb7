// The speed of a stretch of steps, as every run and benchmark reports it: particle-steps
// per second with the state they were measured on (contacts per disc, kinetic energy per
// disc), the memory per disc, and where the steps spent their time.
#pragma once

#include <cstdint>
#include <string>

#include "core/system/engine.hpp"

namespace geospar::drivers {

struct Performance {
  std::int64_t discs = 0;  // over every rank
  std::int64_t steps = 0;
  double wall_s = 0.0;
  double particle_steps_per_s = 0.0;  // discs · steps / wall_s
  double contacts_per_disc = 0.0;     // at the end of the stretch
  double kinetic_energy_per_disc = 0.0;
  double bytes_per_disc = 0.0;  // peak resident memory of the ranks, summed, over the discs
  core::StepProfile profile;    // the phases, summed over the ranks (seconds of rank time)
  double output_s = 0.0;        // rows and snapshots, summed over the ranks
  int ranks = 1;
  int threads = 1;
};

// Collective. The engine's profile() over the stretch (Engine::reset_profile at its
// start), its wall time and this rank's time in output.
Performance measure_performance(core::Engine& engine, double wall_s, double output_s);

// Rank 0: two lines, "<label>: particle_steps_per_s=… contacts_per_disc=… …" and the
// split of the rank time over contacts, bodies, messages, rebuild and output.
void print_performance(const std::string& label, const Performance& p);

}  // namespace geospar::drivers
