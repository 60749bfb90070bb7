geospar_add_test(test_deck_reader SOURCES deck/test_deck_reader.cpp deck/test_deck_include.cpp deck/test_sheet_deck.cpp deck/test_pullout_deck.cpp deck/test_servo_deck.cpp deck/test_soil_deck.cpp deck/test_study_deck.cpp LIBS geospar::io)
geospar_add_mpi_test(test_output_file SOURCES output/test_output_file.cpp LIBS geospar::io RANKS 1 2 THREADS 1)
geospar_add_mpi_test(test_h5_diff SOURCES diff/test_h5_diff.cpp LIBS geospar::io RANKS 1 THREADS 1)
