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
# Excluded for now: the secure two-host graph test (GraphTwoHosts.SecureGraph*). Fast DDS 2.9 sometimes leaves a
# pair of participants unauthenticated for good; components now restart out of it (docs/dds.md, "Handshake
# stalls"), which the test passed 8 of 8 times after the change (30 % failures before); it goes back in once it
# has more runs. By hand: `ctest -R GraphTwoHosts.SecureGraph`.
# The fault suite (label faults, 16 rows, ~5 min, serialized with the graph tests by their resource lock) is in:
# it passed 11 runs in a row after the image publishers' shared-memory fix, then the backend-restart row failed
# once (a reader matching the restarted backend late; docs/reliability.md, "CI").
(cd build && ctest -j2 --output-on-failure --timeout 600 -E 'GraphTwoHosts\.SecureGraph')
if [ "${LMSCKF_SANITIZE_STAGE:-0}" != 1 ]; then
  exit 0
fi
tools/sanitize.sh asan
tools/fuzz.sh -t "${LMSCKF_FUZZ_SECONDS:-15}"
