# core/ tests: serial, no MPI. One executable per concept folder.
foreach(concept bodies contact grid walls sheets anchorage integration diagnostics system)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${concept}/*.cpp)
  geospar_add_test(test_core_${concept} SOURCES ${sources} LIBS geospar::core)
endforeach()
