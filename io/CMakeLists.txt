# geospar_io: TOML decks, logging, parallel HDF5 + XDMF output, plotting scripts.
# HDF5 is public: tests and tools read the files back with the same library.
add_library(geospar_io)
add_library(geospar::io ALIAS geospar_io)
target_include_directories(geospar_io PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_compile_definitions(geospar_io PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(geospar_io PUBLIC geospar::parallel tomlplusplus::tomlplusplus ${HDF5_LIBRARIES})
target_precompile_headers(geospar_io REUSE_FROM geospar_core)  # core/CMakeLists.txt

add_dependencies(geospar_io geospar_git_sha)  # geospar/git_sha.hpp (io/checkpoint), before its sources compile

add_subdirectory(deck)
add_subdirectory(output)
add_subdirectory(checkpoint)
add_subdirectory(diff)
add_subdirectory(log)
