#!/usr/bin/env bash
# Runs one of attitude's libFuzzer targets (tests/fuzz/README.md) for a given
# time and keeps what it grows apart from the committed seeds.
#
#   tools/fuzz.sh TARGET SECONDS [--work DIR] [--fresh] [--no-build] [--fork N]
#   tools/fuzz.sh all SECONDS ...      every target, SECONDS each, one after another
#   tools/fuzz.sh --list               the targets
#
# TARGET is gltf_loader, orientation_spec, scenario or png. The fuzzer reads
# the seeds (tests/fuzz/corpus/TARGET/), the inputs earlier runs found
# (tests/fuzz/found/TARGET/, replayed first) and, for scenario, every
# scenario file of assets/scenarios/ and tests/golden/; it writes new inputs
# only into the work corpus, DIR/corpus (default build-fuzz/fuzz-work/TARGET),
# which is kept between runs, so that a second run goes on where the first
# stopped. --fresh empties it first. The committed files are never written.
#
# Options: --no-build uses build-fuzz as it is (default: configure it with
# clang and build the target); --fork N runs N fuzzing processes (libFuzzer's
# -fork) instead of one. Environment: FUZZ_BUILD_DIR (default build-fuzz),
# JOBS (build parallelism, default nproc), FUZZ_TIMEOUT (seconds one input
# may take, default 10: libFuzzer measures wall-clock time, so a fuzzer run
# at a low priority beside a build needs more, or it stops on a "timeout"
# that was only a wait for the CPU).
#
# Prints a summary line per target (executions, rate, coverage, corpus).
# Exit status: 0 every run clean; 1 a finding (a crash, a sanitizer report, a
# leak, a timeout or an out-of-memory: the input is in DIR/artifacts/, the
# log in DIR/fuzz.log; reproduce with build-fuzz/tests/fuzz/fuzz_TARGET FILE);
# 2 usage or build failure.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fuzz_build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${JOBS:-$(nproc)}
timeout=${FUZZ_TIMEOUT:-10}
[[ $timeout =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: FUZZ_TIMEOUT: '$timeout' is not a whole number of seconds above 0" >&2; exit 2; }
targets=(gltf_loader orientation_spec scenario png)

usage() {
  sed -n '2,29p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

# Largest input per target: a small glTF or PNG fits in 64 KiB; a spec is a
# line; a scenario file with overrides is a few KiB.
max_len_of() {
  case $1 in
    gltf_loader|png) echo 65536 ;;
    orientation_spec) echo 512 ;;
    scenario) echo 16384 ;;
  esac
}

[[ ${1:-} == --list ]] && { printf '%s\n' "${targets[@]}"; exit 0; }
[[ $# -ge 2 ]] || usage
target=$1
seconds=$2
shift 2
[[ $seconds =~ ^[0-9]+$ && $seconds -gt 0 ]] || { echo "fuzz.sh: SECONDS: '$seconds' is not a whole number of seconds above 0" >&2; exit 2; }
work_base=""
fresh=0
build=1
fork=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --work) [[ $# -ge 2 ]] || usage; work_base=$2; shift 2 ;;
    --fresh) fresh=1; shift ;;
    --no-build) build=0; shift ;;
    --fork) [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --fork: needs a whole number above 0" >&2; exit 2; }
            fork=$2; shift 2 ;;
    *) echo "fuzz.sh: unknown option '$1'" >&2; usage ;;
  esac
done
if [[ $target == all ]]; then
  run_targets=("${targets[@]}")
else
  [[ " ${targets[*]} " == *" $target "* ]] || { echo "fuzz.sh: unknown target '$target' (one of: ${targets[*]}, all)" >&2; exit 2; }
  run_targets=("$target")
fi
[[ -n $work_base && ${#run_targets[@]} -gt 1 ]] && work_base_is_parent=1 || work_base_is_parent=0

if [[ $build -eq 1 ]]; then
  for tool in clang clang++ cmake ninja; do
    command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool is not installed (tools/setup.sh installs it)" >&2; exit 2; }
  done
  cmake -S "$root" -B "$fuzz_build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo --no-warn-unused-cli -DATTITUDE_FUZZ=ON \
    -DATTITUDE_BUILD_BENCHMARKS=OFF -DATTITUDE_BUILD_TESTS=ON >/dev/null || { echo "fuzz.sh: configuring $fuzz_build failed" >&2; exit 2; }
  build_targets=()
  for t in "${run_targets[@]}"; do build_targets+=("fuzz_$t"); done
  cmake --build "$fuzz_build" -j "$jobs" --target "${build_targets[@]}" || { echo "fuzz.sh: building failed" >&2; exit 2; }
fi

status=0
for t in "${run_targets[@]}"; do
  fuzzer=$fuzz_build/tests/fuzz/fuzz_$t
  [[ -x $fuzzer ]] || { echo "fuzz.sh: $fuzzer is not built (leave out --no-build)" >&2; exit 2; }
  if [[ -z $work_base ]]; then work=$fuzz_build/fuzz-work/$t
  elif [[ $work_base_is_parent -eq 1 ]]; then work=$work_base/$t
  else work=$work_base; fi
  [[ $fresh -eq 1 ]] && rm -rf "$work/corpus"
  mkdir -p "$work/corpus" "$work/artifacts"
  rm -f "$work"/artifacts/*
  corpora=("$work/corpus" "$root/tests/fuzz/corpus/$t")
  [[ -d $root/tests/fuzz/found/$t ]] && corpora=("$work/corpus" "$root/tests/fuzz/found/$t" "$root/tests/fuzz/corpus/$t")
  if [[ $t == scenario ]]; then
    # The shipped presets and the golden suite's scenarios: real files
    # reach every section the parser has.
    rm -rf "$work/scenario-files" && mkdir -p "$work/scenario-files"
    for f in "$root"/assets/scenarios/*.json "$root"/tests/golden/*.json; do
      cp "$f" "$work/scenario-files/$(basename "$(dirname "$f")")-$(basename "$f")"
    done
    corpora+=("$work/scenario-files")
  fi
  before=$(find "$work/corpus" -type f | wc -l)
  printf '\n==== fuzz_%s: %s s, work corpus %s (%s inputs)\n' "$t" "$seconds" "$work/corpus" "$before"
  fork_args=()
  [[ $fork -gt 0 ]] && fork_args=(-fork="$fork" -ignore_crashes=0)
  started=$SECONDS
  set +e
  "$fuzzer" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 -max_len="$(max_len_of "$t")" \
    -dict="$root/tests/fuzz/$t.dict" -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
    "${fork_args[@]}" "${corpora[@]}" >"$work/fuzz.log" 2>&1
  fuzz_status=$?
  set -e
  elapsed=$((SECONDS - started))
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$work/fuzz.log" | tail -1)
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$work/fuzz.log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$work/fuzz.log" | tail -1 || true)
  [[ -z ${execs:-} ]] && execs=$(sed -nE 's/^#([0-9]+).*/\1/p' <<<"$last")
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$last")
  corp=$(sed -nE 's/.* corp: ([0-9]+\/[0-9]+[a-zA-Z]*).*/\1/p' <<<"$last")
  after=$(find "$work/corpus" -type f | wc -l)
  artifacts=$(find "$work/artifacts" -type f | wc -l)
  line="fuzz_$t: ${execs:-?} runs in $elapsed s (${rate:-?}/s), cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?}, work corpus $before -> $after inputs"
  if [[ $fuzz_status -eq 0 && $artifacts -eq 0 ]]; then
    echo "ok    $line"
  else
    status=1
    tail -n 40 "$work/fuzz.log"
    echo "FAIL  $line; exit $fuzz_status, $artifacts artifact(s) in $work/artifacts/, log $work/fuzz.log"
    grep -E '^==[0-9]+==ERROR|SUMMARY:|runtime error:|ALARM|out-of-memory|Test unit written' "$work/fuzz.log" | head -20 || true
  fi
done
exit $status
