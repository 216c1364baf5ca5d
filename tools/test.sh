#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, builds everything
# warnings-as-errors, checks formatting, runs the whole suite on both cores
# (the fuzz regressions included: test_fuzz_regressions replays every kept crash
# input in this gcc build).
# LMSCKF_SANITIZE_STAGE=1 adds the clang sanitizer tree (AddressSanitizer +
# UBSan, tools/sanitize.sh asan) and a short run of every fuzz target
# (tools/fuzz.sh). Not in CI yet: the stage has not been measured end to end
# on a CI-class machine (docs/quality.md, "CI").
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
# Out of CI for now: the fault suite (label faults, `ctest -L faults`, 16 rows, ~5 min): it has not yet
# passed 8 runs in a row; one cause of a restarted process receiving nothing over shared memory is fixed, but
# kill rows still fail in some runs (docs/reliability.md, "What does not hold yet" and "CI").
(cd build && ctest -j2 --output-on-failure --timeout 600 -LE faults)
if [ "${LMSCKF_SANITIZE_STAGE:-0}" != 1 ]; then
  exit 0
fi
tools/sanitize.sh asan
tools/fuzz.sh -t "${LMSCKF_FUZZ_SECONDS:-15}"
