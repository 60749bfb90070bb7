// Catch2 v2 main for tests that need no MPI (core/).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
