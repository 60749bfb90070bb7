target_sources(geospar_parallel PRIVATE mpi_domain.cpp)
