# drivers/ tests: the geospar executable run as a user runs it.
geospar_add_test(test_run_deck SOURCES test_run_deck.cpp LIBS geospar::io)
target_compile_definitions(test_run_deck PRIVATE GEOSPAR_EXE="$<TARGET_FILE:geospar>"
                                                 GEOSPAR_DECKS="${PROJECT_SOURCE_DIR}/drivers/decks")
add_dependencies(test_run_deck geospar)
