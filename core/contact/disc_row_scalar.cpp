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

void finish_row_block(const DiscStore& discs, const ContactParams& p, double dt, DiscRows& rows, std::size_t i,
                      const RowBlock& block, Vec2& force, double& torque) {
  if (block.bonded) {
    const DiscKinematics self{discs.x[i], discs.v[i], discs.omega[i], discs.radius[i]};
    for (std::size_t l = 0; l < block.n; ++l) {
      if (!(block.bonded >> l & 1u)) continue;
      const std::size_t e = block.e0 + l;
      const auto j = static_cast<std::size_t>(rows.partner[e]);
      const DiscPairContact c = disc_pair_contact(
          p, rows.dashpots[e], dt, {discs.x[j], discs.v[j], discs.omega[j], discs.radius[j]}, self, rows.history[e]);
      rows.touching[e] = c.touching;
      block.fx[l] = c.force.x();
      block.fy[l] = c.force.y();
      block.t[l] = c.torque_b;
    }
  }
  // Summed in locals: `force` and `torque` may alias the lane arrays for all the compiler
  // knows, and through memory each addition would wait on the last one's store.
  double fx = force.x(), fy = force.y(), t = torque;
  for (std::size_t l = 0; l < block.n; ++l) {
    fx += block.fx[l];
    fy += block.fy[l];
    t += block.t[l];
  }
  force = Vec2(fx, fy);
  torque = t;
}

}  // namespace geospar::core
