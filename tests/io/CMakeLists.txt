geospar_add_test(test_deck_reader SOURCES deck/test_deck_reader.cpp deck/test_deck_include.cpp deck/test_sheet_deck.cpp deck/test_pullout_deck.cpp deck/test_servo_deck.cpp deck/test_soil_deck.cpp deck/test_study_deck.cpp LIBS geospar::io)
geospar_add_mpi_test(test_output_file SOURCES output/test_output_file.cpp LIBS geospar::io RANKS 1 2 THREADS 1)
geospar_add_mpi_test(test_h5_diff SOURCES diff/test_h5_diff.cpp LIBS geospar::io RANKS 1 THREADS 1)
# The XDMF of a small sheet run opened in ParaView's three XDMF readers (python3-paraview;
# skipped without it): every grid's points and cells at every snapshot.
add_test(NAME test_xdmf_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output/test_xdmf_readers.py ${MPIEXEC_EXECUTABLE}
                 $<TARGET_FILE:geospar> ${PROJECT_SOURCE_DIR}/tests/drivers/decks/sheet-trampoline.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/xdmf-readers)
set_tests_properties(test_xdmf_readers PROPERTIES TIMEOUT 300 PROCESSORS 2 SKIP_RETURN_CODE 77
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

geospar_tests_without_prepared_store()
