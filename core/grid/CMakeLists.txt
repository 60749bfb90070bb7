target_sources(geospar_core PRIVATE cell_grid.cpp contact_pairs.cpp)
