target_sources(geospar_core PRIVATE exact_sum.cpp)
