// Measuring and printing the speed of a stretch of steps.
#include "drivers/performance_report.hpp"

#include <sys/resource.h>

#include <cstdio>

#include "drivers/run_support.hpp"

namespace geospar::drivers {

namespace {

double peak_resident_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return 1024.0 * static_cast<double>(usage.ru_maxrss);  // Linux: kilobytes
}

double rank_sum(core::Engine& engine, double local) {
  core::ExactSum sum;
  sum.add(local);
  return engine.global_sum(sum);
}

}  // namespace

Performance measure_performance(core::Engine& engine, double wall_s, double output_s) {
  Performance p;
  const core::Diagnostics d = engine.diagnostics();
  const core::StepProfile& local = engine.profile();
  p.discs = d.discs;
  p.steps = local.steps;
  p.wall_s = wall_s;
  p.ranks = engine.domain().ranks();
  p.threads = thread_count();
  const double discs = static_cast<double>(d.discs > 0 ? d.discs : 1);
  p.particle_steps_per_s = wall_s > 0.0 ? discs * static_cast<double>(p.steps) / wall_s : 0.0;
  p.contacts_per_disc = d.contacts_per_disc;
  p.kinetic_energy_per_disc = d.kinetic_energy / discs;
  p.bytes_per_disc = rank_sum(engine, peak_resident_bytes()) / discs;
  p.profile.rebuild_s = rank_sum(engine, local.rebuild_s);
  p.profile.contacts_s = rank_sum(engine, local.contacts_s);
  p.profile.bodies_s = rank_sum(engine, local.bodies_s);
  p.profile.messages_s = rank_sum(engine, local.messages_s);
  p.profile.steps = local.steps;
  p.profile.list_builds = local.list_builds;
  p.output_s = rank_sum(engine, output_s);
  return p;
}

void print_performance(const std::string& label, const Performance& p) {
  std::printf(
      "%s: particle_steps_per_s=%.4g contacts_per_disc=%.3f kinetic_energy_per_disc=%.4g bytes_per_disc=%.0f "
      "discs=%lld steps=%lld wall_s=%.4g ranks=%d threads=%d list_builds=%lld\n",
      label.c_str(), p.particle_steps_per_s, p.contacts_per_disc, p.kinetic_energy_per_disc, p.bytes_per_disc,
      static_cast<long long>(p.discs), static_cast<long long>(p.steps), p.wall_s, p.ranks, p.threads,
      static_cast<long long>(p.profile.list_builds));
  const double total = p.profile.total_s() + p.output_s;
  const auto share = [&](double s) { return total > 0.0 ? 100.0 * s / total : 0.0; };
  std::printf("%s: time split contacts=%.1f%% bodies=%.1f%% messages=%.1f%% rebuild=%.1f%% output=%.1f%%\n",
              label.c_str(), share(p.profile.contacts_s), share(p.profile.bodies_s), share(p.profile.messages_s),
              share(p.profile.rebuild_s), share(p.output_s));
}

}  // namespace geospar::drivers
