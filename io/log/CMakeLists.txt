target_sources(geospar_io PRIVATE progress.cpp)
