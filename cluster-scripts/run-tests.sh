#!/usr/bin/env bash
# Quick start, tests: install what is missing, check the source format (.clang-format),
# then build and run the whole test suite through ctest twice: an optimised build with
# warnings as errors, and a build with -fsanitize=address,undefined (leak checking off:
# Open MPI's own allocations are reported as leaks; line tables only, -g1: the reports
# keep file:line and the build takes half the time of full debug info). The sanitizer
# pass skips the tests labelled "physics" (long physics runs) and "long" (their code
# runs there in shorter tests), and its decomposition-invariance test compares 1 rank ×
# 1 thread with 2 × 2 and 4 × 1 only (the optimised pass runs all five rank × thread
# pairs). ctest runs tests side by side, one per core (a test of N ranks counts N).
# CTEST_ARGS (environment) is passed to both ctest runs.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash cluster-scripts/setup-debian.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

echo "== source format (clang-format --dry-run)"
if ! git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror; then
  echo "run-tests: the files above differ from .clang-format: run" \
       "git ls-files '*.cpp' '*.hpp' | xargs clang-format -i" >&2
  exit 1
fi

run_suite() {
  local dir=$1 select=$2
  shift 2
  cmake -S . -B "$dir" -DGEOSPAR_WARNINGS_AS_ERRORS=ON -DGEOSPAR_BUILD_TESTS=ON "$@" >/dev/null
  cmake --build "$dir" -j"$(nproc)"
  (cd "$dir" && ctest --output-on-failure --timeout 900 -j"$(nproc)" $select ${CTEST_ARGS:-})
}

echo "== optimised build"
run_suite build-tests "" -DCMAKE_BUILD_TYPE=Release
echo "== sanitizer build (address, undefined)"
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 GEOSPAR_INVARIANCE_CONFIGS="2x2 4x1" \
  run_suite build-tests-sanitize "-LE physics|long" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DGEOSPAR_SANITIZE=ON -DGEOSPAR_NATIVE=OFF
