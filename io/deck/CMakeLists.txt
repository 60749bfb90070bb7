target_sources(geospar_io PRIVATE deck_reader.cpp)
