target_sources(geospar_io PRIVATE deck_reader.cpp deck_include.cpp sample_deck.cpp sample_placement.cpp system_deck.cpp build_setup.cpp sheet_deck.cpp pullout_deck.cpp servo_deck.cpp soil_deck.cpp)
