#!/usr/bin/env bash
# Runs one libFuzzer target on a scratch copy of its seed corpus (the seeds
# and the source tree stay as they are); exits non-zero on any crash, leak,
# UB report, timeout or out-of-memory (libFuzzer's own exit codes). The whole
# log is kept beside the scratch corpus (WORK.log); its end is printed.
#   run_fuzzer.sh FUZZER SEEDS WORK CRASHES SECONDS [libFuzzer flags...]
# MOTION_FUZZ_SECONDS, when set, replaces SECONDS (scripts/fuzz).
set -uo pipefail
fuzzer=$1 seeds=$2 work=$3 crashes=$4 seconds=${MOTION_FUZZ_SECONDS:-$5}
shift 5
rm -rf "$work"
mkdir -p "$work/corpus" "$crashes" || exit 1
fuzzer=$(realpath "$fuzzer") seeds=$(realpath "$seeds") work=$(realpath "$work") crashes=$(realpath "$crashes")
cp -R "$seeds/." "$work/corpus/" || exit 1
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
echo "fuzz: $(basename "$fuzzer") for ${seconds} s on $(ls "$work/corpus" | wc -l) seeds; log $work.log; crashes go to $crashes/"
cd "$work" || exit 1
"$fuzzer" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$crashes/" "$@" "$work/corpus" >"$work.log" 2>&1
rc=$?
grep -E '^#[0-9]+.*(INITED|DONE)' "$work.log" | tail -n 2
tail -n 40 "$work.log"
exit $rc
