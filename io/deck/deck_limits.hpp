// The largest values a deck may give: beyond them a value can only be a mistake, and it
// would overflow a count or a step computation, or hang the set-up (the deck reference,
// io/deck/README.md, lists them with the keys they bound).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace geospar::io::limits {

inline constexpr double sample_clusters = 1e7;            // clusters of one sample, given or derived
inline constexpr double lattice_bodies = 1e7;             // discs of one [[lattice]]
inline constexpr double sheet_nodes = 1e6;                // nodes of one sheet
inline constexpr int layers = 10000;                      // deposition layers of one sample
inline constexpr std::int64_t steps = 1'000'000'000'000;  // any step count or step limit
inline constexpr double duration = 1e6;                   // s of a stage's simulated time (the pull, the shear)
inline constexpr double stiffness = 1e13;                 // Pa, a contact's kn and ks (50 × steel's modulus)
inline constexpr double sheet_stiffness = 1e12;           // N/m, a sheet's J
inline constexpr double density = 1e5;                    // kg/m³ (4 × osmium's); at least 1
inline constexpr double unit_weight = 1e6;                // N/m³; at least 1
inline constexpr double time_step = 1e-12;                // s, the smallest run.dt
inline constexpr double areal_mass = 1e4;                 // kg/m², a sheet's
inline constexpr double gravity = 1e4;                    // m/s², |g| (a geotechnical centrifuge's 1000 g)
inline constexpr double stress = 1e9;                     // Pa, a servo's target or a confining stress
inline constexpr double speed = 10.0;                     // m/s: a pulled sheet node, a wall
inline constexpr double wall_length = 1e4;                // m, the length a wall's stress is spread over
inline constexpr double strain_rate = 1e3;                // 1/s, a biaxial test's axial strain rate

// A bound, or the value it refuses, as a message prints it: "10", "1e+07", "3.5e+12".
inline std::string text(double v) {
  char out[32];
  std::snprintf(out, sizeof out, "%.4g", v);
  return out;
}

}  // namespace geospar::io::limits
