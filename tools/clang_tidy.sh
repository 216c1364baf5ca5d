#!/usr/bin/env bash
# Runs clang-tidy (checks in .clang-tidy) over core/ using build/compile_commands.json.
# Usage: tools/clang_tidy.sh [build_dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -f "$build/compile_commands.json" ] || { echo "no $build/compile_commands.json: configure first" >&2; exit 2; }
mapfile -t files < <(git ls-files 'core/*.cpp')
printf '%s\n' "${files[@]}" | xargs -P 2 -n 4 clang-tidy -p "$build" --quiet 2>&1 | grep -v "warnings generated" || true
# clang-tidy exits non-zero on findings (WarningsAsErrors); rerun for the status.
printf '%s\n' "${files[@]}" | xargs -P 2 -n 4 clang-tidy -p "$build" --quiet > /dev/null 2>&1
echo "clang-tidy ok: ${#files[@]} files"
