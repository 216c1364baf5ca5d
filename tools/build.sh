#!/usr/bin/env bash
# The one build of the README's two commands (tools/demo.sh, tools/test.sh):
# the same build/ folder configured with the same options, so whichever runs
# second only checks that everything is up to date. Warnings are errors here as
# in CI: a build that demo.sh accepts is one that CI accepts.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLMSCKF_WERROR=ON -DLMSCKF_UNITS= > build.configure.log 2>&1 || {
  cat build.configure.log
  exit 1
}
cmake --build build -j2
