// Symmetric table of contact parameters per pair of materials, built once from
// the deck and validated once. Walls are materials too (their own rows).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/contact/contact_params.hpp"

namespace geospar::core {

class ContactTable {
 public:
  // Adds a material and returns its row. Density in kg/m³ (discs only; 0 for walls).
  int add_material(const std::string& name, double density);
  int find(const std::string& name) const;  // -1 when unknown

  // Sets the parameters of the pair (a, b) and (b, a). Throws std::invalid_argument
  // with a sentence naming the pair and the offending value.
  void set_pair(int a, int b, const ContactParams& params);

  // Throws std::invalid_argument naming the first pair of materials with no entry
  // (there is no hidden mixing rule).
  void check_complete() const;

  const ContactParams& operator()(int a, int b) const { return params_[static_cast<std::size_t>(a * count() + b)]; }
  bool has_pair(int a, int b) const { return set_[static_cast<std::size_t>(a * count() + b)] != 0; }
  int count() const { return static_cast<int>(names_.size()); }
  const std::string& name(int m) const { return names_[static_cast<std::size_t>(m)]; }
  double density(int m) const { return density_[static_cast<std::size_t>(m)]; }
  void set_density(int m, double density);  // a disc material's new solid density (> 0), kg/m³
  double max_kn() const;                    // largest normal stiffness of any pair, Pa

 private:
  void grow(int old_count);
  std::vector<std::string> names_;
  std::vector<double> density_;
  std::vector<ContactParams> params_;  // count × count
  std::vector<char> set_;              // count × count: 1 where given
};

}  // namespace geospar::core
