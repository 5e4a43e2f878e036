#!/usr/bin/env python3
"""Files written by another producer: Debian's assimp (assimp-utils).

For each input (two OBJ files written by make_fixtures.py and a few glTF
fixtures), `assimp export IN OUT.glb` and `assimp export IN OUT.gltf`, then
compare what `attitude info --json OUT` reports with what `assimp info --raw
OUT` reports for the same file.

What is compared, and why not simply the totals:

  * `assimp info` without --raw runs assimp's post-processing (it joins
    identical vertices, removes degenerate faces, ...), so its counts describe
    assimp's processed scene, not the file; --raw reports the file's meshes as
    imported, one assimp mesh per glTF primitive, in file order.
  * Triangles: attitude's count equals assimp's face count, per primitive.
  * Vertices: for a primitive with a NORMAL attribute attitude keeps the
    file's vertices, so its count equals assimp's. For one without normals
    attitude computes flat normals, which needs a vertex per triangle corner
    (glTF specification 3.7.2.1), so its count is 3 x faces there.
  * attitude counts per mesh instance (flattened nodes), assimp per mesh, so
    every exported mesh must be drawn by exactly one node; this is checked.

usage: python3 tests/model/test_assimp_interop.py --attitude BINARY --assimp ASSIMP --fixtures DIR
Exit status 77 (a ctest skip) when assimp is not installed.  Standard library only.
"""

import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

INPUTS = ["cube.obj", "plane.obj", "interleaved.gltf", "strip_fan.gltf", "normals.gltf", "colors.gltf",
          "indices.gltf"]
TIMEOUT_S = 60

MESH_LINE = re.compile(r"^\s*(\d+) \((.*)\): \[(\d+) / (\d+) / (\d+) \| ([a-z, ]+)\]\s*$")


def sh(argv, cwd=None):
    p = subprocess.run(argv, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=TIMEOUT_S)
    if p.returncode != 0:
        raise AssertionError("%s exited %d\nstdout: %s\nstderr: %s" % (" ".join(argv), p.returncode, p.stdout[-2000:],
                                                                        p.stderr[-2000:]))
    return p.stdout


def gltf_json(path):
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        n = struct.unpack_from("<I", data, 12)[0]
        return json.loads(data[20:20 + n])
    return json.loads(data)


def assimp_meshes(assimp, path):
    """[(vertices, faces, primitive types)] per assimp mesh, from `assimp info --raw`."""
    out = sh([assimp, "info", path, "--raw"])
    meshes, in_list = [], False
    for line in out.splitlines():
        if line.startswith("Meshes:  (name)"):
            in_list = True
            continue
        if in_list:
            m = MESH_LINE.match(line)
            if not m:
                break
            meshes.append((int(m.group(3)), int(m.group(5)), m.group(6).strip()))
    totals = {k: int(v) for k, v in re.findall(r"^(Vertices|Faces):\s+(\d+)", out, re.M)}
    if not meshes:
        raise AssertionError("no mesh list in `assimp info --raw %s`:\n%s" % (path, out))
    if sum(v for v, _, _ in meshes) != totals.get("Vertices") or sum(f for _, f, _ in meshes) != totals.get("Faces"):
        raise AssertionError("assimp's per-mesh counts do not add up to its totals %r: %r" % (totals, meshes))
    return meshes


def check(attitude, assimp, exported):
    doc = gltf_json(exported)
    # Every mesh drawn once, by one node (see the docstring).
    uses = {}
    for n in doc.get("nodes", []):
        if "mesh" in n:
            uses[n["mesh"]] = uses.get(n["mesh"], 0) + 1
    if any(c != 1 for c in uses.values()) or len(uses) != len(doc.get("meshes", [])):
        raise AssertionError("%s: meshes are not each drawn once (%r); counts would not be comparable" % (exported, uses))
    primitives = [p for m in doc["meshes"] for p in m["primitives"]]
    meshes = assimp_meshes(assimp, exported)
    if len(meshes) != len(primitives):
        raise AssertionError("%s: assimp lists %d meshes for %d glTF primitives" % (exported, len(meshes), len(primitives)))
    info = json.loads(sh([attitude, "info", "--json", exported]))
    if info["warnings"]:
        raise AssertionError("%s: attitude warns: %r" % (exported, info["warnings"]))
    want_vertices = want_triangles = 0
    for (vertices, faces, kinds), prim in zip(meshes, primitives):
        if kinds != "triangle":
            raise AssertionError("%s: assimp mesh of %s, not triangles" % (exported, kinds))
        want_triangles += faces
        want_vertices += vertices if "NORMAL" in prim["attributes"] else 3 * faces
    got = (info["vertices"], info["triangles"])
    if got != (want_vertices, want_triangles):
        raise AssertionError("%s: attitude reports %d vertices and %d triangles, assimp's file has %d and %d "
                             "(assimp meshes %r)" % (exported, got[0], got[1], want_vertices, want_triangles, meshes))
    return got


def check_animation(attitude, assimp, tmp):
    """An animated file written by assimp: attitude's own export (LINEAR, a rotation
    spline through four keys) re-exported by assimp loads, with its one rotation
    channel, the same number of keys and the same motion to float precision."""
    ours = os.path.join(tmp, "exported.glb")
    sh([attitude, "export", "--key", "0:axis:0,0,1:0", "--key", "1:axis:0,0,1:90", "--key", "3:fixed:xyz:90,0,90",
        "--key", "3.5:axis:1,0,0:30", "--method", "rotation-spline", "-o", ours])
    results = []
    for ext in ("glb", "gltf"):
        theirs = os.path.join(tmp, "exported-assimp." + ext)
        sh([assimp, "export", ours, theirs])
        info = json.loads(sh([attitude, "info", "--json", theirs]))
        channels = [c for a in info["animations"] for c in a["rotation_channels"]]
        mine = json.loads(sh([attitude, "info", "--json", ours]))["animations"][0]["rotation_channels"][0]
        if len(channels) != 1 or channels[0]["keys"] != mine["keys"] or channels[0]["interpolation"] != "LINEAR":
            raise AssertionError("%s: rotation channels %r, expected one like %r" % (theirs, channels, mine))
        times = "0,0.4,1.7,2.9,3.5"
        a = json.loads(sh([attitude, "interp", "--model", ours, "--animation", "0", "--method", "gltf-linear",
                           "--at", times, "--json"]))["samples"]
        node = str(channels[0]["node"])
        b = json.loads(sh([attitude, "interp", "--model", theirs, "--animation", "0:" + node, "--method",
                           "gltf-linear", "--at", times, "--json"]))["samples"]
        for x, y in zip(a, b):
            d = abs(sum(p * q for p, q in zip(x["quat"], y["quat"])))
            if d < 1 - 1e-10:
                raise AssertionError("%s: at %s the motion differs from attitude's file (dot %r)" % (theirs, x["time"], d))
        results.append(theirs)
    return results


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--attitude", required=True)
    ap.add_argument("--assimp", default="")
    ap.add_argument("--fixtures", required=True)
    args = ap.parse_args()
    assimp = args.assimp if args.assimp and not args.assimp.endswith("NOTFOUND") else shutil.which("assimp")
    if not assimp:
        print("assimp is not installed (Debian: assimp-utils); skipped")
        return 77
    failures = 0
    with tempfile.TemporaryDirectory(prefix="attitude-assimp-") as tmp:
        for name in INPUTS:
            src = os.path.join(tmp, name)
            shutil.copyfile(os.path.join(args.fixtures, name), src)
            stem = os.path.splitext(name)[0]
            for ext in ("glb", "gltf"):
                out = os.path.join(tmp, "%s-assimp.%s" % (stem, ext))
                try:
                    sh([assimp, "export", src, out])
                    v, t = check(args.attitude, assimp, out)
                    print("ok   %-18s -> %-24s %4d vertices %4d triangles" % (name, os.path.basename(out), v, t))
                except (AssertionError, subprocess.TimeoutExpired) as e:
                    failures += 1
                    print("FAIL %s -> %s: %s" % (name, os.path.basename(out), e))
        try:
            for out in check_animation(args.attitude, assimp, tmp):
                print("ok   exported.glb (attitude export) -> %s: the rotation channel and its motion" %
                      os.path.basename(out))
        except (AssertionError, subprocess.TimeoutExpired) as e:
            failures += 1
            print("FAIL animation through assimp: %s" % e)
    print("%d failures" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
