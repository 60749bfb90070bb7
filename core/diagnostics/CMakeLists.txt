target_sources(geospar_core PRIVATE exact_sum.cpp mohr_coulomb_fit.cpp moving_mean_peak.cpp peak_passed.cpp peak_window_means.cpp)
