#!/usr/bin/env python3
"""`attitude info` on the loader's fixtures, black box.

Every refusal of tests/model/test_gltf_loader.cpp once through the command
line: exit status 2, nothing on stdout, and on stderr exactly one line,
"attitude: error: <path>: <message>" (SPEC section 6, docs/models.md).  Also
the symbolic-link refusal (made at run time in a temporary copy), and a few
loads that succeed: --json counts, --scene 1, --fit.

usage: python3 tests/model/test_info_cli.py --attitude BINARY --fixtures DIR [unittest options]

Standard library only.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ATTITUDE = None
FIXTURES = None
TIMEOUT_S = 30

POS = "meshes[0].primitives[0].attributes.POSITION (accessors[0])"

# (file under fixtures/bad/, extra arguments, message after "<path>: ")
REFUSALS = [
    ("traversal_buffer.gltf", [], "buffers[0].uri '../textured.bin': leaves the model's folder"),
    ("traversal_buffer_encoded.gltf", [], "buffers[0].uri '%2e%2e/textured.bin': leaves the model's folder"),
    ("traversal_image.gltf", [], "images[0].uri '../checker.png': leaves the model's folder"),
    ("traversal_image_encoded.gltf", [], "images[0].uri '%2e%2e/checker.png': leaves the model's folder"),
    ("absolute.gltf", [], "buffers[0].uri '/etc/passwd': absolute paths are refused"),
    ("directory.gltf", [], "buffers[0].uri 'subdir': is a directory, not a file"),
    ("missing_file.gltf", [], "buffers[0].uri 'missing.bin': the file does not exist"),
    ("truncated.glb", [], "GLB: the header says 1452 bytes, the file has 1352"),
    ("truncated_header.glb", [], "GLB: the file is 12 bytes, too short for a GLB header"),
    ("json_chunk_too_long.glb", [], "GLB: the JSON chunk's length 1452 runs past the end of the file"),
    ("bin_chunk_too_long.glb", [], "GLB: the BIN chunk's length 1452 runs past the end of the file"),
    ("version.glb", [], "GLB: version 1 (only 2 is glTF 2.0)"),
    ("base64.gltf", [], "buffers[0].uri: the data URI is not valid base64 (character '!' at offset 4)"),
    ("datauri_length.gltf", [], "buffers[0].uri: the data URI holds 36 bytes, byteLength says 40"),
    ("view_past_buffer.gltf", [], "bufferViews[0]: bytes 0 to 48 run past the end of buffers[0] (36 bytes)"),
    ("missing_buffer.gltf", [], "bufferViews[0].buffer: 3 is not a buffer (the file has 1)"),
    ("stride_not_multiple.gltf", [], "bufferViews[0].byteStride: 6 is not a multiple of 4 in [4, 252]"),
    ("stride_too_large.gltf", [], "bufferViews[0].byteStride: 256 is not a multiple of 4 in [4, 252]"),
    ("stride_too_small.gltf", [], POS + ": byteStride 8 is less than the element size 12"),
    ("stride_overrun.gltf", [], POS + ": reads 8 bytes past the end of bufferViews[0]"),
    ("accessor_past_view.gltf", [], POS + ": reads 12 bytes past the end of bufferViews[0]"),
    ("huge_count.gltf", [], "meshes: the scene needs more than 16000000 vertices (vertices)"),
    ("count_out_of_range.gltf", [], "accessors[0].count: 4294967299 is out of range"),
    ("index_out_of_range.gltf", [], "meshes[0].primitives[0].indices (accessors[1]): index 7 at position 2 is out "
                                    "of range (the primitive has 3 vertices)"),
    ("nan_position.gltf", [], POS + ": holds a NaN or infinite value"),
    ("infinite_normal.gltf", [], "meshes[0].primitives[0].attributes.NORMAL (accessors[1]): holds a NaN or "
                                 "infinite value"),
    ("node_cycle.gltf", [], "nodes[0]: is its own ancestor (the node hierarchy has a cycle)"),
    ("two_parents.gltf", [], "nodes[2]: has two parents, nodes[0] and nodes[1]"),
    ("own_child.gltf", [], "nodes[0]: is its own child"),
    ("node_depth.gltf", [], "nodes[256]: nested more than 256 deep (node_depth)"),
    ("deep_json.gltf", [], "extras" + "[0]" * 64 + ": nested more than 64 levels deep (json_depth)"),
    ("required_extension.gltf", [], "extensionsRequired: 'KHR_draco_mesh_compression' is not supported"),
    ("invalid_json.gltf", [], "not valid JSON"),
    ("empty.gltf", [], "the file is empty"),
    ("limit_vertices.gltf", ["--limit", "vertices=2"], "meshes: the scene needs more than 2 vertices (vertices)"),
    ("limit_vertices.gltf", ["--json", "--limit", "vertices=2"],
     "meshes: the scene needs more than 2 vertices (vertices)"),
]


class Run:
    def __init__(self, argv, p):
        self.argv, self.rc, self.out, self.err = argv, p.returncode, p.stdout, p.stderr

    def describe(self):
        return "\n  command: %s\n  exit:    %s\n  stdout:  %r\n  stderr:  %r" % (
            " ".join(self.argv), self.rc, self.out[:1500], self.err[:1500])


def run(*args):
    argv = [ATTITUDE, "info"] + [str(a) for a in args]
    p = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=TIMEOUT_S)
    return Run(argv, p)


class Refusals(unittest.TestCase):
    def check_refusal(self, path, args, message):
        r = run(path, *args)
        self.assertEqual(r.rc, 2, r.describe())
        self.assertEqual(r.out, "", r.describe())
        self.assertTrue(r.err.startswith("attitude: error: "), r.describe())
        self.assertEqual(r.err, "attitude: error: %s: %s\n" % (path, message), r.describe())

    def test_each_refusal(self):
        for name, args, message in REFUSALS:
            with self.subTest(fixture=name, args=args):
                self.check_refusal(os.path.join(FIXTURES, "bad", name), args, message)

    def test_relative_path_is_named_as_given(self):
        # The message names the file as the command line did.
        r = subprocess.run([ATTITUDE, "info", os.path.join("bad", "missing_file.gltf")], cwd=FIXTURES,
                           capture_output=True, text=True, timeout=TIMEOUT_S)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stdout, "")
        self.assertEqual(r.stderr, "attitude: error: bad/missing_file.gltf: buffers[0].uri 'missing.bin': the file "
                                   "does not exist\n")

    def test_symlink_outside(self):
        with tempfile.TemporaryDirectory(prefix="attitude-cli-") as tmp:
            model, outside = os.path.join(tmp, "model"), os.path.join(tmp, "outside")
            os.makedirs(model)
            os.makedirs(outside)
            for f in ("textured.gltf", "textured.bin", "checker.png"):
                shutil.copyfile(os.path.join(FIXTURES, f), os.path.join(model, f))
            shutil.copyfile(os.path.join(FIXTURES, "textured.bin"), os.path.join(outside, "textured.bin"))
            os.remove(os.path.join(model, "textured.bin"))
            os.symlink(os.path.join(outside, "textured.bin"), os.path.join(model, "textured.bin"))
            path = os.path.join(model, "textured.gltf")
            self.check_refusal(path, [], "buffers[0].uri 'textured.bin': resolves outside the model's folder "
                                         "(through a symbolic link)")

    def test_missing_model(self):
        path = os.path.join(FIXTURES, "no-such-model.gltf")
        self.check_refusal(path, [], "No such file or directory")

    def test_scene_out_of_range(self):
        path = os.path.join(FIXTURES, "hierarchy.gltf")
        self.check_refusal(path, ["--scene", "9"], "scene: 9 does not exist (the file has 2 scenes)")

    def test_bad_limit(self):
        r = run(os.path.join(FIXTURES, "textured.gltf"), "--limit", "bogus=1")
        self.assertEqual(r.rc, 2, r.describe())
        self.assertEqual(r.out, "", r.describe())
        self.assertTrue(r.err.startswith("attitude: error: --limit 'bogus': unknown limit"), r.describe())


class Loads(unittest.TestCase):
    def assert_near(self, actual, expected, tol=1e-5):
        self.assertEqual(len(actual), len(expected))
        for a, e in zip(actual, expected):
            self.assertAlmostEqual(a, e, delta=tol, msg="%r is not %r" % (actual, expected))

    def info_json(self, name, *args):
        r = run(os.path.join(FIXTURES, name), "--json", *args)
        self.assertEqual(r.rc, 0, r.describe())
        self.assertEqual(r.err, "", r.describe())
        return json.loads(r.out)

    def test_textured_json(self):
        for name in ("textured.gltf", "datauri.gltf", "textured.glb"):
            with self.subTest(name):
                j = self.info_json(name)
                self.assertEqual((j["scene"], j["nodes"], j["meshes"], j["primitives"], j["vertices"], j["triangles"]),
                                 (0, 1, 1, 1, 4, 2))
                self.assertEqual(j["materials"][0]["base_color"], [1.0, 0.5, 0.25, 1.0])
                self.assertEqual(j["materials"][0]["texture"], 0)
                self.assertEqual(len(j["textures"]), 1)
                self.assertEqual(j["warnings"], [])
                self.assertEqual(j["path"], os.path.join(FIXTURES, name))

    def test_texture_sizes(self):
        self.assertEqual([(t["width"], t["height"]) for t in self.info_json("textured.gltf")["textures"]], [(4, 2)])
        self.assertEqual([(t["width"], t["height"]) for t in self.info_json("textured.glb")["textures"]], [(2, 2)])

    def test_default_and_second_scene(self):
        j0 = self.info_json("hierarchy.gltf")
        self.assertEqual((j0["scene"], j0["nodes"], j0["primitives"], j0["vertices"]), (0, 3, 2, 6))
        self.assert_near(j0["bounds"]["min"], [6.0, 0.0, 0.0])
        self.assert_near(j0["bounds"]["max"], [8.0, 2.0, 6.0])
        j1 = self.info_json("hierarchy.gltf", "--scene", "1")
        self.assertEqual((j1["scene"], j1["nodes"], j1["primitives"], j1["vertices"]), (1, 1, 1, 3))
        self.assert_near(j1["bounds"]["min"], [0.0, 0.0, -5.0])
        self.assert_near(j1["bounds"]["max"], [3.0, 1.0, -5.0])

    def test_fit(self):
        j = self.info_json("bounds.gltf", "--fit")
        self.assertTrue(j["fitted"])
        self.assertEqual(j["bounds"]["min"], [-1.0, -0.5, -0.25])
        self.assertEqual(j["bounds"]["max"], [1.0, 0.5, 0.25])
        self.assertEqual(j["authored_bounds"]["min"], [2.0, 3.0, 4.0])
        self.assertEqual(j["authored_bounds"]["max"], [6.0, 5.0, 5.0])
        j = self.info_json("bounds.gltf")
        self.assertFalse(j["fitted"])
        self.assertEqual(j["bounds"]["min"], [2.0, 3.0, 4.0])

    def test_points_and_lines_warn(self):
        j = self.info_json("points_lines.gltf")
        self.assertEqual(j["primitives"], 1)
        self.assertEqual(len(j["warnings"]), 4)

    def test_text_output(self):
        r = run(os.path.join(FIXTURES, "textured.gltf"))
        self.assertEqual(r.rc, 0, r.describe())
        self.assertEqual(r.err, "", r.describe())
        self.assertIn("1 nodes, 1 meshes, 1 primitives, 4 vertices, 2 triangles", r.out, r.describe())


class Animations(unittest.TestCase):
    """`attitude info` lists a file's rotation channels; `attitude interp --model FILE
    --animation N[:NODE]` takes one as its keyframe sequence with the file's own sampler
    as one more method (docs/curves/gltf-samplers.md)."""

    def interp(self, *args):
        argv = [ATTITUDE, "interp"] + [str(a) for a in args]
        p = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=TIMEOUT_S)
        return Run(argv, p)

    def test_info_lists_the_channels(self):
        path = os.path.join(FIXTURES, "animated.gltf")
        r = run(path, "--json")
        self.assertEqual(r.rc, 0, r.describe())
        a = json.loads(r.out)["animations"]
        self.assertEqual([x["name"] for x in a], ["turn", "flip", "cubic"])
        self.assertEqual(a[0]["other_channels"], 1)
        self.assertEqual(a[0]["rotation_channels"], [
            {"source": "animations[0].channels[0]", "node": 0, "node_name": "wing", "interpolation": "LINEAR",
             "keys": 3, "start": 0.0, "end": 2.5}])
        t = run(path)
        self.assertIn('rotation 0: node 0 "wing", CUBICSPLINE, 2 keys from 0 to 1 s', t.out, t.describe())
        self.assertIn("attitude interp --model %s --animation 2:0" % path, t.out, t.describe())

    def test_interp_takes_a_channel_and_its_own_sampler(self):
        path = os.path.join(FIXTURES, "animated.gltf")
        r = self.interp("--model", path, "--animation", "2:wing", "--at", "0,0.5,1", "--json")
        self.assertEqual(r.rc, 0, r.describe())
        j = json.loads(r.out)
        self.assertEqual(j["animation"]["interpolation"], "CUBICSPLINE")
        self.assertEqual([k["time"] for k in j["keys"]], [0.0, 1.0])
        cubic = [s for s in j["samples"] if s["method"] == "gltf-cubicspline"]
        self.assertEqual(len(cubic), 3, "the default methods add the file's own sampler")
        # At t = 0.5 of the 1 s segment, by the Hermite formula of glTF's Appendix C on the
        # stored (x, y, z, w): 0.5 q0 + 0.125 * 1 * out0 + 0.5 q1, normalised.
        s2 = math.sqrt(0.5)
        v = [0.5 * 1 + 0.5 * s2, 0.0, 0.0, 0.125 * 0.5 + 0.5 * s2]  # w, x, y, z
        n = math.sqrt(sum(c * c for c in v))
        for got, want in zip(cubic[1]["quat"], [c / n for c in v]):
            self.assertAlmostEqual(got, want, delta=1e-12, msg=r.describe())
        # At key 0 the rate is the out-tangent less its part along the key: 2 * 0.5 about z.
        for got, want in zip(cubic[0]["angular_velocity"], [0.0, 0.0, 1.0]):
            self.assertAlmostEqual(got, want, delta=1e-8, msg=r.describe())

    def test_interp_refusals_name_the_argument(self):
        path = os.path.join(FIXTURES, "animated.gltf")
        for args, message in [
                (["--model", path, "--animation", "7"], "--animation '7': %s has 3 animations" % path),
                (["--model", path, "--animation", "0:tail"],
                 "--animation '0:tail': animation 0 turns no node 'tail' (its rotation channels turn 0 \"wing\")"),
                (["--model", path, "--animation", "-1"], "--animation '-1': '-1' is not an animation index (0, 1, ...)"),
                (["--animation", "0"], "--animation '0': needs --model FILE, the glTF file it is in"),
                (["--model", path, "--animation", "0", "--key", "0:quat:1,0,0,0", "--key", "1:quat:0,1,0,0"],
                 "--animation: give the keys either as --key TIME:SPEC or by --model and --animation, not both"),
                (["--model", os.path.join(FIXTURES, "defects", "anim_zero_rotation.gltf"), "--animation", "0"],
                 os.path.join(FIXTURES, "defects", "anim_zero_rotation.gltf") +
                 ": animations[0].samplers[0].output (accessors[3]): element 1 is not a rotation (its length is 0)")]:
            with self.subTest(args=args):
                r = self.interp(*args)
                self.assertEqual(r.rc, 2, r.describe())
                self.assertEqual(r.out, "", r.describe())
                self.assertEqual(r.err, "attitude: error: %s\n" % message, r.describe())


def main():
    global ATTITUDE, FIXTURES
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("--attitude", required=True)
    ap.add_argument("--fixtures", required=True)
    args, rest = ap.parse_known_args()
    ATTITUDE, FIXTURES = os.path.abspath(args.attitude), os.path.abspath(args.fixtures)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
