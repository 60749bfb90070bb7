target_sources(geospar_parallel PRIVATE mpi_check.cpp)
