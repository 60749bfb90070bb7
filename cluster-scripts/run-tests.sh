#!/usr/bin/env bash
# Quick start, tests: install what is missing, check the source format (.clang-format),
# then build and run the whole test suite through ctest twice: an optimised build with
# warnings as errors, and a build with -fsanitize=address,undefined (leak checking off:
# Open MPI's own allocations are reported as leaks; line tables only, -g1: the reports
# keep file:line at half the build time of full debug info), which compiles while the
# optimised tests run. The sanitizer pass skips the tests labelled "physics" (long
# physics runs) and "long" (their code runs there in shorter tests; the sanitizer build
# does not compile those of them that are executables), and its
# decomposition-invariance test compares 1 rank × 1 thread with 2 × 1 only (the
# optimised pass runs 1 × 2, 2 × 1, 2 × 2 and 4 × 1; the threaded loops run under the
# sanitizers in tests/core/storage/test_threaded_loops.cpp), and its restart-identity
# test restarts the simulation only (the optimised pass also a biaxial shear and two
# pull-outs). ctest runs tests side by
# side, one per core (a test of N ranks counts N). CTEST_ARGS (environment) is passed
# to both ctest runs. Last, a short strong-scaling benchmark prints its efficiencies
# (cluster-scripts/strong-scaling.sh). The test labelled "slurm" starts a one-node
# SLURM of its own (slurm-wlm and munge, installed here) and submits the batch scripts.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash cluster-scripts/setup-debian.sh slurm
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

section() {  # title: a header with the time since the start (where CI spends its time)
  echo "== $1 (at $SECONDS s)"
}

section "source format (clang-format --dry-run)"
if ! git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror; then
  echo "run-tests: the files above differ from .clang-format: run" \
       "git ls-files '*.cpp' '*.hpp' | xargs clang-format -i" >&2
  exit 1
fi

configure() {  # build folder, cmake options
  local dir=$1
  shift
  cmake -S . -B "$dir" -DGEOSPAR_WARNINGS_AS_ERRORS=ON -DGEOSPAR_BUILD_TESTS=ON "$@" >/dev/null
}
run_tests() {  # build folder, ctest options
  local dir=$1
  shift
  (cd "$dir" && ctest --output-on-failure --timeout 900 -j"$(nproc)" "$@" ${CTEST_ARGS:-})
}

section "optimised build"
configure build-tests -DCMAKE_BUILD_TYPE=Release
cmake --build build-tests -j"$(nproc)"

# The sanitizer build compiles while the optimised tests run (their runs leave cores
# idle between them); its log goes to build-tests-sanitize/build.log. It runs at the
# lowest priority (nice 19): a rank of a multi-rank test that waits for its partner
# yields its core, and beside compile jobs of equal priority the partner then waits a
# whole time slice for a core at every exchange. -O1: the instrumented build compiles
# a third faster than at -O2 and still runs fast enough.
configure build-tests-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DGEOSPAR_SANITIZE=ON -DGEOSPAR_NATIVE=OFF
nice -n 19 cmake --build build-tests-sanitize -j"$(nproc)" >build-tests-sanitize/build.log 2>&1 &
sanitizer_build=$!

section "optimised tests (the sanitizer build compiles beside them)"
optimised=0
run_tests build-tests || optimised=$?
section "sanitizer build (address, undefined)"
if ! wait "$sanitizer_build"; then
  cat build-tests-sanitize/build.log
  echo "run-tests: the sanitizer build failed" >&2
  exit 1
fi
tail -n 1 build-tests-sanitize/build.log
[ "$optimised" -eq 0 ] || exit "$optimised"

section "sanitizer tests (address, undefined)"
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 GEOSPAR_INVARIANCE_CONFIGS="2x1" \
  GEOSPAR_RESTART_CASES="simulation" \
  run_tests build-tests-sanitize -LE "physics|long"

section "strong scaling (disc bed, 1 → 2 ranks and 1 → 2 threads; figures only, nothing asserted)"
bash cluster-scripts/strong-scaling.sh build-tests/drivers/geospar build-tests/strong-scaling
section "done"
