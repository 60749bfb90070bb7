// Building and validating the per-material-pair contact table.
#include "core/contact/contact_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace geospar::core {

int ContactTable::add_material(const std::string& name, double density) {
  if (find(name) >= 0) throw std::invalid_argument("material '" + name + "' is defined twice");
  if (!(density >= 0.0)) {
    std::ostringstream msg;
    msg << "density " << density << " kg/m³ of material '" << name << "' must be ≥ 0";
    throw std::invalid_argument(msg.str());
  }
  const int old_count = count();
  names_.push_back(name);
  density_.push_back(density);
  grow(old_count);
  return old_count;
}

void ContactTable::set_density(int m, double density) {
  if (!(density > 0.0) || density_[static_cast<std::size_t>(m)] == 0.0)
    throw std::invalid_argument("material '" + name(m) +
                                "': only a disc material gets a new density, and it must be > 0");
  density_[static_cast<std::size_t>(m)] = density;
}

int ContactTable::find(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

void ContactTable::grow(int old_count) {
  const int n = count();
  std::vector<ContactParams> params(static_cast<std::size_t>(n * n));
  std::vector<char> set(static_cast<std::size_t>(n * n), 0);
  for (int a = 0; a < old_count; ++a)
    for (int b = 0; b < old_count; ++b) {
      params[static_cast<std::size_t>(a * n + b)] = params_[static_cast<std::size_t>(a * old_count + b)];
      set[static_cast<std::size_t>(a * n + b)] = set_[static_cast<std::size_t>(a * old_count + b)];
    }
  params_ = std::move(params);
  set_ = std::move(set);
}

void ContactTable::set_pair(int a, int b, const ContactParams& p) {
  const std::string pair = "pair " + name(a) + "–" + name(b);
  auto fail = [&](const std::string& what, double value, const std::string& range) {
    std::ostringstream msg;
    msg << what << " " << value << " is outside " << range << " for " << pair;
    throw std::invalid_argument(msg.str());
  };
  if (!(p.kn > 0.0)) fail("normal stiffness kn", p.kn, "(0, ∞) Pa");
  if (!(p.ks >= 0.0)) fail("tangential stiffness ks", p.ks, "[0, ∞) Pa");
  const double friction_deg = std::atan(p.tan_friction) * 180.0 / std::numbers::pi;
  if (!(p.tan_friction >= 0.0) || !std::isfinite(p.tan_friction)) fail("friction angle", friction_deg, "[0°, 90°)");
  if (!(p.gamma_n >= 0.0)) fail("normal damping", p.gamma_n, "[0, ∞) 1/s");
  if (!(p.gamma_t >= 0.0)) fail("tangential damping", p.gamma_t, "[0, ∞) 1/s");
  if (!(p.damping_ratio_n >= 0.0 && p.damping_ratio_n < 1.0)) fail("normal damping ratio", p.damping_ratio_n, "[0, 1)");
  if (p.damping_ratio_n > 0.0 && p.gamma_n > 0.0)
    throw std::invalid_argument("a normal damping rate and a normal damping ratio are both given for " + pair +
                                ": give one");
  const int n = count();
  params_[static_cast<std::size_t>(a * n + b)] = p;
  params_[static_cast<std::size_t>(b * n + a)] = p;
  set_[static_cast<std::size_t>(a * n + b)] = 1;
  set_[static_cast<std::size_t>(b * n + a)] = 1;
}

void ContactTable::check_complete() const {
  for (int a = 0; a < count(); ++a)
    for (int b = a; b < count(); ++b) {
      // Two wall materials never touch: only pairs with at least one disc material are needed.
      if (density(a) == 0.0 && density(b) == 0.0) continue;
      if (!has_pair(a, b))
        throw std::invalid_argument("no contact parameters for pair " + name(a) + "–" + name(b) +
                                    " (every pair of materials that can touch needs an entry)");
    }
}

double ContactTable::max_kn() const {
  double k = 0.0;
  for (std::size_t i = 0; i < params_.size(); ++i)
    if (set_[i]) k = std::max(k, params_[i].kn);
  return k;
}

}  // namespace geospar::core
