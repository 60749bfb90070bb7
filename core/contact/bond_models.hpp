// The breakage criteria of local cohesion (DESIGN §2.3), chosen by keyword:
//   "strength"      (default; PFC contact bonds) the bond breaks when −Fn > Rn or |Ft| > Rs;
//                   while intact there is no Coulomb slip.
//   "mohr-coulomb"  intact while −Fn ≤ Rn and |Ft| ≤ Rs + max(Fn, 0)·tan μ.
// A broken bond leaves a purely frictional contact (no tension).
#pragma once

#include <span>
#include <string_view>

#include "core/contact/contact_params.hpp"

namespace geospar::core {

struct BondModel {
  std::string_view keyword;
  BondCriterion holds;
};

std::span<const BondModel> bond_models();
// The criterion of a keyword, or nullptr when unknown; the keyword of a criterion.
BondCriterion find_bond_model(std::string_view keyword);
std::string_view bond_model_name(BondCriterion criterion);

}  // namespace geospar::core
