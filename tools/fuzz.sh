#!/usr/bin/env bash
# Runs the libFuzzer targets of build-asan/ (tools/sanitize.sh asan builds them;
# docs/quality.md):
#   tools/fuzz.sh                 every target for 20 s (CI)
#   tools/fuzz.sh -t 60           every target for 60 s
#   tools/fuzz.sh -n 1000000      every target for 1e6 inputs (the long run)
#   tools/fuzz.sh -n 1000000 rosbag config    only these targets
# The repository's seeds (tests/fuzz/corpus/<target>) are read, never
# written: what a run adds goes to build-asan/fuzz/<target>/corpus, crash
# inputs to build-asan/fuzz/<target>/ (crash-*, leak-*, timeout-*). A crash
# fails the run; keep its input as tests/fuzz/regressions/<target>/reject_*
# (or accept_*) once fixed: test_fuzz_regressions replays it in every build.
# LMSCKF_FUZZ_JOBS targets run at a time (default 2: one per core), at nice 10.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=20
runs=""
jobs=${LMSCKF_FUZZ_JOBS:-2}
while getopts "t:n:" o; do
  case "$o" in
    t) secs=$OPTARG ;;
    n) runs=$OPTARG ;;
    *)
      echo "usage: tools/fuzz.sh [-t seconds | -n inputs] [target...]" >&2
      exit 2
      ;;
  esac
done
shift $((OPTIND - 1))
bin=build-asan/bin
if [ $# -gt 0 ]; then
  targets=("$@")
else
  mapfile -t targets < <(ls "$bin" 2> /dev/null | sed -n 's/^fuzz_\(.*\)$/\1/p' | grep -v '^make_seeds$' | sort)
fi
if [ ${#targets[@]} -eq 0 ]; then
  echo "fuzz: no fuzz targets in $bin (run tools/sanitize.sh asan first)" >&2
  exit 1
fi
supp=$PWD/tools/sanitizers
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
if [ -n "$runs" ]; then limit=(-runs="$runs"); else limit=(-max_total_time="$secs"); fi
# One target: its run, its log, its one-line summary in $work/result.
fuzz_one() {
  local t=$1 work=build-asan/fuzz/$1 start rc execs cov
  mkdir -p "$work/corpus"
  rm -f "$work/result"
  start=$(date +%s)
  # max_len: libFuzzer's default (the largest seed, at least 4 KiB); -rss_limit
  # and -malloc_limit catch a reader that believes a length field and
  # allocates gigabytes; -timeout catches a reader that loops.
  local extra=()
  # rosbag_storage (Debian's, not instrumented) allocates whatever a record's
  # length field says (up to 4 GiB) and then reads it: out-of-memory and
  # timeouts inside it are a known third-party limitation (docs/quality.md),
  # so this target runs in fork mode, which reports them and goes on; a crash
  # or a sanitizer report still fails the run.
  [ "$t" = rosbag ] && extra=(-fork=1 -ignore_ooms=1 -ignore_timeouts=1)
  set +e
  nice -n 10 "$bin/fuzz_$t" "${limit[@]}" "${extra[@]}" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "tests/fuzz/corpus/$t" > "$work/log.txt" 2>&1
  rc=$?
  set -e
  # Fork mode may end with the exit code of its last job: 71 (out of memory) or 70 (timeout), the ignored known
  # limitation above, when the time ran out right after such a job. Not a finding unless the log has one.
  if [ "$t" = rosbag ] && { [ $rc -eq 70 ] || [ $rc -eq 71 ]; } &&
    ! grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer: deadly)|runtime error|crash-' "$work/log.txt"; then
    rc=0
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)
  [ -z "$execs" ] && execs=$(sed -n 's/^#\([0-9]*\).*/\1/p' "$work/log.txt" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$work/log.txt" | tail -1 || true)
  echo "fuzz[$t]: ${execs:-?} inputs in $(($(date +%s) - start)) s, ${cov:-cov: ?}, exit $rc" > "$work/result"
  if [ $rc -ne 0 ]; then
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written|==[0-9]+==' "$work/log.txt" | head -20 >> "$work/result" || true
  fi
  return $rc
}

# LMSCKF_FUZZ_JOBS targets at a time (each fuzzer is one process on one core).
running=0
for t in "${targets[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz_one "$t" &
  running=$((running + 1))
done
wait || true
failed=()
for t in "${targets[@]}"; do
  r=build-asan/fuzz/$t/result
  if [ -f "$r" ]; then cat "$r"; else echo "fuzz[$t]: no result"; fi
  grep -q ', exit 0$' "$r" 2> /dev/null || failed+=("$t")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (logs and inputs in build-asan/fuzz/<target>/)"
  exit 1
fi
echo "fuzz: ${#targets[@]} targets clean"
