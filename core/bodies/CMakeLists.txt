target_sources(geospar_core PRIVATE add_body.cpp lattice_fill.cpp)
