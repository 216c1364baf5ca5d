#!/usr/bin/env bash
# The main job (README): build, then run on the embedded default data.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLMSCKF_UNITS= > build.configure.log 2>&1 || {
  cat build.configure.log
  exit 1
}
cmake --build build -j2
build/bin/lmsckf_dataset_info tests/data/euroc_v101_excerpt
