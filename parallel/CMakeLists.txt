# geospar_parallel: everything that touches MPI or METIS.
add_library(geospar_parallel)
add_library(geospar::parallel ALIAS geospar_parallel)
target_include_directories(geospar_parallel PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(geospar_parallel PUBLIC geospar::core MPI::MPI_CXX PRIVATE ${METIS_LIBRARY})
target_precompile_headers(geospar_parallel REUSE_FROM geospar_core)  # core/CMakeLists.txt

add_subdirectory(mpi)
add_subdirectory(reduce)
add_subdirectory(decomposition)
add_subdirectory(halo)
add_subdirectory(domain)
