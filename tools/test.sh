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
# Everything runs, the secure two-host graph (19 of 19 after the ordered stall exit, docs/dds.md) and the fault
# suite (label faults, 16 rows, ~5 min, serialized with the graph tests by their resource lock) included, except
# one fault row: the backend-restart row failed once in 13 suite runs on a reader that matched the restarted
# backend late (8 of its 10 flagged poses; cause not found, docs/reliability.md "CI"). It stays out of CI until
# that is found; by hand: `ctest -R Faults.KillBackend`.
(cd build && ctest -j2 --output-on-failure --timeout 600 -E 'Faults\.KillBackend')
if [ "${LMSCKF_SANITIZE_STAGE:-0}" != 1 ]; then
  exit 0
fi
tools/sanitize.sh asan
tools/fuzz.sh -t "${LMSCKF_FUZZ_SECONDS:-15}"
