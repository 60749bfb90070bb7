# geospar_core: physics only (storage, bodies, contact laws, walls, sheets, cell grid,
# integration, diagnostics). Eigen and OpenMP; never MPI or HDF5.
add_library(geospar_core)
add_library(geospar::core ALIAS geospar_core)
target_include_directories(geospar_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geospar_core PUBLIC Eigen3::Eigen geospar_flags)
if(GEOSPAR_ENABLE_OPENMP)
  target_link_libraries(geospar_core PUBLIC OpenMP::OpenMP_CXX)
endif()
# Parsing <Eigen/Core> at -march=native takes about 2.5 s of a translation unit's 3–6 s:
# it is parsed once, into this target's precompiled header, which the other libraries
# and the executable reuse (REUSE_FROM geospar_core). GCC checks that it fits each use
# (-Winvalid-pch, an error with the warnings); the objects are byte for byte those of a
# build without it.
target_precompile_headers(geospar_core PRIVATE <Eigen/Core>)

add_subdirectory(storage)
add_subdirectory(bodies)
add_subdirectory(contact)
add_subdirectory(grid)
add_subdirectory(walls)
add_subdirectory(sheets)
add_subdirectory(anchorage)
add_subdirectory(integration)
add_subdirectory(diagnostics)
add_subdirectory(system)
