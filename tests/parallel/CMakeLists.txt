geospar_add_mpi_test(test_exact_allreduce SOURCES reduce/test_exact_allreduce.cpp LIBS geospar::parallel
                     RANKS 1 2 3 THREADS 1)
