target_sources(geospar_core PRIVATE dem_system.cpp)
