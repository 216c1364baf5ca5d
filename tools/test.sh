#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, builds everything
# warnings-as-errors, checks formatting, runs the whole suite on both cores
# (the fuzz regressions included: test_fuzz_regressions replays every kept crash
# input in this gcc build).
# Then the sanitizer stage (docs/quality.md, "What runs where"): the clang tree with AddressSanitizer + UBSan
# (tools/sanitize.sh asan-ci: the tests without DDS, minus tools/sanitizers/gcc_only.txt) and a short run of every
# fuzz target (tools/fuzz.sh, LMSCKF_FUZZ_SECONDS each, two at a time). CI runs it; LMSCKF_SANITIZE_STAGE=0 skips it
# (developers: the gcc part alone).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
# Everything runs, the secure two-host graph and the fault suite (label faults, 16 rows, ~5 min, serialized
# with the graph tests by their resource lock) included.
(cd build && ctest -j2 --output-on-failure --timeout 600)
if [ "${LMSCKF_SANITIZE_STAGE:-1}" = 0 ]; then
  exit 0
fi
tools/sanitize.sh asan-ci
tools/fuzz.sh -t "${LMSCKF_FUZZ_SECONDS:-10}"
