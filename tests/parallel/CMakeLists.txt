geospar_add_mpi_test(test_root_broadcast SOURCES mpi/test_root_broadcast.cpp LIBS geospar::parallel
                     RANKS 1 3 THREADS 1)
geospar_add_mpi_test(test_exact_allreduce SOURCES reduce/test_exact_allreduce.cpp LIBS geospar::parallel
                     RANKS 1 2 3 THREADS 1)
geospar_add_mpi_test(test_cell_partition SOURCES decomposition/test_cell_partition.cpp LIBS geospar::parallel
                     RANKS 1 2 4 THREADS 1)
geospar_add_mpi_test(test_halo_exchange SOURCES halo/test_halo_exchange.cpp LIBS geospar::parallel
                     RANKS 1 2 4 THREADS 1)
geospar_add_mpi_test(test_sheet_halo SOURCES halo/test_sheet_halo.cpp LIBS geospar::parallel
                     RANKS 1 2 4 THREADS 1)
geospar_add_mpi_test(test_servo_switch SOURCES domain/test_servo_switch.cpp LIBS geospar::parallel
                     RANKS 1 2 THREADS 1)
geospar_add_mpi_test(test_engine_restore SOURCES domain/test_engine_restore.cpp LIBS geospar::parallel
                     RANKS 1 2 3 THREADS 1 2)
# Under the sanitizers on 1 and 3 ranks, one thread (the threads' loops: test_threaded_loops).
if(GEOSPAR_SANITIZE)
  geospar_add_mpi_test(test_engine_resume SOURCES domain/test_engine_resume.cpp LIBS geospar::parallel
                       RANKS 1 3 THREADS 1)
else()
  geospar_add_mpi_test(test_engine_resume SOURCES domain/test_engine_resume.cpp LIBS geospar::parallel
                       RANKS 1 2 3 THREADS 1 2)
endif()
geospar_add_mpi_test(test_engine_excavation SOURCES domain/test_engine_excavation.cpp LIBS geospar::parallel
                     RANKS 1 2 3 THREADS 1 2)
