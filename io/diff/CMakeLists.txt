target_sources(geospar_io PRIVATE h5_diff.cpp)
