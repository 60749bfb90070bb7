// The Verlet skin against the grains' sizes and bonds (skin_check.hpp).
#include "io/deck/skin_check.hpp"

#include <algorithm>

#include "io/deck/deck_limits.hpp"

namespace geospar::io {

void check_skin(const RunSpec& spec, const std::vector<SampleSpec>& samples) {
  const core::ContactTable& table = spec.table;
  const double skin = spec.params.skin;
  std::vector<double> largest_diameter(static_cast<std::size_t>(table.count()), 0.0);  // per material, m
  double reach = 0.0;  // of the largest grain: a sample's body, a lattice's disc
  for (const SampleSpec& sample : samples) {
    reach = std::max(reach, sample.largest_reach);
    double& d = largest_diameter[static_cast<std::size_t>(sample.fill.material)];
    d = std::max(d, 2.0 * sample.largest_radius);
  }
  for (const core::LatticeFill& f : spec.lattices) {
    reach = std::max(reach, f.radius_max);
    double& d = largest_diameter[static_cast<std::size_t>(f.material)];
    d = std::max(d, 2.0 * f.radius_max);
  }
  if (reach > 0.0 && skin > 4.0 * reach)
    throw DeckError(spec.skin_where + ": the skin " + limits::text(skin) +
                    " m is wider than twice the largest grain's diameter, " + limits::text(4.0 * reach) + " m");
  for (int a = 0; a < table.count(); ++a)
    for (int b = a; b < table.count(); ++b) {
      const double d =
          std::min(largest_diameter[static_cast<std::size_t>(a)], largest_diameter[static_cast<std::size_t>(b)]);
      if (!table.has_pair(a, b) || d == 0.0) continue;
      const core::ContactParams& c = table(a, b);
      const double gap = c.cohesion_n * d / c.kn;
      if (gap >= 0.5 * skin)
        throw DeckError(
            spec.skin_where + ": a bond of " + table.name(a) + "–" + table.name(b) + " grains can stretch to " +
            limits::text(gap) + " m before it breaks (Rn/kn = Cn·d/kn), not below half the skin " + limits::text(skin) +
            " m: raise physics.skin above " + limits::text(2.0 * gap) + " m or lower the pair's cohesion_normal");
    }
}

}  // namespace geospar::io
