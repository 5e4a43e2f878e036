#!/usr/bin/env python3
"""tools/check-module-deps.py passes on src/ and fails, naming the file, the
line and the rule, on copies of src/ with one forbidden include each."""
import pathlib
import shutil
import subprocess
import sys
import tempfile

repo = pathlib.Path(__file__).resolve().parents[2]
script = repo / "tools" / "check-module-deps.py"


def run(src: pathlib.Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(script), "--src", str(src)], capture_output=True, text=True)


failures = 0


def expect(condition: bool, what: str, output: str = "") -> None:
    global failures
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures += 1
        print(output)


clean = run(repo / "src")
expect(clean.returncode == 0, "src/ keeps its module boundaries", clean.stdout)

# Each mutation: (file, the line added at its top, words the report must hold).
mutations = [
    ("math/vec.hpp", '#include "render/device.hpp"', ['math/vec.hpp:1: includes "render/device.hpp"', "math may include only math"]),
    ("math/quat.hpp", "#include <vulkan/vulkan.h>", ["math/quat.hpp:1: includes <vulkan/vulkan.h>", "math may include only the standard library"]),
    ("math/rotation.cpp", '#include "core/result.hpp"', ['includes "core/result.hpp"']),
    ("scene/frame.cpp", "#include <GL/glcorearb.h>", ["scene/frame.cpp:1: includes <GL/glcorearb.h>"]),
    ("scene/plan.hpp", '#include "render/device.hpp"', ["scene may include only"]),
    ("viewer/viewer_state.cpp", '#include "render/painter.hpp"', ["viewer-state may include only"]),
    ("render/painter.cpp", "#include <GLFW/glfw3.h>", ["render/painter.cpp:1: includes <GLFW/glfw3.h>: device may include"]),
    ("core/scenario.cpp", '#include "model/mesh.hpp"', ["core may include only core, math"]),
]
for relative, line, words in mutations:
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "src"
        shutil.copytree(repo / "src", src)
        target = src / relative
        target.write_text(line + "\n" + target.read_text())
        result = run(src)
        expect(result.returncode == 1 and all(w in result.stdout for w in words),
               f"a forbidden include in {relative} ({line}) is reported", result.stdout)

print(f"module boundaries: {len(mutations) + 1 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
