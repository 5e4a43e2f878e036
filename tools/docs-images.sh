#!/bin/bash
# Regenerates the README's images in docs/images/ from the build tree's
# program, so that they show what the program draws today:
#   comparison.png  attitude shot with no scenario (the five methods halfway
#                   between the gimbal-lock keys)
#   sequence.png    the sequence-loop preset (piecewise slerp against three
#                   curves through four keys)
# (docs/images/viewer.png, the viewer with its gimbal rings and panels open,
# is still a screenshot taken by hand: the viewer has no option to open them.)
# Usage: tools/docs-images.sh [BUILD_DIR]   (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
attitude=$build/attitude
out=$here/docs/images
[ -x "$attitude" ] || { echo "docs-images: no $attitude; build first (tools/setup.sh)" >&2; exit 2; }
"$attitude" shot -o "$out/comparison.png"
"$attitude" shot --preset sequence-loop --size 1600x600 -o "$out/sequence.png"
echo "docs-images: wrote $out/comparison.png and $out/sequence.png"
