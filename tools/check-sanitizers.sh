#!/usr/bin/env bash
# The loader under the sanitizers, and every parser of untrusted input under the fuzzer.
#
#   1. configure $BUILD_DIR (default build-asan) with clang and
#      -DATTITUDE_SANITIZE=ON (AddressSanitizer + UndefinedBehaviorSanitizer,
#      no recovery), build the model tests and the attitude binary, and run
#      `ctest -L model` with leak detection on; then, where xvfb-run and
#      xdotool are installed, open and close `attitude view` under
#      LeakSanitizer (tests/viewer/lsan.supp);
#   2. configure $FUZZ_BUILD_DIR (default build-fuzz) with -DATTITUDE_FUZZ=ON,
#      build every target of tests/fuzz/ (the glTF loader, orientation
#      specs, scenario files with --set overrides, PNGs read back) and run
#      each for $FUZZ_SECONDS (default 60) through tools/fuzz.sh: on its
#      committed seeds and the inputs earlier runs found (replayed first),
#      into a fresh work corpus (the committed files stay as they are),
#      failing on any crash, sanitizer report, broken property, leak, timeout
#      (-timeout=10) or memory blow-up (-rss_limit_mb=2048);
#   3. print a summary. Exit status 0 only if every step passed.
#
# Both steps always run, so that one report covers both. Environment:
#   BUILD_DIR, FUZZ_BUILD_DIR, FUZZ_SECONDS, JOBS (default: nproc),
#   KEEP_FUZZ_WORK=1 (keep the corpus copy, crash artifacts and log),
#   SANITIZE_WERROR (default OFF: these builds judge what the code does at run
#   time; warnings as errors are the regular builds' job, and clang finds
#   warnings there that g++ does not).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build-asan}
fuzz_build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
fuzz_seconds=${FUZZ_SECONDS:-60}
jobs=${JOBS:-$(nproc)}
werror=${SANITIZE_WERROR:-OFF}
started=$SECONDS

for tool in clang clang++ cmake ninja ctest; do
  command -v "$tool" >/dev/null || { echo "check-sanitizers: $tool is not installed" >&2; exit 2; }
done

summary=()
failed=0
note() { summary+=("$1"); }
fail() { summary+=("FAIL  $1"); failed=1; }
pass() { summary+=("ok    $1"); }
banner() { printf '\n==== %s\n' "$1"; }

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# ---- 1. AddressSanitizer + UBSan: the model tests --------------------------------
banner "1/2 sanitizers: configure and build $build"
t0=$SECONDS
if cmake -S "$root" -B "$build" -G Ninja \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo --no-warn-unused-cli \
      -DATTITUDE_WERROR="$werror" -DATTITUDE_SANITIZE=ON -DATTITUDE_BUILD_BENCHMARKS=OFF -DATTITUDE_BUILD_TESTS=ON >/dev/null &&
   cmake --build "$build" -j "$jobs" --target attitude_model_tests attitude_model_memory_tests attitude; then
  pass "sanitizer build ($((SECONDS - t0)) s)"
  banner "1/2 sanitizers: ctest -L model"
  t0=$SECONDS
  set +e
  (cd "$build" && ctest -L model --output-on-failure -j "$jobs" --timeout 300) >"$build/ctest-model.log" 2>&1
  ctest_status=$?
  set -e
  tail -n 40 "$build/ctest-model.log"
  log="$build/Testing/Temporary/LastTest.log"
  reports=0
  if [[ -f $log ]]; then
    reports=$(grep -cE 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:' "$log" || true)
  fi
  counts=$(grep -E '^[0-9]+% tests passed' "$build/ctest-model.log" || echo "no ctest summary")
  if [[ $reports -gt 0 ]]; then
    fail "sanitizer reports in ctest -L model: $reports (see $log)"
    grep -E 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:' "$log" | sort | uniq -c | head -20 || true
  else
    pass "no sanitizer report in ctest -L model"
  fi
  if [[ $ctest_status -ne 0 ]]; then
    fail "ctest -L model: $counts ($((SECONDS - t0)) s)"
    note "      failed: $(grep -E '^\s+[0-9]+ - ' "$build/ctest-model.log" | sed -E 's/^\s+[0-9]+ - //; s/ +#.*//; s/ \(Failed\)//' | tr '\n' ' ')"
  else
    pass "ctest -L model: $counts ($((SECONDS - t0)) s)"
  fi

  # The viewer under LeakSanitizer: start `attitude view` (OpenGL) in Xvfb,
  # wait for its first frame, close the window (WM_DELETE_WINDOW) and expect
  # exit 0 with no sanitizer report. Leaks allocated inside Mesa, LLVM, X11
  # and the Vulkan loader are suppressed (tests/viewer/lsan.supp says why for
  # each); any other, one with a frame in attitude's code, fails.
  if command -v xvfb-run >/dev/null && command -v xdotool >/dev/null; then
    banner "1/2 sanitizers: the viewer's window close under LeakSanitizer"
    t0=$SECONDS
    # Mesa unloads its driver at exit, before LeakSanitizer looks: its
    # stacks would be "<unknown module>" and what its globals still held
    # would look leaked. A dlclose that keeps libraries loaded (test only).
    keep_libraries=$build/lsan_keep_libraries.so
    clang -shared -fPIC -O1 -o "$keep_libraries" "$root/tests/viewer/lsan_keep_libraries.c"
    set +e
    LD_PRELOAD="$keep_libraries" LSAN_OPTIONS="suppressions=$root/tests/viewer/lsan.supp:print_suppressions=0" \
      xvfb-run -a -s "-screen 0 1600x1000x24" python3 "$root/tests/viewer/xvfb_viewer.py" \
      --attitude "$build/attitude" --backend gl --case session --only window_close --timeout 240 \
      >"$build/viewer-leaks.log" 2>&1
    viewer_status=$?
    set -e
    tail -n 30 "$build/viewer-leaks.log"
    if [[ $viewer_status -eq 0 ]]; then
      pass "viewer window close: exit 0, no leak outside the suppressed libraries ($((SECONDS - t0)) s)"
    else
      fail "viewer window close under LeakSanitizer (see $build/viewer-leaks.log)"
    fi
  else
    note "skip  viewer leak check: xvfb-run or xdotool not installed"
  fi
else
  fail "sanitizer configure or build ($((SECONDS - t0)) s)"
fi

# ---- 2. libFuzzer ------------------------------------------------------------------
banner "2/2 fuzzer: configure and build $fuzz_build"
t0=$SECONDS
if cmake -S "$root" -B "$fuzz_build" -G Ninja \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo --no-warn-unused-cli \
      -DATTITUDE_WERROR="$werror" -DATTITUDE_FUZZ=ON -DATTITUDE_BUILD_BENCHMARKS=OFF -DATTITUDE_BUILD_TESTS=ON >/dev/null &&
   cmake --build "$fuzz_build" -j "$jobs" --target fuzz_targets; then
  pass "fuzzer build ($((SECONDS - t0)) s)"
  # Each target on a fresh work corpus of its own (tools/fuzz.sh reads the
  # committed seeds and found inputs and never writes them).
  work=$(mktemp -d "${TMPDIR:-/tmp}/attitude-fuzz.XXXXXX")
  [[ ${KEEP_FUZZ_WORK:-0} == 1 ]] || trap 'rm -rf "$work"' EXIT
  for target in $("$root/tools/fuzz.sh" --list); do
    banner "2/2 fuzzer: fuzz_$target for $fuzz_seconds s"
    set +e
    FUZZ_BUILD_DIR="$fuzz_build" "$root/tools/fuzz.sh" "$target" "$fuzz_seconds" --no-build --work "$work/$target" \
      >"$work/$target.out" 2>&1
    fuzz_status=$?
    set -e
    tail -n 25 "$work/$target.out"
    line=$( (grep -E '^(ok|FAIL) +fuzz_' "$work/$target.out" || true) | tail -1 | sed -E 's/^(ok|FAIL) +//')
    if [[ $fuzz_status -eq 0 ]]; then
      pass "${line:-fuzz_$target}"
    else
      fail "${line:-fuzz_$target: tools/fuzz.sh exited $fuzz_status}"
      if [[ ${KEEP_FUZZ_WORK:-0} != 1 ]]; then
        keep=$fuzz_build/fuzz-artifacts/$target
        mkdir -p "$keep"
        cp "$work/$target"/artifacts/* "$work/$target/fuzz.log" "$keep/" 2>/dev/null || true
        note "      artifacts and log kept in $keep"
      fi
    fi
  done
else
  fail "fuzzer configure or build ($((SECONDS - t0)) s)"
fi

# ---- summary -----------------------------------------------------------------------
banner "summary ($((SECONDS - started)) s)"
printf '%s\n' "${summary[@]}"
if [[ $failed -ne 0 ]]; then
  echo "check-sanitizers: FAILED"
  exit 1
fi
echo "check-sanitizers: all passed"
