// The CI's smallest pull-outs: the coarse run-out deck made small by --set (0.2 m
// run-out under 6 cm of cover, 2 mm of pull, T_peak's window 0.5 mm), and the same with an L-shaped trench,
// which exercises the formwork, the levelling and the sheet laid down the trench face.
#pragma once

#include <string>

namespace geospar::test {

inline const std::string small_pullout_deck = std::string(GEOSPAR_TEST_DECKS) + "/pullout-runout-coarse.toml";
inline const std::string small_pullout =
    " --set anchorage.runout_length=0.2 --set anchorage.cover_height=0.06 --set box.base_depth=0.06"
    " --set box.back_length=0.05 --set soil.layer_thickness=0.06 --set pull.max_displacement=0.002"
    " --set 'pull.profile_displacements=[0.001]' --set pull.peak_window=0.0005";
inline const std::string small_l_shape =
    small_pullout +
    " --set anchorage.shape='\"L\"' --set trench.depth=0.06 --set trench.width=0.08"
    " --set box.back_length=0.1 --set anchorage.soil_friction_deg=40.8";

}  // namespace geospar::test
