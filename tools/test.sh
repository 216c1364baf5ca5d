#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, builds everything
# warnings-as-errors, checks formatting, runs the whole suite on both cores;
# then the clang sanitizer tree (AddressSanitizer + UBSan, tools/sanitize.sh)
# and a short run of every fuzz target (tools/fuzz.sh); docs/quality.md.
# LMSCKF_SKIP_SANITIZE=1 stops after the gcc suite (a quick local check).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
(cd build && ctest -j2 --output-on-failure --timeout 600)
if [ "${LMSCKF_SKIP_SANITIZE:-0}" = 1 ]; then
  echo "test: LMSCKF_SKIP_SANITIZE=1: sanitizer and fuzz stages skipped"
  exit 0
fi
tools/sanitize.sh asan
tools/fuzz.sh -t "${LMSCKF_FUZZ_SECONDS:-15}"
