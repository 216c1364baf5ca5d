#!/usr/bin/env bash
# The sanitizer builds (docs/quality.md), each a clang build tree of its own
# beside the gcc build/:
#   tools/sanitize.sh asan   build-asan/: AddressSanitizer + UBSan (+ the libFuzzer
#                            targets, same tree); runs every test except the
#                            labels graph, faults and lint
#   tools/sanitize.sh asan-ci   the same tree, sized for CI (docs/quality.md):
#                            a unity build of only the test binaries without
#                            the labels dds, graph, faults (target core_tests,
#                            with the tools they run) and the fuzz targets; runs
#                            those tests except the ones listed in
#                            tools/sanitizers/gcc_only.txt
#   tools/sanitize.sh tsan   build-tsan/: ThreadSanitizer; builds and runs the
#                            multi-threaded binaries test_dds and test_graph
# Any sanitizer report halts the process and fails its test. Extra arguments
# go to ctest (asan, e.g. -R Conversions) or to the test binaries (tsan, e.g.
# --gtest_filter=DdsRoundTrip.*). LMSCKF_SAN_JOBS sets the parallelism (2).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-asan}
shift || true
jobs=${LMSCKF_SAN_JOBS:-2}
supp=$PWD/tools/sanitizers
launcher=()
if command -v ccache > /dev/null && [ -z "${CCACHE_DISABLE:-}" ]; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

case "$kind" in
  asan)
    tree=build-asan
    flags=(-DLMSCKF_SANITIZE=address,undefined -DLMSCKF_FUZZ=ON -DCMAKE_UNITY_BUILD=OFF)
    targets=(all)
    ctest_args=(-LE 'graph|faults|lint')
    ;;
  asan-ci)
    tree=build-asan
    flags=(-DLMSCKF_SANITIZE=address,undefined -DLMSCKF_FUZZ=ON)
    # One translation unit per target: the Eigen, OpenCV and gtest headers are
    # compiled once per library or test binary instead of once per file.
    flags+=(-DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0)
    targets=(core_tests fuzz_targets)
    # The binaries not built here appear to ctest as <binary>_NOT_BUILT; the
    # whole-clip runs of gcc_only.txt run in the gcc tree only.
    gcc_only=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' tools/sanitizers/gcc_only.txt | sed 's/\./\\./g' | paste -sd'|')
    ctest_args=(-LE 'dds|graph|faults|lint' -E "_NOT_BUILT\$|^(${gcc_only})\$")
    ;;
  tsan)
    tree=build-tsan
    # Unity build as in asan-ci: the tree is most of the project (test_graph runs every component).
    flags=(-DLMSCKF_SANITIZE=thread -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0)
    targets=(test_dds test_graph)
    ctest_args=()
    ;;
  *)
    echo "usage: tools/sanitize.sh asan|asan-ci|tsan [ctest args]" >&2
    exit 2
    ;;
esac

# -O1 without NDEBUG (debug info: LMSCKF_SANITIZE_DEBUG, line tables): fast
# enough for the suite, exact stacks, and Eigen's and our own asserts armed (an
# out-of-range index aborts instead of reading on).
start=$(date +%s)
echo "sanitize[$kind]: configuring $tree (clang)"
cmake -S . -B "$tree" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1" -DLMSCKF_WERROR=ON -DLMSCKF_BUILD_BENCH=OFF -DLMSCKF_UNITS= \
  "${launcher[@]}" "${flags[@]}" > "$tree.configure.log" 2>&1 || {
  cat "$tree.configure.log"
  exit 1
}
echo "sanitize[$kind]: building ${targets[*]}"
cmake --build "$tree" -j"$jobs" --target "${targets[@]}"
built=$(date +%s)
echo "sanitize[$kind]: built in $((built - start)) s; running the tests"

# halt_on_error / -fno-sanitize-recover: the first report ends the process.
# Leak checking stays on; the suppressions (tools/sanitizers/*.supp) name
# third-party code only, each with its reason.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
status=0
if [ "$kind" = tsan ]; then
  # Only these two binaries are built in this tree: run them directly (one
  # at a time: the graph tests pace real-time replays).
  for t in "${targets[@]}"; do
    echo "sanitize[$kind]: $t"
    "$tree/bin/$t" "$@" || status=$?
  done
else
  (cd "$tree" && ctest -j"$jobs" --output-on-failure --timeout 900 "${ctest_args[@]}" "$@") || status=$?
fi
echo "sanitize[$kind]: tests took $(($(date +%s) - built)) s (total $(($(date +%s) - start)) s), status $status"
exit $status
