# core/ tests: serial, no MPI. One executable per concept folder.
foreach(concept bodies contact grid walls sheets anchorage integration diagnostics system storage)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${concept}/*.cpp)
  geospar_add_test(test_core_${concept} SOURCES ${sources} LIBS geospar::core)
endforeach()
# The threaded loops compared with their serial selves: a team of two threads (the
# test sets it; ctest reserves the two cores).
set_tests_properties(test_core_storage PROPERTIES PROCESSORS 2 ENVIRONMENT "OMP_NUM_THREADS=2")
