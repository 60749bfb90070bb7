# Test suite: Catch2 v2 through CTest. Tests mirror the source tree.
#
#   geospar_add_test(NAME SOURCES ... LIBS ...)            serial test of core/
#   geospar_add_mpi_test(NAME SOURCES ... LIBS ... RANKS 1 2 4 THREADS 1 2)
#       registers NAME.r<ranks>.t<threads> for every pair, run by mpirun
#       (--oversubscribe when ranks exceed the cores).

add_library(geospar_catch_main OBJECT serial_main.cpp)
target_link_libraries(geospar_catch_main PUBLIC Catch2::Catch2)
add_library(geospar_catch_mpi_main OBJECT mpi_main.cpp)
target_link_libraries(geospar_catch_mpi_main PUBLIC Catch2::Catch2 MPI::MPI_CXX)

# The tests' precompiled header: <Eigen/Core> and <catch2/catch.hpp> parsed once (4 s of
# a test's translation unit; core/CMakeLists.txt says why and how it is checked). The
# first test registered builds it, every later one reuses it.
function(geospar_test_precompiled_headers name)
  get_property(owner GLOBAL PROPERTY GEOSPAR_TEST_PCH_OWNER)
  if(owner)
    target_precompile_headers(${name} REUSE_FROM ${owner})
  else()
    target_precompile_headers(${name} PRIVATE <Eigen/Core> <catch2/catch.hpp>)
    set_property(GLOBAL PROPERTY GEOSPAR_TEST_PCH_OWNER ${name})
  endif()
endfunction()

set(GEOSPAR_TEST_TIMEOUT 600 CACHE STRING "Per-test timeout in seconds")
cmake_host_system_information(RESULT GEOSPAR_CORES QUERY NUMBER_OF_PHYSICAL_CORES)

function(geospar_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE geospar_catch_main ${T_LIBS} geospar_flags)
  geospar_test_precompiled_headers(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${GEOSPAR_TEST_TIMEOUT})
endfunction()

function(geospar_add_mpi_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;RANKS;THREADS" ${ARGN})
  if(NOT T_RANKS)
    set(T_RANKS 1)
  endif()
  if(NOT T_THREADS)
    set(T_THREADS 1)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE geospar_catch_mpi_main ${T_LIBS} geospar_flags)
  geospar_test_precompiled_headers(${name})
  foreach(ranks IN LISTS T_RANKS)
    foreach(threads IN LISTS T_THREADS)
      add_test(NAME ${name}.r${ranks}.t${threads}
               COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe --bind-to none
                       ${MPIEXEC_NUMPROC_FLAG} ${ranks} -x OMP_NUM_THREADS=${threads}
                       $<TARGET_FILE:${name}>)
      set_tests_properties(${name}.r${ranks}.t${threads} PROPERTIES
                           TIMEOUT ${GEOSPAR_TEST_TIMEOUT} PROCESSORS ${ranks}
                           ENVIRONMENT "OMP_NUM_THREADS=${threads}")
    endforeach()
  endforeach()
endfunction()

# The tests never use a user's store of prepared states (drivers/prepared_store.hpp): a
# test that prepares, prepares; the store's own test names a store of its own. Called at
# the end of a folder's CMakeLists.txt, for the tests added there.
function(geospar_tests_without_prepared_store)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT "GEOSPAR_PREPARED=none")
  endforeach()
endfunction()

add_subdirectory(core)
add_subdirectory(parallel)
add_subdirectory(io)
add_subdirectory(drivers)
