#include "io/deck/servo_deck.hpp"

#include "core/storage/units.hpp"
#include "io/deck/deck_limits.hpp"

namespace geospar::io {

core::ServoParams read_servo_control(const DeckTable& t, const std::string& prefix, const ServoDefaults& defaults,
                                     const std::string& wall) {
  core::ServoParams servo;
  servo.gain =
      t.real_or(prefix + "gain", defaults.gain, {0.0, 1.0, true, false}, "the servo gain of " + wall + " in (0, 1]");
  servo.integral_gain = t.real_or(prefix + "integral_gain", defaults.integral_gain, {0.0, 0.1, false, false},
                                  "the servo integral gain of " + wall + " in [0, 0.1]");
  const std::string speed = "the largest speed of " + wall + " in m/s";
  const Range speeds = Range::positive_at_most(limits::speed);
  servo.max_speed = defaults.max_speed ? t.real_or(prefix + "max_speed", *defaults.max_speed, speeds, speed)
                                       : t.real(prefix + "max_speed", speeds, speed);
  return servo;
}

core::ServoParams read_servo(const DeckTable& t, const std::string& stress_key, const ServoDefaults& defaults,
                             const std::string& wall) {
  const double target = t.real_unit(stress_key, "kPa", units::kPa, Range::positive_at_most(limits::stress),
                                    "the target normal stress of " + wall + " in Pa");
  core::ServoParams servo = read_servo_control(t, "", defaults, wall);
  servo.target_stress = target;
  return servo;
}

}  // namespace geospar::io
