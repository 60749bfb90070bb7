target_sources(geospar_core PRIVATE add_body.cpp cluster_fill.cpp lattice_fill.cpp polygon.cpp)
