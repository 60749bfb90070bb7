// Per-body stiffness sums for the critical time step.
#include "core/integration/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace geospar::core {

double critical_time_step(const BodyStore& bodies, const DiscStore& discs, const DiscRows& rows,
                          const WallPairs& wall_pairs, const SheetPairs& sheet_pairs, const ContactTable& table,
                          std::size_t owned_bodies) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < owned_bodies; ++k) {
    double kn_sum = 0.0;
    double kr_sum = 0.0;
    double stiffest_kn = 0.0;
    double stiffest_ks = 0.0;
    double largest_radius = 0.0;
    const auto first = static_cast<std::size_t>(bodies.disc_begin[k]);
    const auto last = first + static_cast<std::size_t>(bodies.disc_count[k]);
    for (std::size_t d = first; d < last; ++d) {
      const double arm = (discs.x[d] - bodies.x[k]).norm() + discs.radius[d];
      largest_radius = std::max(largest_radius, arm);
      for (int m = 0; m < table.count(); ++m)
        if (table.has_pair(discs.material[d], m)) {
          stiffest_kn = std::max(stiffest_kn, table(discs.material[d], m).kn);
          stiffest_ks = std::max(stiffest_ks, table(discs.material[d], m).ks);
        }
      for (auto e = static_cast<std::size_t>(rows.begin[d]); e < static_cast<std::size_t>(rows.begin[d + 1]); ++e) {
        if (!rows.touching[e]) continue;
        const ContactParams& c = table(discs.material[d], discs.material[static_cast<std::size_t>(rows.partner[e])]);
        kn_sum += c.kn;
        kr_sum += c.ks * arm * arm;
      }
      for (auto w = wall_pairs.begin[d]; w < wall_pairs.begin[d + 1]; ++w) {
        if (!wall_pairs.touching[static_cast<std::size_t>(w)]) continue;
        kn_sum += wall_pairs.kn[static_cast<std::size_t>(w)];
        kr_sum += stiffest_ks * arm * arm;
      }
      for (auto e = sheet_pairs.begin[d]; e < sheet_pairs.begin[d + 1]; ++e) {
        if (!sheet_pairs.touching[static_cast<std::size_t>(e)]) continue;
        kn_sum += sheet_pairs.kn[static_cast<std::size_t>(e)];
        kr_sum += stiffest_ks * arm * arm;
      }
    }
    if (kn_sum == 0.0) {
      kn_sum = stiffest_kn;
      kr_sum = stiffest_ks * largest_radius * largest_radius;
    }
    if (kn_sum > 0.0) dt = std::min(dt, std::sqrt(bodies.mass[k] / kn_sum));
    if (kr_sum > 0.0) dt = std::min(dt, std::sqrt(bodies.inertia[k] / kr_sum));
  }
  return dt;
}

}  // namespace geospar::core
