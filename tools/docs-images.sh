#!/bin/bash
# Regenerates the README's images in docs/images/ from the build tree's
# program, so that they show what the program draws today:
#   comparison.png  attitude shot with no scenario (the five methods halfway
#                   between the gimbal-lock keys)
#   sequence.png    the sequence-loop preset (piecewise slerp against three
#                   curves through four keys)
#   viewer.png      attitude view at 1600x900 under Xvfb with the methods and
#                   plots panels open (--open), grabbed from the screen as
#                   a student sees it (needs xvfb-run and ImageMagick's import)
# Usage: tools/docs-images.sh [BUILD_DIR]   (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
attitude=$build/attitude
out=$here/docs/images
[ -x "$attitude" ] || { echo "docs-images: no $attitude; build first (tools/setup.sh)" >&2; exit 2; }
"$attitude" shot -o "$out/comparison.png"
"$attitude" shot --preset sequence-loop --size 1600x600 -o "$out/sequence.png"
if command -v xvfb-run >/dev/null && command -v import >/dev/null; then
  log=$(mktemp)
  xvfb-run -a -s "-screen 0 1600x900x24" bash -c '
    "$1" view --size 1600x900 --open methods,plots >"$2" 2>&1 & pid=$!
    for _ in $(seq 200); do grep -q "first frame" "$2" && break; sleep 0.1; done
    sleep 3   # the panels settle (ImGui lays out over a few frames)
    import -window root "$3.tmp.png" && mv "$3.tmp.png" "$3"
    kill $pid' _ "$attitude" "$log" "$out/viewer.png"
  rm -f "$log"
  echo "docs-images: wrote $out/comparison.png, $out/sequence.png and $out/viewer.png"
else
  echo "docs-images: wrote $out/comparison.png and $out/sequence.png (no xvfb-run or import: viewer.png left as it is)"
fi
