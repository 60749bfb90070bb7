target_sources(geospar_core PRIVATE contact_table.cpp pair_forces.cpp)
