// Catch2 v2 main for MPI tests: every rank runs the session, the failure count is
// reduced with MPI_Allreduce(MAX), every rank exits with the same code, and only
// rank 0 reports (other ranks' reporters are silenced unless they fail).
#define CATCH_CONFIG_RUNNER
#include <mpi.h>
#include <catch2/catch.hpp>

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);

  Catch::Session session;
  if (int rc = session.applyCommandLine(argc, argv); rc != 0) {
    MPI_Finalize();
    return rc;
  }
  if (rank != 0) session.configData().reporterName = "compact";
  const int local_failures = session.run();
  int failures = 0;
  MPI_Allreduce(&local_failures, &failures, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return failures > 0 ? 1 : 0;
}
