#!/usr/bin/env python3
"""No shader branches on the Draw block's uniforms (shaders/*.vert, *.frag).

lavapipe in Mesa 22.3 inlines uniform values that decide a branch and compiles
the shader again whenever the uniforms change: with one such branch, a
120-frame Vulkan sequence took 44 s instead of 3.7 s (about 100 compiles a
frame). The shaders choose with mix() on 0/1 flags instead. This test fails
if an `if`, a loop condition or a `?:` reads `u.` (the uniform block named in
shaders/pipeline.glsl).

Usage: test_shader_sources.py SHADER_DIR
"""
import pathlib
import re
import sys


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def condition_after(text, start):
    """The parenthesised text that starts at text[start] == '('."""
    depth = 0
    for i in range(start, len(text)):
        depth += {"(": 1, ")": -1}.get(text[i], 0)
        if depth == 0:
            return text[start + 1:i]
    return text[start + 1:]


def uniform_branches(text):
    found = []
    body = strip_comments(text)
    for m in re.finditer(r"\b(if|while|for)\s*\(", body):
        cond = condition_after(body, m.end() - 1)
        if m.group(1) == "for":
            parts = cond.split(";")
            cond = parts[1] if len(parts) > 1 else cond
        if re.search(r"\bu\.", cond):
            found.append(f"{m.group(1)} ({cond.strip()})")
    # A ?: whose condition (the text back to the previous '=', '(' or ',') reads u.
    for m in re.finditer(r"([^=(,;{}]*)\?", body):
        if re.search(r"\bu\.", m.group(1)):
            found.append(f"{m.group(1).strip()} ? ...")
    return found


def main():
    folder = pathlib.Path(sys.argv[1])
    shaders = sorted(list(folder.glob("*.vert")) + list(folder.glob("*.frag")) + list(folder.glob("*.glsl")))
    assert shaders, f"no shaders in {folder}"
    # The check itself, on text that has each kind of branch.
    for bad in ("if (u.flags.y > 0.5) c *= t;", "c = u.flags.x > 0.5 ? a : b;", "for (int i = 0; i < int(u.flags.w); ++i) {}",
                "while (u.flags.x > 0.0) {}"):
        assert uniform_branches(bad), f"the check misses: {bad}"
    for good in ("if (len > 1e-12) n = v;", "c = mix(a, b, u.flags.y);", "c = len > 0.0 ? a * u.base_color : b; // u.x"):
        assert not uniform_branches(good), f"the check wrongly flags: {good}"
    problems = []
    for path in shaders:
        for branch in uniform_branches(path.read_text()):
            problems.append(f"{path.name}: {branch}")
    if problems:
        print("branches on the Draw block's uniforms (lavapipe recompiles the shader per draw; use mix on a 0/1 flag):")
        for p in problems:
            print("  " + p)
        return 1
    print(f"{len(shaders)} shaders: no branch reads the Draw block")
    return 0


if __name__ == "__main__":
    sys.exit(main())
