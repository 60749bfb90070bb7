# geospar: parallel 2D DEM–DSEM solver for geosynthetic-reinforced soil.
cmake_minimum_required(VERSION 3.25)
project(geospar VERSION 0.1.0 LANGUAGES C CXX)

option(GEOSPAR_ENABLE_OPENMP "Threaded contact and integration loops" ON)
option(GEOSPAR_BUILD_TESTS "Build the Catch2 test suite" ON)
option(GEOSPAR_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GEOSPAR_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(GEOSPAR_NATIVE "Tune for the build machine (-march=native)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies: Debian packages only (cluster-scripts/setup-debian.sh) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS C CXX)
if(GEOSPAR_ENABLE_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "geospar writes one HDF5 file from all ranks and needs a parallel (MPI) HDF5; "
                      "found a serial one. Install libhdf5-openmpi-dev (cluster-scripts/setup-debian.sh).")
endif()

find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(NOT METIS_INCLUDE_DIR OR NOT METIS_LIBRARY)
  message(FATAL_ERROR "METIS partitions the cell graph over ranks; install libmetis-dev.")
endif()

find_package(tomlplusplus REQUIRED)   # input decks
find_package(CLI11 REQUIRED)          # command line
if(GEOSPAR_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
endif()

# ---- common compile flags ----
add_library(geospar_flags INTERFACE)
target_compile_options(geospar_flags INTERFACE -Wall -Wextra -Wpedantic)
# Floating point as written: no fused multiply-add unless the code asks for one (the
# contact law is exactly antisymmetric only so, DESIGN §2.2), and sqrt without errno
# (one instruction, no library call for a negative argument: none is ever taken).
target_compile_options(geospar_flags INTERFACE -ffp-contract=off -fno-math-errno)
if(GEOSPAR_WARNINGS_AS_ERRORS)
  target_compile_options(geospar_flags INTERFACE -Werror)
endif()
if(GEOSPAR_NATIVE)
  target_compile_options(geospar_flags INTERFACE -march=native)
endif()
if(GEOSPAR_SANITIZE)
  target_compile_options(geospar_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined
                                               -fno-omit-frame-pointer)
  target_link_options(geospar_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---- version headers: version and features (at configure time), git SHA (at every
# build: a rebuild after a commit names that commit) ----
set(GEOSPAR_GIT_SHA_HEADER ${CMAKE_BINARY_DIR}/generated/geospar/git_sha.hpp)
add_custom_target(geospar_git_sha ALL
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${GEOSPAR_GIT_SHA_HEADER}
                          -P ${CMAKE_SOURCE_DIR}/io/config/write_git_sha.cmake
                  BYPRODUCTS ${GEOSPAR_GIT_SHA_HEADER}
                  COMMENT "geospar: the source tree's commit"
                  VERBATIM)
if(GEOSPAR_ENABLE_OPENMP)
  set(GEOSPAR_ENABLE_OPENMP_BOOL true)
else()
  set(GEOSPAR_ENABLE_OPENMP_BOOL false)
endif()
configure_file(io/config/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/geospar/build_info.hpp @ONLY)

add_subdirectory(core)
add_subdirectory(parallel)
add_subdirectory(io)
add_subdirectory(drivers)
if(GEOSPAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
