#!/usr/bin/env bash
# Quick start, tests: install what is missing, build with warnings as errors, and run
# the whole test suite through ctest (serial and MPI tests at several rank and
# thread counts).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"

bash cluster-scripts/setup-debian.sh
cmake -S . -B build-tests -DCMAKE_BUILD_TYPE=Release -DGEOSPAR_WARNINGS_AS_ERRORS=ON -DGEOSPAR_BUILD_TESTS=ON >/dev/null
cmake --build build-tests -j"$(nproc)"
cd build-tests
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --output-on-failure --timeout 900 "$@"
