#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, builds everything
# warnings-as-errors, checks formatting, runs the whole suite on both cores.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
cd build
ctest -j2 --output-on-failure --timeout 600
