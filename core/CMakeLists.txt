# geospar_core: physics only (storage, bodies, contact laws, walls, sheets, cell grid,
# integration, diagnostics). Eigen and OpenMP; never MPI or HDF5.
add_library(geospar_core)
add_library(geospar::core ALIAS geospar_core)
target_include_directories(geospar_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geospar_core PUBLIC Eigen3::Eigen geospar_flags)
if(GEOSPAR_ENABLE_OPENMP)
  target_link_libraries(geospar_core PUBLIC OpenMP::OpenMP_CXX)
endif()

add_subdirectory(storage)
add_subdirectory(bodies)
add_subdirectory(contact)
add_subdirectory(grid)
add_subdirectory(walls)
add_subdirectory(sheets)
add_subdirectory(integration)
add_subdirectory(diagnostics)
add_subdirectory(system)
