# drivers/ tests: the geospar executable run as a user runs it.
geospar_add_test(test_run_deck SOURCES test_run_deck.cpp LIBS geospar::io)
target_compile_definitions(test_run_deck PRIVATE GEOSPAR_EXE="$<TARGET_FILE:geospar>"
                                                 GEOSPAR_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                                 GEOSPAR_DECKS="${PROJECT_SOURCE_DIR}/drivers/decks")
add_dependencies(test_run_deck geospar)

# Bitwise identical output at 1, 2, 4 ranks × 1, 2 threads (runs all six itself per
# deck): single discs under a servo wall; clusters grown in a trench with bonds;
# clusters deposited in layers whose bonds break as the column slumps.
add_test(NAME decomposition_invariance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/decomposition_invariance.sh $<TARGET_FILE:geospar>
                 ${CMAKE_CURRENT_BINARY_DIR}/invariance
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks/deposition-servo.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks/growth-trench.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks/cohesive-collapse.toml)
set_tests_properties(decomposition_invariance PROPERTIES TIMEOUT 900 PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
geospar_add_test(test_diff_command SOURCES test_diff_command.cpp)
target_include_directories(test_diff_command PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_diff_command PRIVATE GEOSPAR_EXE="$<TARGET_FILE:geospar>"
                                                     GEOSPAR_DECKS="${PROJECT_SOURCE_DIR}/drivers/decks"
                                                     GEOSPAR_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_diff_command geospar)
geospar_add_test(test_sample_preparation SOURCES test_sample_preparation.cpp LIBS geospar::io)
target_compile_definitions(test_sample_preparation PRIVATE GEOSPAR_EXE="$<TARGET_FILE:geospar>"
                                                           GEOSPAR_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                                           GEOSPAR_TEST_DECKS="${CMAKE_CURRENT_SOURCE_DIR}/decks")
add_dependencies(test_sample_preparation geospar)
set_tests_properties(test_sample_preparation PROPERTIES PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
geospar_add_test(test_biaxial SOURCES test_biaxial.cpp LIBS geospar::io)
target_compile_definitions(test_biaxial PRIVATE GEOSPAR_EXE="$<TARGET_FILE:geospar>"
                                                GEOSPAR_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                                GEOSPAR_TEST_DECKS="${CMAKE_CURRENT_SOURCE_DIR}/decks")
add_dependencies(test_biaxial geospar)
set_tests_properties(test_biaxial PROPERTIES PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
