// Reading a soil's state ([soils.<material>], soil_deck.hpp).
#include "io/deck/soil_deck.hpp"

#include <cmath>
#include <numbers>

#include "core/storage/units.hpp"
#include "io/deck/deck_limits.hpp"

namespace geospar::io {

std::optional<SoilState> read_soil_state(const DeckTable& root, const std::string& material) {
  if (!root.has("soils")) return std::nullopt;
  const DeckTable soils = root.table("soils", "the soils' states, one table per material");
  if (!soils.has(material)) return std::nullopt;
  const DeckTable t = soils.table(material, "");
  SoilState s;
  s.where = soils.where(material);
  s.porosity = t.real("porosity", {0.05, 0.95, false, false},
                      "the porosity every preparation of the soil reaches (2D, solid area over the deposit's)");
  const Range angle = Range::half_open(0.0, std::numbers::pi / 2.0);
  if (const auto friction =
          t.real_unit_opt("compaction_friction", "deg", units::degree, angle,
                          "the contact friction angle a servo compaction is first tried at (and a radius growth's)"))
    s.tan_compaction_friction = std::tan(*friction);
  s.compaction_trials = static_cast<int>(t.integer_or(
      "compaction_trials", s.compaction_trials, 1, 50,
      "the most servo compactions tried, each at a friction the last ones suggest, until one reaches the porosity"));
  if (const auto friction = t.real_unit_opt("deposition_friction", "deg", units::degree, angle,
                                            "the contact friction angle a deposit of the soil is first tried at"))
    s.tan_deposition_friction = std::tan(*friction);
  s.deposition_trials = static_cast<int>(t.integer_or(
      "deposition_trials", s.deposition_trials, 1, 50,
      "the most deposits tried, each at a friction the last ones suggest, until one reaches the porosity"));
  for (const DeckTable& f : t.array_of_tables("found_deposits")) {
    const std::string sample = f.string("sample", "the pull-out deposit: foundation, trench_backfill or backfill");
    const double radius = f.real("cluster_radius", Range::positive(), "the clusters' radius in m");
    const double layer = f.real("layer_thickness", Range::positive(), "the deposit's layer thickness in m");
    const double friction = f.real_unit("preparation_friction", "deg", units::degree, angle,
                                        "the preparation friction its search ended at");
    s.found_deposits.push_back({sample, radius, layer, std::tan(friction)});
  }
  s.unit_weight = t.real_unit_opt("unit_weight", "kN_m3", 1.0e3, Range::closed(1.0, limits::unit_weight),
                                  "the unit weight γ the solid density is set to give, in N/m³");
  s.friction_angle = t.real_unit_opt("friction_angle", "deg", units::degree, angle,
                                     "the φ the soil's calibration gave at its porosity");
  s.cohesion =
      t.real_unit_opt("cohesion", "kPa", 1.0e3, Range{}, "the c the soil's calibration gave at its porosity, in Pa");
  return s;
}

}  // namespace geospar::io
