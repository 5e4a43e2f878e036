#!/usr/bin/env bash
# Installs the Debian packages attitude needs (only the missing ones, so a second
# run installs nothing), then configures and builds into build/.
#
#   tools/setup.sh                 install, configure, build (RelWithDebInfo)
#   tools/setup.sh --no-build      install only
#   BUILD_DIR=out tools/setup.sh   build somewhere else
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$repo/build}
do_build=1
for arg in "$@"; do
  case "$arg" in
    --no-build) do_build=0 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: error: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done

# Root installs directly; anyone else goes through sudo.
if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "setup.sh: error: packages must be installed as root and sudo is not available" >&2
  exit 1
fi

# Each line: PACKAGE [COMMAND]. With COMMAND, a machine that already has that
# command from elsewhere (node and npm from NodeSource, say) keeps it.
wanted=()
missing=()
while read -r pkg cmd _; do
  case "$pkg" in ''|'#'*) continue ;; esac
  wanted+=("$pkg")
  if [ -n "${cmd:-}" ] && [ "${cmd:0:1}" != "#" ] && command -v "$cmd" >/dev/null 2>&1; then continue; fi
  status=$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$pkg")
done < "$repo/tools/debian-packages.txt"

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${#missing[@]} Debian package(s): ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -qq
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup.sh: all ${#wanted[@]} Debian packages are installed"
fi

# The Khronos glTF-Validator that the aircraft_validates test runs, pinned by
# tools/gltf-validator/package-lock.json: installed when it is missing, or
# again when the lock file is newer than the last install.
validator_dir=$repo/tools/gltf-validator
if [ ! -d "$validator_dir/node_modules/gltf-validator" ] ||
   [ "$validator_dir/package-lock.json" -nt "$validator_dir/node_modules/.package-lock.json" ]; then
  echo "setup.sh: installing the glTF-Validator: npm ci in tools/gltf-validator"
  npm ci --no-audit --no-fund --prefix "$validator_dir"
else
  echo "setup.sh: the glTF-Validator is installed (tools/gltf-validator/node_modules)"
fi

[ "$do_build" -eq 1 ] || exit 0

jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  # Warnings are errors in the project's own builds (a plain cmake configure,
  # a packager's, leaves them warnings).
  cmake -S "$repo" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DATTITUDE_WERROR=ON
fi
cmake --build "$build_dir" --parallel "$jobs"
echo "setup.sh: built into $build_dir"
