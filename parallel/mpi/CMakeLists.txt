target_sources(geospar_parallel PRIVATE mpi_check.cpp mpi_session.cpp communicator.cpp errors.cpp root_broadcast.cpp
                                        thread_count.cpp)
