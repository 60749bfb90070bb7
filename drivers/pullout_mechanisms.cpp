// The pull-out's mechanisms at T_peak: read, combined, reported (pullout_mechanisms.hpp).
#include "drivers/pullout_mechanisms.hpp"

#include <cstdio>
#include <stdexcept>

#include "core/anchorage/trench_geometry.hpp"
#include "io/output/exact_number.hpp"

namespace geospar::drivers {

core::MechanismSites mechanism_sites(const io::PulloutSpec& spec, const core::SystemState& state) {
  core::MechanismSites sites;
  sites.path = core::sheet_path(spec.geometry, spec.sheet_offset);
  sites.chain = 0;  // the deck's one sheet
  sites.cover_base = spec.geometry.surface();
  for (std::size_t w = 0; w < state.walls.size(); ++w)
    if (state.walls[w].name == "front") {
      sites.front_wall = w;
      return sites;
    }
  throw std::logic_error("pull-out: no front wall");
}

core::Mechanisms row_mechanisms(const core::Engine& engine, const core::MechanismSites& sites) {
  const core::SystemState& s = engine.state();
  const double lip = engine.global_max(core::lip_node_gid(s.sheets, sites));
  core::MechanismSums sums = core::mechanism_sums(s.sheets, s.sheet_pairs(), s.discs, s.wall_pairs(), sites, lip);
  engine.global_sum(sums.exact);
  engine.global_max(sums.lip);
  return core::combined_mechanisms(sums);
}

std::vector<std::pair<std::string, std::string>> mechanism_attributes(const core::Mechanisms& m,
                                                                      const core::MechanismReadouts& r, double t_peak) {
  const auto n = [](double v) { return io::exact_number(v); };
  const std::string p = "pullout.mechanisms.";
  return {{p + "read_as", "means over the T_peak window"},
          {p + "upper_face_resistance_N_per_m", n(m.upper_resistance)},
          {p + "lower_face_resistance_N_per_m", n(m.lower_resistance)},
          {p + "face_estimate_N_per_m", n(r.face_estimate)},
          {p + "upper_face_normal_N_per_m", n(m.upper_normal)},
          {p + "lower_face_normal_N_per_m", n(m.lower_normal)},
          {p + "lip_tension_runout_N_per_m", n(m.lip_tension_runout)},
          {p + "lip_tension_trench_N_per_m", n(m.lip_tension_trench)},
          {p + "lip_ratio", n(r.lip_ratio)},
          {p + "lip_gain_estimate", n(r.lip_gain_estimate)},
          {p + "near_leg_normal_N_per_m", n(m.near_leg_normal)},
          {p + "near_leg_resistance_N_per_m", n(m.near_leg_resistance)},
          {p + "far_leg_normal_N_per_m", n(m.far_leg_normal)},
          {p + "far_leg_resistance_N_per_m", n(m.far_leg_resistance)},
          {p + "near_leg_K", n(r.leg_pressure[0])},
          {p + "far_leg_K", n(r.leg_pressure[1])},
          {p + "assumed_leg_K", n(r.assumed_leg_pressure)},
          {p + "mobilised_friction", n(r.mobilised_friction)},
          {p + "front_wall_on_cover_N_per_m", n(m.front_wall_on_cover)},
          {p + "components_sum_N_per_m", n(r.components_sum)},
          {p + "components_sum_over_T_peak", n(r.components_sum / t_peak)},
          {p + "restated_N_per_m", n(r.restated.total)},
          {p + "restated_runout_N_per_m", n(r.restated.runout)},
          {p + "restated_legs_N_per_m", n(r.restated.legs)},
          {p + "restated_with_bend_gain_N_per_m", n(r.restated.with_bend_gain)}};
}

void print_mechanisms(const core::Mechanisms& m, const core::MechanismReadouts& r, double t_peak,
                      const core::AnchorageGeometry& g) {
  std::printf(
      "geospar pullout: at T_peak (means over its window) the run-out's faces resist %.4f (upper) and %.4f (lower) "
      "kN/m against (gamma*H + q)*L*tan(delta) = %.4f each",
      m.upper_resistance * 1e-3, m.lower_resistance * 1e-3, r.face_estimate * 1e-3);
  if (g.has_trench())
    std::printf(
        "; the lip's tension ratio %.4f against e^(theta*tan(delta)) = %.4f; the legs' normal force %.4f and %.4f "
        "kN/m, K = %.4f and %.4f against %.4f",
        r.lip_ratio, r.lip_gain_estimate, m.near_leg_normal * 1e-3, m.far_leg_normal * 1e-3, r.leg_pressure[0],
        r.leg_pressure[1], r.assumed_leg_pressure);
  std::printf("; the front wall holds the cover with %.4f kN/m; mobilised friction %.4f\n",
              m.front_wall_on_cover * 1e-3, r.mobilised_friction);
  std::printf(
      "geospar pullout: components_sum_kN_per_m=%.4f components_sum_over_T_peak=%.4f restated_kN_per_m=%.4f "
      "restated_with_bend_gain_kN_per_m=%.4f (the estimate with the measured K and mobilised friction)\n",
      r.components_sum * 1e-3, r.components_sum / t_peak, r.restated.total * 1e-3, r.restated.with_bend_gain * 1e-3);
}

}  // namespace geospar::drivers
