target_sources(geospar_core PRIVATE leapfrog.cpp time_step.cpp)
