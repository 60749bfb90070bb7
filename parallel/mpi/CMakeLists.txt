target_sources(geospar_parallel PRIVATE mpi_check.cpp mpi_session.cpp communicator.cpp errors.cpp thread_count.cpp)
