// The table of bond breakage criteria.
#include "core/contact/bond_models.hpp"

#include <array>

namespace geospar::core {

namespace {

bool bond_holds_mohr_coulomb(double fn, double ft, double rn, double rs, double tan_friction) {
  return -fn <= rn && ft <= rs + (fn > 0.0 ? fn : 0.0) * tan_friction;
}

constexpr std::array<BondModel, 2> models = {
    {{"strength", bond_holds_strength}, {"mohr-coulomb", bond_holds_mohr_coulomb}}};

}  // namespace

bool bond_holds_strength(double fn, double ft, double rn, double rs, double /*tan_friction*/) {
  return -fn <= rn && ft <= rs;
}

std::span<const BondModel> bond_models() { return models; }

BondCriterion find_bond_model(std::string_view keyword) {
  for (const BondModel& m : models)
    if (m.keyword == keyword) return m.holds;
  return nullptr;
}

std::string_view bond_model_name(BondCriterion criterion) {
  for (const BondModel& m : models)
    if (m.holds == criterion) return m.keyword;
  return "unknown";
}

}  // namespace geospar::core
