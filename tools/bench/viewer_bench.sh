#!/usr/bin/env bash
# Viewer benchmark: the default scenario playing under Xvfb with the panels
# open (the plots too), on OpenGL and Vulkan at 1600x900 and 1280x720, and the
# CPU an idle viewer uses. Prints figures, not pass/fail, with the issue's
# targets beside them; exits non-zero only when a run fails.
#
#   tools/bench/viewer_bench.sh [ATTITUDE]      default: build/attitude
#
#   FRAMES=300    frames timed per run (after the two start-up frames)
#   IDLE_S=20     seconds the idle viewer is watched in /proc
#   PRESSES=40    key presses timed per backend, input to screen
#
# What it measures (tools/bench/README.md, "Viewer benchmark"):
#   1. attitude view --play --open plots --no-vsync --exit-after-frames N
#      --print-frame-times: the viewer's own median and 95th-percentile frame
#      time (input, panels, plan, draw, present), per backend and size, with
#      the moving picture at 1 sample (the default) and at the scenario's 4;
#   2. input to screen (tools/bench/input_latency.py): PRESSES=40 key presses
#      sent by xdotool while the viewer plays at 1600x900, each until the
#      frame that took it is presented (CLOCK_MONOTONIC on both sides);
#   3. the same viewer paused and untouched: utime + stime ticks from
#      /proc/PID/stat over IDLE_S seconds, as a share of one core.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_arg=${1:-build/attitude}
FRAMES=${FRAMES:-300}
IDLE_S=${IDLE_S:-20}
if [ -x "$bin_arg" ]; then att=$(cd "$(dirname "$bin_arg")" && pwd)/$(basename "$bin_arg")
elif [ -x "$repo/$bin_arg" ]; then att=$repo/$bin_arg
else echo "viewer_bench: error: $bin_arg: no such executable (build it first)" >&2; exit 2
fi
command -v xvfb-run >/dev/null || { echo "viewer_bench: error: xvfb-run is needed (apt-get install xvfb)" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/viewer_bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

echo "== attitude view benchmark ($(date -u +%Y-%m-%dT%H:%M:%SZ)) =="
echo "machine:  $(nproc) CPUs, $(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'); load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "Mesa:     $(dpkg-query -W -f='${Version}' libgl1-mesa-dri 2>/dev/null || echo unknown); $FRAMES frames a run, panels and plots open, playing, no vsync"
echo
printf '%-8s %-10s %-9s %10s %10s   %s\n' backend size moving median p95 "target: median <= 33 ms (30 fps)"
# Two runs a backend and size, one after the other: the default (a moving
# picture at 1 sample, --moving-samples 1) and every frame at the scenario's
# 4 samples (--moving-samples 4), so the two figures share the machine's state.
for size in 1600x900 1280x720; do
  for backend in gl vulkan; do
    for moving in 1 4; do
      log=$work/$backend-$size-$moving.log
      if ! xvfb-run -a -s "-screen 0 ${size}x24" "$att" view --backend "$backend" --size "$size" --play --open plots \
           --no-vsync --moving-samples "$moving" --exit-after-frames $((FRAMES + 2)) --print-frame-times >"$log" 2>&1; then
        echo "viewer_bench: error: the $backend viewer at $size failed:" >&2; tail -5 "$log" >&2; exit 1
      fi
      line=$(grep 'frame times over' "$log" || true)
      [ -n "$line" ] || { echo "viewer_bench: error: no frame times in $log" >&2; cat "$log" >&2; exit 1; }
      # Every timed frame must have moved (started playing): else the figure is a still viewer's.
      grep -q "samples per pixel of those frames: $moving in $FRAMES\$" "$log" ||
        { echo "viewer_bench: error: not every frame was a moving one at $moving samples:" >&2; grep 'samples per pixel' "$log" >&2; exit 1; }
      median=$(sed -E 's/.*median ([0-9.]+) ms.*/\1/' <<<"$line")
      p95=$(sed -E 's/.*p95 ([0-9.]+) ms.*/\1/' <<<"$line")
      verdict=$(awk -v m="$median" 'BEGIN { print (m <= 33 ? "met" : "not met") }')
      printf '%-8s %-10s %-9s %8s ms %8s ms   %s\n' "$backend" "$size" "$moving spp" "$median" "$p95" "$verdict"
      # How each backend's window showed its frames (Vulkan: a swapchain or X11 shared memory).
      drawn=$(grep -m1 'attitude view: drawn by' "$log" | sed 's/^attitude view: //' || true)
      grep -qxF -- "$backend: $drawn" "$work/drawn" 2>/dev/null || echo "$backend: $drawn" >>"$work/drawn"
    done
  done
done
sed 's/^/  /' "$work/drawn"

# Input to screen: key presses sent by xdotool while the viewer plays at
# 1600x900 (the default samples), until the frame that took each is presented.
for backend in gl vulkan; do
  if ! xvfb-run -a -s "-screen 0 1600x900x24" python3 "$repo/tools/bench/input_latency.py" --attitude "$att" \
       --backend "$backend" --size 1600x900 --presses "${PRESSES:-40}"; then
    echo "viewer_bench: error: the input latency run on $backend failed" >&2; exit 1
  fi
done

echo
# Idle: paused, nothing moving; the viewer should wait for input.
for backend in gl vulkan; do
  log=$work/idle-$backend.log
  share=$(xvfb-run -a -s "-screen 0 1600x900x24" bash -c '
    "$1" view --backend "$2" --size 1600x900 --open plots >"$3" 2>&1 & pid=$!
    for _ in $(seq 300); do grep -q "first frame" "$3" && break; sleep 0.1; done
    sleep 3
    ticks() { awk "{ print \$14 + \$15 }" /proc/$pid/stat; }
    a=$(ticks); sleep "$4"; b=$(ticks)
    kill $pid; wait $pid 2>/dev/null
    awk -v a="$a" -v b="$b" -v s="$4" -v hz="$(getconf CLK_TCK)" "BEGIN { printf \"%.2f %d\", 100 * (b - a) / hz / s, b - a }"' \
    _ "$att" "$backend" "$log" "$IDLE_S")
  read -r percent ticks <<<"$share"
  verdict=$(awk -v p="$percent" 'BEGIN { print (p < 2 ? "met" : "not met") }')
  echo "idle, $backend, 1600x900: $percent % of a core ($ticks ticks in ${IDLE_S} s)   target: under 2 %: $verdict"
done
