target_sources(geospar_core PRIVATE wall_store.cpp)
