#!/usr/bin/env bash
# Shot benchmark: wall times of `attitude shot`, with F3D rendering the same
# model beside it. Prints figures, not pass/fail; it exits non-zero only when a
# command it times fails.
#
#   tools/bench/shot_bench.sh [ATTITUDE]      default: build/attitude
#
#   RUNS=7        timed runs of each command (the median is what counts)
#   SEQ_RUNS=N    timed runs of the 120-frame sequence (default: RUNS)
#   NO_INSTALL=1  do not apt-get install missing tools (f3d, hyperfine, xvfb)
#   HYPERFINE=0   time with date +%s.%N even where hyperfine is installed
#   KEEP=1        keep the scratch folder with the PNGs
#
# What it measures (tools/bench/README.md, "Shot benchmark"):
#   1. attitude shot -o OUT.png --size 1280x720   (the five-method row), on
#      OpenGL and on Vulkan (--backend vulkan), with the page faults of one run
#   2. attitude shot --frames 120 --layout row --size 1280x720   (120 PNGs,
#      both backends),
#      and --frames 2, to take the start-up out; a small probe built from
#      attitude's own src/render/image.cpp times PNG encoding+writing of the
#      same 120 frames on one thread.
#   2b. the same 120 frames as one .mp4, .webm, .gif and .apng (and .mp4 on Vulkan)
#   3. f3d --output=OUT.png --resolution=1280,720 assets/aircraft.glb under
#      one Xvfb server started for all its runs (and, for reference, under
#      xvfb-run started afresh for every run).
# F3D 1.3.1 has no offscreen mode; without an X display it crashes, so it gets
# an Xvfb. It installs f3d, hyperfine and xvfb with apt-get when they are
# missing (sudo when not root); without hyperfine it times with date +%s.%N.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_arg=${1:-build/attitude}
RUNS=${RUNS:-7}
SEQ_RUNS=${SEQ_RUNS:-$RUNS}
W=1280 H=720 FRAMES=120

case "$RUNS$SEQ_RUNS" in *[!0-9]*) echo "shot_bench: RUNS and SEQ_RUNS must be whole numbers" >&2; exit 2 ;; esac
[ "$RUNS" -ge 1 ] && [ "$SEQ_RUNS" -ge 1 ] || { echo "shot_bench: RUNS and SEQ_RUNS must be at least 1" >&2; exit 2; }

# The binary may be relative to the caller's folder or to the repository.
if [ -x "$bin_arg" ]; then bin_src=$(cd "$(dirname "$bin_arg")" && pwd)/$(basename "$bin_arg")
elif [ -x "$repo/$bin_arg" ]; then bin_src=$repo/$bin_arg
else echo "shot_bench: error: $bin_arg: no such executable (build it first: cmake --build build)" >&2; exit 2
fi

command -v python3 >/dev/null || { echo "shot_bench: error: python3 is needed" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/shot_bench.XXXXXX")
xvfb_pid=""
cleanup() {
  if [ -n "$xvfb_pid" ]; then kill "$xvfb_pid" 2>/dev/null || true; wait "$xvfb_pid" 2>/dev/null || true; fi
  if [ "${KEEP:-0}" = 1 ]; then echo "scratch folder kept: $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

# A copy of the binary, so that a rebuild during the run cannot change what is
# timed (its assets and shaders do not depend on where it lives).
cp "$bin_src" "$work/attitude"
att=$work/attitude
cd "$repo"   # assets/aircraft.glb below is relative to the repository

# --- tools ------------------------------------------------------------------
if [ "$(id -u)" -eq 0 ]; then as_root=(); elif command -v sudo >/dev/null; then as_root=(sudo); else as_root=(none); fi
apt_updated=0
install_note=()
need() {  # need COMMAND PACKAGE: install PACKAGE when COMMAND is missing
  command -v "$1" >/dev/null && return 0
  if [ "${NO_INSTALL:-0}" = 1 ] || [ "${as_root[0]:-}" = none ] || ! command -v apt-get >/dev/null; then
    install_note+=("$2: missing, not installed"); return 1
  fi
  echo "shot_bench: installing $2 (apt-get) ..." >&2
  if [ "$apt_updated" = 0 ]; then "${as_root[@]}" apt-get update -qq >&2 || true; apt_updated=1; fi
  if DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq "$2" >"$work/apt-$2.log" 2>&1 && command -v "$1" >/dev/null; then
    install_note+=("$2: installed by this script"); return 0
  fi
  install_note+=("$2: apt-get install failed (see below)"); tail -3 "$work/apt-$2.log" >&2; return 1
}
have_hyperfine=0
if [ "${HYPERFINE:-1}" != 0 ] && need hyperfine hyperfine; then have_hyperfine=1; fi
have_f3d=0; need f3d f3d && need Xvfb xvfb && need xvfb-run xvfb && have_f3d=1

# --- timing -----------------------------------------------------------------
# measure NAME RUNS WARMUP CMD...: sets MED MIN MAX (wall seconds) and, with
# hyperfine, CPU (mean user+sys seconds, all threads); keeps the times in
# $work/NAME.times.
measure() {
  local name=$1 runs=$2 warm=$3; shift 3
  if [ "$have_hyperfine" = 1 ]; then
    local cmd; cmd=$(printf '%q ' "$@")
    hyperfine -N --style none --runs "$runs" --warmup "$warm" --export-json "$work/$name.json" "$cmd" >/dev/null
    python3 -c 'import json,sys; [print(t) for t in json.load(open(sys.argv[1]))["results"][0]["times"]]' \
      "$work/$name.json" >"$work/$name.times"
    CPU=$(python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["results"][0]; print("%.3f" % (r["user"] + r["system"]))' "$work/$name.json")
  else
    local i t0 t1
    CPU=""
    for ((i = 0; i < warm; i++)); do "$@" >/dev/null 2>&1; done
    : >"$work/$name.times"
    for ((i = 0; i < runs; i++)); do
      t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N)
      awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f\n", b - a }' >>"$work/$name.times"
    done
  fi
  read -r MED MIN MAX < <(sort -g "$work/$name.times" | awk '
    { t[NR] = $1 } END { m = NR % 2 ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2
                         printf "%.4f %.4f %.4f\n", m, t[1], t[NR] }')
}
calc() { awk "BEGIN { printf \"$1\n\", $2 }"; }   # calc FORMAT EXPR
png_size() { python3 -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); print("%dx%d" % struct.unpack(">II", d[16:24]) if d[:8]==b"\x89PNG\r\n\x1a\n" else "not-a-png")' "$1"; }
loadavg() { cut -d' ' -f1-3 /proc/loadavg; }
# faults CMD...: minor page faults of one run of CMD, from wait4's rusage of
# that one child (posix_spawn: no copy of python's own pages is counted)
faults() {
  python3 -c 'import os, sys
pid = os.posix_spawnp(sys.argv[1], sys.argv[1:], os.environ, file_actions=[(os.POSIX_SPAWN_OPEN, 1, "/dev/null", os.O_WRONLY, 0)])
_, status, usage = os.wait4(pid, 0)
sys.exit("shot_bench: error: " + " ".join(sys.argv[1:]) + " failed") if os.waitstatus_to_exitcode(status) else print(usage.ru_minflt)' "$@"
}

load_before=$(loadavg)

# --- 1. one shot --------------------------------------------------------------
shot_line=$("$att" shot -o "$work/shot.png" --size ${W}x$H)
[ "$(png_size "$work/shot.png")" = ${W}x$H ] || { echo "shot_bench: error: attitude shot did not write a ${W}x$H PNG" >&2; exit 1; }
measure shot "$RUNS" 1 "$att" shot --quiet -o "$work/shot.png" --size ${W}x$H
shot_med=$MED shot_min=$MIN shot_max=$MAX shot_cpu=$CPU
shot_faults=$(faults "$att" shot --quiet -o "$work/shot.png" --size ${W}x$H)
# The same on Vulkan (lavapipe).
vk_line=$("$att" shot --backend vulkan -o "$work/vk.png" --size ${W}x$H)
measure vkshot "$RUNS" 1 "$att" shot --backend vulkan --quiet -o "$work/vk.png" --size ${W}x$H
vk_med=$MED vk_min=$MIN vk_max=$MAX vk_cpu=$CPU
vk_faults=$(faults "$att" shot --backend vulkan --quiet -o "$work/vk.png" --size ${W}x$H)

# --- 3. F3D, right after, so that the ratio compares like with like ----------
f3d_note=""
if [ "$have_f3d" = 1 ]; then
  # One Xvfb for all timed runs: the times are F3D's own.
  Xvfb -displayfd 3 -screen 0 1920x1080x24 -nolisten tcp 3>"$work/xdisplay" >"$work/xvfb.log" 2>&1 &
  xvfb_pid=$!
  for _ in $(seq 100); do [ -s "$work/xdisplay" ] && break; sleep 0.1; done
  if [ -s "$work/xdisplay" ]; then
    export DISPLAY=:$(head -n1 "$work/xdisplay")
    f3d_cmd=(f3d --quiet --output="$work/f3d.png" --resolution=$W,$H assets/aircraft.glb)
    if "${f3d_cmd[@]}" >"$work/f3d.log" 2>&1 && [ "$(png_size "$work/f3d.png")" = ${W}x$H ]; then
      measure f3d "$RUNS" 1 "${f3d_cmd[@]}"
      f3d_med=$MED f3d_min=$MIN f3d_max=$MAX f3d_cpu=$CPU
      # For reference: a fresh Xvfb for each run, as `xvfb-run -a f3d ...` does.
      measure f3d_xvfbrun "$RUNS" 1 env -u DISPLAY xvfb-run -a "${f3d_cmd[@]}"
      f3dx_med=$MED f3dx_min=$MIN f3dx_max=$MAX
    else
      have_f3d=0 f3d_note="f3d failed under Xvfb: $(tail -n2 "$work/f3d.log" | tr '\n' ' ')"
    fi
    unset DISPLAY
  else
    have_f3d=0 f3d_note="Xvfb did not start: $(tail -n2 "$work/xvfb.log" | tr '\n' ' ')"
  fi
  kill "$xvfb_pid" 2>/dev/null || true; wait "$xvfb_pid" 2>/dev/null || true; xvfb_pid=""
else
  f3d_note="f3d or Xvfb not available (${install_note[*]:-})"
fi

# --- 1b. one 3840x2160 shot (issue 12: under 1.5 s) ------------------------------
measure k4 "$RUNS" 1 "$att" shot --quiet -o "$work/k4.png" --size 3840x2160
k4_med=$MED k4_min=$MIN k4_max=$MAX
measure vkk4 "$RUNS" 1 "$att" shot --backend vulkan --quiet -o "$work/vkk4.png" --size 3840x2160
vkk4_med=$MED vkk4_min=$MIN vkk4_max=$MAX

# --- 2. sequences -------------------------------------------------------------
mkdir -p "$work/seq" "$work/two"
measure two "$RUNS" 1 "$att" shot --quiet -o "$work/two/seq.png" --frames 2 --layout row --size ${W}x$H
two_med=$MED two_min=$MIN two_max=$MAX
measure seq "$SEQ_RUNS" 0 "$att" shot --quiet -o "$work/seq/seq.png" --frames $FRAMES --layout row --size ${W}x$H
seq_med=$MED seq_min=$MIN seq_max=$MAX seq_cpu=$CPU
nseq=$(find "$work/seq" -name 'seq-*.png' | wc -l)
[ "$nseq" -eq $FRAMES ] || { echo "shot_bench: error: the sequence wrote $nseq PNGs, not $FRAMES" >&2; exit 1; }
mkdir -p "$work/vkseq"
measure vkseq "$SEQ_RUNS" 0 "$att" shot --backend vulkan --quiet -o "$work/vkseq/seq.png" --frames $FRAMES --layout row --size ${W}x$H
vkseq_med=$MED vkseq_min=$MIN vkseq_max=$MAX vkseq_cpu=$CPU
# The same 120 frames as one animated file of each kind (media/animation.hpp),
# OpenGL, and .mp4 on Vulkan too.
declare -A anim_med anim_min anim_max anim_bytes
for kind in mp4 webm gif apng vk.mp4; do
  backend=(); [ "$kind" = vk.mp4 ] && backend=(--backend vulkan)
  measure "anim-$kind" "$SEQ_RUNS" 0 "$att" shot "${backend[@]}" --quiet -o "$work/clip.$kind" --frames $FRAMES --layout row --size ${W}x$H
  anim_med[$kind]=$MED anim_min[$kind]=$MIN anim_max[$kind]=$MAX anim_bytes[$kind]=$(stat -c %s "$work/clip.$kind")
done

# PNG cost: encode (render::encode_png, src/render/image.cpp compiled into the
# probe) and write + rename each of the 120 frames the sequence wrote, timed
# in-process on one thread. attitude itself does this on a worker thread
# while the next frame renders, so the sequence's wall time hides most of it.
png_ms=""
png_note="no PNG probe (needs c++, zlib.h and /usr/include/stb/stb_image.h)"
if command -v c++ >/dev/null && [ -f /usr/include/stb/stb_image.h ] && [ -f /usr/include/zlib.h ]; then
  cat >"$work/png_probe.cpp" <<'EOF2'
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>
#include "render/image.hpp"
int main(int argc, char** argv) {  // png_probe OUTDIR FRAME.png...: prints "encode_ms write_ms" per frame
    for (int i = 2; i < argc; ++i) {
        int w, h, n;
        unsigned char* px = stbi_load(argv[i], &w, &h, &n, 4);
        if (!px) return 1;
        attitude::render::Image image{w, h, std::vector<std::uint8_t>(px, px + std::size_t(w) * h * 4)};
        stbi_image_free(px);
        using clk = std::chrono::steady_clock;
        auto t0 = clk::now();
        auto png = attitude::render::encode_png(image);
        if (!png) return 1;
        auto t1 = clk::now();
        std::string path = std::string(argv[1]) + "/probe.png", tmp = path + ".tmp";
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f || std::fwrite(png->data(), 1, png->size(), f) != png->size() || std::fclose(f) != 0) return 1;
        if (std::rename(tmp.c_str(), path.c_str()) != 0) return 1;
        auto t2 = clk::now();
        std::printf("%.4f %.4f\n", std::chrono::duration<double, std::milli>(t1 - t0).count(),
                    std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
}
EOF2
  if c++ -std=c++20 -O2 -I"$repo/src" -o "$work/png_probe" "$work/png_probe.cpp" "$repo/src/render/image.cpp" -lz 2>"$work/png_probe.log"; then
    mkdir -p "$work/probe"
    "$work/png_probe" "$work/probe" "$work"/seq/seq-*.png >"$work/png.times"
    read -r png_ms enc_ms wr_ms < <(awk '{ e += $1; w += $2 } END { printf "%.2f %.2f %.2f\n", (e + w) / NR, e / NR, w / NR }' "$work/png.times")
    png_note="probe: src/render/image.cpp compiled with c++ -O2, the 120 frames above re-encoded in-process on one thread"
  fi
fi

load_after=$(loadavg)

# --- figures ------------------------------------------------------------------
# Sequence: end to end; then the 118 frames beyond the --frames 2 run, which
# takes out start-up (context, model, shaders, first frames); then those
# frames less the probe's PNG cost.
seq_fps=$(calc %.2f "$FRAMES / $seq_med")
vkseq_fps=$(calc %.2f "$FRAMES / $vkseq_med")
frame_ms=$(calc %.2f "($seq_med - $two_med) / ($FRAMES - 2) * 1000")
startup_s=$(calc %.3f "$two_med - 2 * $frame_ms / 1000")
steady_fps=$(calc %.2f "1000 / $frame_ms")

mesa=$(dpkg-query -W -f='${Version}' libgl1-mesa-dri 2>/dev/null || true)
renderer=$(sed -n 's/.*(\([0-9]*x[0-9]*\), \(.*\))$/\2/p' <<<"$shot_line")
vk_renderer=$(sed -n 's/.*(\([0-9]*x[0-9]*\), \(.*\))$/\2/p' <<<"$vk_line")
gl_context=${renderer##*, }
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$(dirname "$bin_src")/CMakeCache.txt" 2>/dev/null || true)
timer=$([ "$have_hyperfine" = 1 ] && hyperfine --version || echo "date +%s.%N (hyperfine not used)")

echo "== attitude shot benchmark ($(date -u +%Y-%m-%dT%H:%M:%SZ)) =="
echo "machine:   $(nproc) CPUs, $(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') ($(grep -m1 '^cpu MHz' /proc/cpuinfo | awk '{ printf "%.0f MHz", $NF }')), $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo)"
echo "load avg:  $load_before (before)  $load_after (after)"
echo "Mesa:      ${mesa:-unknown (no dpkg)}; attitude: $renderer; $vk_renderer"
echo "attitude:  $bin_src (${build_type:-build type unknown})"
echo "timer:     $timer; $RUNS runs each (sequence: $SEQ_RUNS), 1 warm-up run (sequence: none)"
echo "           wall times; CPU = mean user+sys of the process, all its threads (hyperfine only)"
for n in "${install_note[@]}"; do echo "tools:     $n"; done
echo
echo "1. one shot, five-method row, ${W}x$H:  attitude shot -o OUT.png --size ${W}x$H"
printf '   median %.3f s   (min %.3f, max %.3f)%s   %s page faults\n' "$shot_med" "$shot_min" "$shot_max" "${shot_cpu:+   CPU $shot_cpu s}" "$shot_faults"
echo "   Vulkan (--backend vulkan):"
printf '   median %.3f s   (min %.3f, max %.3f)%s   %s page faults\n' "$vk_med" "$vk_min" "$vk_max" "${vk_cpu:+   CPU $vk_cpu s}" "$vk_faults"
echo
echo "1b. one shot at 3840x2160:  attitude shot -o OUT.png --size 3840x2160"
printf '   OpenGL median %.3f s (min %.3f, max %.3f); Vulkan median %.3f s (min %.3f, max %.3f)\n' \
  "$k4_med" "$k4_min" "$k4_max" "$vkk4_med" "$vkk4_min" "$vkk4_max"
echo
echo "2. sequence, $FRAMES frames, ${W}x$H row:  attitude shot -o DIR/seq.png --frames $FRAMES --layout row --size ${W}x$H"
printf '   median %.3f s   (min %.3f, max %.3f)%s\n' "$seq_med" "$seq_min" "$seq_max" "${seq_cpu:+   CPU $seq_cpu s}"
echo "   -> $seq_fps fps end to end (start-up and PNG writing included)"
printf '   Vulkan: median %.3f s   (min %.3f, max %.3f)%s  -> %s fps end to end\n' "$vkseq_med" "$vkseq_min" "$vkseq_max" "${vkseq_cpu:+   CPU $vkseq_cpu s}" "$vkseq_fps"
printf '   --frames 2: median %.3f s (min %.3f, max %.3f)\n' "$two_med" "$two_min" "$two_max"
echo "   per frame beyond start-up: $frame_ms ms = ($FRAMES-frame median - 2-frame median) / $((FRAMES - 2))  -> $steady_fps fps with PNG writing"
echo "   start-up (process, context, model, shaders): about $startup_s s"
if [ -n "$png_ms" ]; then
  echo "   PNG per frame: $png_ms ms (encode $enc_ms, write+rename $wr_ms; $png_note)"
  echo "   (attitude encodes frame i on a second thread while frame i+1 renders, so a frame costs about"
  echo "    the larger of render+readback and PNG writing, not their sum, when two CPUs are free)"
else
  echo "   PNG cost not separated: $png_note"
fi
echo
echo "2b. the same $FRAMES frames as one animated file:  attitude shot -o clip.KIND --frames $FRAMES --layout row --size ${W}x$H"
for kind in mp4 webm gif apng vk.mp4; do
  printf '   %-7s median %.3f s   (min %.3f, max %.3f)  -> %s fps end to end, %s KiB\n' "$kind" "${anim_med[$kind]}" \
    "${anim_min[$kind]}" "${anim_max[$kind]}" "$(calc %.2f "$FRAMES / ${anim_med[$kind]}")" "$((anim_bytes[$kind] / 1024))"
done
echo "   (vk.mp4: .mp4 on Vulkan; the rest on OpenGL)"
echo
echo "3. F3D $(f3d --version 2>/dev/null | sed -n 's/^Version: \(.*\)\.$/\1/p'), same model and size:  f3d --output=OUT.png --resolution=$W,$H assets/aircraft.glb"
if [ "$have_f3d" = 1 ]; then
  printf '   under one Xvfb for all runs:  median %.3f s   (min %.3f, max %.3f)%s\n' "$f3d_med" "$f3d_min" "$f3d_max" "${f3d_cpu:+   CPU $f3d_cpu s}"
  printf '   under xvfb-run for each run:  median %.3f s   (min %.3f, max %.3f)  (reference: includes starting Xvfb)\n' "$f3dx_med" "$f3dx_min" "$f3dx_max"
  ratio=$(calc %.2f "$shot_med / $f3d_med")
  vk_ratio=$(calc %.2f "$vk_med / $f3d_med")
  echo "   attitude/f3d (medians of this run): $ratio   (vs f3d under xvfb-run: $(calc %.2f "$shot_med / $f3dx_med")); Vulkan: $vk_ratio"
  echo "   note: F3D draws one view of the model; attitude draws five viewports (one per method) with overlays."
  echo "         F3D runs through Xvfb's GLX with the same Mesa llvmpipe; attitude's OpenGL context: $gl_context."
else
  echo "   not measured: $f3d_note"
fi
echo
echo "targets:"
if [ "$have_f3d" = 1 ]; then
  verdict=$(awk -v a="$shot_med" -v f="$f3d_med" 'BEGIN { print (a <= 0.25 * f ? "met" : "not met") }')
  echo "   one shot at most 1/4 of F3D's time, OpenGL: $verdict   (attitude/f3d = $ratio, target <= 0.25)"
  verdict=$(awk -v a="$vk_med" -v f="$f3d_med" 'BEGIN { print (a <= 0.25 * f ? "met" : "not met") }')
  echo "   one shot at most 1/4 of F3D's time, Vulkan: $verdict   (attitude/f3d = $vk_ratio, target <= 0.25)"
else
  echo "   one shot at most 1/4 of F3D's time: unknown (F3D not measured)"
fi
for backend in OpenGL Vulkan; do
  med=$([ "$backend" = OpenGL ] && echo "$k4_med" || echo "$vkk4_med")
  verdict=$(awk -v m="$med" 'BEGIN { print (m < 1.5 ? "met" : "not met") }')
  echo "   3840x2160 shot under 1.5 s, $backend: $verdict   ($(calc %.3f "$med") s)"
done
# Issue 12: a 120-frame PNG sequence at least 40 fps end to end on both backends.
verdict=$(awk -v f="$seq_fps" 'BEGIN { print (f >= 40 ? "met" : "not met") }')
echo "   sequence at least 40 fps, OpenGL: $verdict   ($seq_fps fps end to end; $steady_fps beyond start-up)"
verdict=$(awk -v f="$vkseq_fps" 'BEGIN { print (f >= 40 ? "met" : "not met") }')
echo "   sequence at least 40 fps, Vulkan: $verdict   ($vkseq_fps fps end to end)"
for kind in mp4 vk.mp4; do
  fps=$(calc %.2f "$FRAMES / ${anim_med[$kind]}")
  verdict=$(awk -v f="$fps" 'BEGIN { print (f >= 30 ? "met" : "not met") }')
  echo "   $kind at least 30 fps: $verdict   ($fps fps end to end)"
done
