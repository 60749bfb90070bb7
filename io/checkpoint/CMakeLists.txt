target_sources(geospar_io PRIVATE checkpoint_file.cpp)
