// The scalar row kernel: one entry at a time, the law of disc_pair_contact.
#include <cstdint>

#include "core/contact/disc_row_kernels.hpp"
#include "core/contact/pair_forces.hpp"

namespace geospar::core {

void disc_row_scalar(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i) {
  const DiscKinematics self{discs.x[i], discs.v[i], discs.omega[i], discs.radius[i]};
  const std::int32_t material = discs.material[i];
  double fx = 0.0, fy = 0.0, t = 0.0;
  for (auto e = static_cast<std::size_t>(rows.begin[i]); e < static_cast<std::size_t>(rows.begin[i + 1]); ++e) {
    const auto j = static_cast<std::size_t>(rows.partner[e]);
    // Evaluated with the partner as a: the force on b is the force on this disc.
    const DiscPairContact c =
        disc_pair_contact(table(discs.material[j], material), rows.dashpots[e], dt,
                          {discs.x[j], discs.v[j], discs.omega[j], discs.radius[j]}, self, rows.history[e]);
    rows.touching[e] = c.touching;
    fx += c.force.x();
    fy += c.force.y();
    t += c.torque_b;
  }
  rows.force[i] = Vec2(fx, fy);
  rows.torque[i] = t;
}

}  // namespace geospar::core
