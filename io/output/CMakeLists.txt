target_sources(geospar_io PRIVATE output_file.cpp)
