#!/usr/bin/env python3
"""Checks that each module under src/ includes only what it may.

Every library sees the include root src/, so the compiler alone would let
math include render; this check is what stops it (ctest: module_boundaries).
A module is a folder of src/ (a few files of viewer/ and render/ form modules
of their own: the viewer's GPU-free state, the device interface and its
painter). For each, the project modules it may include ("core/x.hpp") and the
system headers it may include (<...>): the C++ standard library everywhere,
plus what the module's CMake target links.

  tools/check-module-deps.py [--src DIR]     exit 0 clean, 1 with one line per violation
"""
import argparse
import pathlib
import re
import sys

STD = set("""
algorithm any array atomic barrier bit bitset cassert cctype cerrno cfenv cfloat charconv chrono cinttypes climits
clocale cmath codecvt compare complex concepts condition_variable coroutine csetjmp csignal cstdarg cstddef cstdint
cstdio cstdlib cstring ctime cuchar cwchar cwctype deque exception execution expected filesystem format forward_list
fstream functional future initializer_list iomanip ios iosfwd iostream istream iterator latch limits list locale map
memory memory_resource mutex new numbers numeric optional ostream queue random ranges ratio regex scoped_allocator
semaphore set shared_mutex source_location span sstream stack stdexcept stop_token streambuf string string_view
syncstream system_error thread tuple type_traits typeindex typeinfo unordered_map unordered_set utility valarray
variant vector version
""".split())

# Third-party or system headers by prefix (a path "GL/glcorearb.h" matches "GL/").
GPU = ["GL/", "EGL/", "vulkan/", "GLFW/"]
# Xlib and MIT-SHM: the Vulkan window's shared-memory presentation (render/x11_shm_present.cpp).
X11 = ["X11/"]
POSIX = ["unistd.h", "sys/", "fcntl.h", "dlfcn.h", "malloc.h", "spawn.h", "signal.h", "poll.h", "errno.h"]

# module name -> (project modules it may include, system header prefixes beyond the standard library)
RULES = {
    "math": ({"math"}, []),
    "core": ({"core", "math"}, ["nlohmann/", "fast_float/", "sys/stat.h", "unistd.h", "fcntl.h"]),
    "model": ({"model", "core", "math"}, ["tiny_gltf.h", "stb/", "nlohmann/", "sys/stat.h", "unistd.h", "fcntl.h"]),
    "scene": ({"scene", "model", "core", "math"}, []),
    "viewer-state": ({"viewer-state", "scene", "model", "core", "math"}, []),
    "device": ({"device", "scene", "model", "core", "math"}, ["zlib.h", "stb/", "ft2build.h", "freetype/"] + POSIX),
    "render": ({"render", "device", "scene", "model", "core", "math"}, GPU + X11 + POSIX + ["zlib.h", "stb/"]),
    # FFmpeg's libraries are C: their headers inside extern "C".
    "media": ({"media", "device", "core", "math"}, ["libavcodec/", "libavformat/", "libavfilter/", "libavutil/",
                                                     "libswscale/"] + POSIX),
    "golden": ({"golden", "render", "device", "scene", "model", "core", "math"}, ["nlohmann/"] + POSIX),
    "viewer": ({"viewer", "viewer-state", "render", "device", "scene", "model", "core", "math"},
               ["imgui", "GLFW/"] + POSIX),
    "cli": ({"cli", "media", "viewer", "viewer-state", "golden", "render", "device", "scene", "model", "core", "math"},
            ["CLI/", "nlohmann/", "GLFW/"] + POSIX),
}

# Files that form a module apart from their folder.
FILE_MODULES = {
    "viewer/viewer_state.hpp": "viewer-state", "viewer/viewer_state.cpp": "viewer-state",
    "viewer/presets.cpp": "viewer-state",
    "render/backend.hpp": "device", "render/frame_checks.hpp": "device", "render/depth_rects.hpp": "device",
    "render/device.hpp": "device", "render/image.hpp": "device", "render/image.cpp": "device",
    "render/painter.hpp": "device", "render/painter.cpp": "device",
    "render/label_font.hpp": "device", "render/label_font.cpp": "device", "render/font_face.hpp": "device",
    "render/recording_device.hpp": "device", "render/recording_device.cpp": "device",
    "render/drawn_area.hpp": "device", "render/drawn_area.cpp": "device",
}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def module_of(relative: str) -> str:
    return FILE_MODULES.get(relative, relative.split("/", 1)[0])


def check(src: pathlib.Path) -> list[str]:
    problems = []
    for path in sorted(src.rglob("*")):
        if path.suffix not in {".hpp", ".cpp", ".h"}:
            continue
        relative = path.relative_to(src).as_posix()
        module = module_of(relative)
        if module not in RULES:
            problems.append(f"{path}: in no module this check knows (add it to RULES in {sys.argv[0]})")
            continue
        allowed, system = RULES[module]
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, header = m.groups()
            if kind == '"':
                target = module_of(header)
                if header.split("/", 1)[0] not in {k.split("-")[0] for k in RULES} or target not in allowed:
                    problems.append(f"{path}:{number}: includes \"{header}\": {module} may include only "
                                    f"{', '.join(sorted(allowed))} of the project")
            elif header not in STD and not any(header.startswith(p) for p in system):
                what = "the standard library" + (" and " + ", ".join(system) if system else "")
                problems.append(f"{path}:{number}: includes <{header}>: {module} may include only {what}")
    return problems


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--src", default=str(pathlib.Path(__file__).resolve().parent.parent / "src"))
    args = parser.parse_args()
    problems = check(pathlib.Path(args.src))
    for p in problems:
        print(p)
    print(f"module boundaries: {len(problems)} violation(s) in {args.src}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
