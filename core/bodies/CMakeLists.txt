target_sources(geospar_core PRIVATE add_body.cpp cluster_fill.cpp cut_bodies.cpp lattice_fill.cpp polygon.cpp)
