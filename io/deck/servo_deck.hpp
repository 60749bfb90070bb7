// The keys of a servo wall's stress control (DESIGN §2.5), read alike wherever a deck
// makes one: [walls.servo] (stress key "target_stress"), the pull-out's [surcharge]
// ("stress") and the biaxial test's [biaxial] (gains and speed only, prefixed "servo_"):
//   <stress>, <stress>_kPa   the target normal stress, Pa or kPa (required)
//   gain                     proportional gain, (0, 1]
//   integral_gain            integral gain, [0, 0.1] (adds integral_gain·Σ errors)
//   max_speed                the largest wall speed, m/s
#pragma once

#include <optional>
#include <string>

#include "core/walls/wall_store.hpp"
#include "io/deck/deck_reader.hpp"

namespace geospar::io {

// The defaults of one kind of servo wall; max_speed without a default is required.
struct ServoDefaults {
  double gain = 0.5;
  double integral_gain = 0.0;
  std::optional<double> max_speed;
};

// Reads a servo's gains and speed cap from `t`, the keys named <prefix>gain,
// <prefix>integral_gain and <prefix>max_speed (the biaxial test's [biaxial] table:
// "servo_"); target_stress is left 0. `wall` names the wall in the keys' descriptions.
core::ServoParams read_servo_control(const DeckTable& t, const std::string& prefix, const ServoDefaults& defaults,
                                     const std::string& wall);

// Reads the servo keys of `t`; `wall` names the wall in the keys' descriptions (error
// messages). Throws DeckError for a missing or out-of-range value.
core::ServoParams read_servo(const DeckTable& t, const std::string& stress_key, const ServoDefaults& defaults,
                             const std::string& wall);

}  // namespace geospar::io
