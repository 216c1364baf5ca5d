#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, builds everything
# warnings-as-errors, checks formatting, runs the whole suite on both cores.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLMSCKF_WERROR=ON -DLMSCKF_UNITS= > build.configure.log 2>&1 || {
  cat build.configure.log
  exit 1
}
cmake --build build -j2
cd build
ctest -j2 --output-on-failure --timeout 600
