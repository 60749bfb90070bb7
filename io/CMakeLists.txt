# geospar_io: TOML decks, logging, parallel HDF5 + XDMF output, plotting scripts.
add_library(geospar_io)
add_library(geospar::io ALIAS geospar_io)
target_include_directories(geospar_io PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated
                                      PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(geospar_io PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(geospar_io PUBLIC geospar::parallel tomlplusplus::tomlplusplus PRIVATE ${HDF5_LIBRARIES})

add_subdirectory(deck)
add_subdirectory(output)
add_subdirectory(log)
