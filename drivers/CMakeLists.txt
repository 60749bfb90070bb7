# The geospar executable: CLI11 subcommands over thin per-test drivers.
add_executable(geospar main.cpp run_loop.cpp run_support.cpp run_deck.cpp biaxial_test.cpp calibrate.cpp calibration_runs.cpp sample_preparation.cpp bench_disc_bed.cpp diff_command.cpp pullout.cpp)
target_link_libraries(geospar PRIVATE geospar::io CLI11::CLI11 geospar_flags)
target_include_directories(geospar PRIVATE ${PROJECT_SOURCE_DIR})
