target_sources(geospar_io PRIVATE deck_reader.cpp system_deck.cpp)
