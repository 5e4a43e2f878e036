#!/usr/bin/env python3
"""`attitude export`: the aircraft with a method's motion as a glTF animation.

Each export is checked three ways, none of them by the program's own words:
the Khronos glTF-Validator finds no error and no warning; attitude's loader
reads the animation back (`interp --model OUT --animation 0 --method
gltf-linear`, glTF's own LINEAR sampler); and at seeded random times that motion
is within the printed bound of the method itself (`interp` on the same keys).
Refusals leave nothing at the output path.

usage: python3 tests/cli/test_export.py --attitude BINARY --node NODE --validator VALIDATE_MJS
"""

import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import unittest

ATTITUDE = NODE = VALIDATOR = None
TIMEOUT_S = 120


def run(*args):
    p = subprocess.run([ATTITUDE] + [str(a) for a in args], capture_output=True, text=True, timeout=TIMEOUT_S)
    return p


def angle_deg(a, b):
    d = abs(sum(x * y for x, y in zip(a, b)))
    return math.degrees(2 * math.acos(min(1.0, d)))


class Export(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def out(self, name):
        return os.path.join(self.tmp.name, name)

    def export_and_check(self, key_args, sample_args, method, tolerance=0.01, times=None):
        path = self.out(method + ".glb")
        p = run("export", *key_args, "--method", method, "--tolerance", tolerance, "-o", path)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("wrote " + path, p.stdout)
        v = subprocess.run([NODE, VALIDATOR, path], capture_output=True, text=True, timeout=TIMEOUT_S)
        self.assertEqual(v.returncode, 0, v.stdout + v.stderr)
        self.assertIn("0 errors, 0 warnings", v.stdout)
        back = run("interp", "--model", path, "--animation", "0", "--method", "gltf-linear", "--at",
                   ",".join(repr(t) for t in times), "--json")
        self.assertEqual(back.returncode, 0, back.stderr)
        got = json.loads(back.stdout)["samples"]
        want = json.loads(run("interp", *sample_args, "--method", method, "--json").stdout)["samples"]
        self.assertEqual(len(got), len(want))
        worst = max(angle_deg(g["quat"], w["quat"]) for g, w in zip(got, want))
        # The printed bound, plus float32 storage of the keys (about 1e-5 degrees).
        self.assertLessEqual(worst, tolerance + 1e-4, "%s: read back %g degrees from the method" % (method, worst))
        printed = re.search(r"([0-9.]+) degrees at", p.stdout)
        self.assertIsNotNone(printed, p.stdout)
        self.assertLessEqual(float(printed.group(1)), tolerance)
        return p, worst

    def test_two_keys_every_rotation_method(self):
        rng = random.Random(20261218)
        ts = sorted(rng.random() for _ in range(40)) + [0.0, 1.0]
        keys = ["--from", "fixed:xyz:0,90,0", "--to", "fixed:xyz:90,45,90"]
        for method in ("fixed", "axis-angle", "slerp", "expmap", "matrix-ortho", "euler", "nlerp"):
            with self.subTest(method=method):
                p, _ = self.export_and_check(keys + ["--duration", "2"],
                                             keys + ["--t", ",".join(repr(t) for t in ts)], method,
                                             times=[2 * t for t in ts])
                if method == "slerp":
                    self.assertIn(", 2 keys, LINEAR", p.stdout)
                    self.assertIn("exact", p.stdout)

    def test_the_long_way_is_kept(self):
        ts = [0.0, 0.25, 0.5, 0.75, 1.0]
        keys = ["--from", "axis:0,0,1:0", "--to", "axis:0,0,1:90", "--long-way"]
        p, worst = self.export_and_check(keys, keys + ["--t", "0,0.25,0.5,0.75,1"], "slerp", times=ts)
        self.assertIn(", 3 keys, LINEAR", p.stdout)  # 270 degrees: split below half a turn

    def test_a_sequence_of_curves(self):
        keys = ["--key", "0:axis:0,0,1:0", "--key", "1:axis:0,0,1:90", "--key", "3:fixed:xyz:90,0,90",
                "--key", "3.5:axis:1,0,0:30"]
        rng = random.Random(7)
        times = sorted(rng.uniform(0, 3.5) for _ in range(30)) + [0.0, 1.0, 3.0, 3.5]
        at = ["--at", ",".join(repr(t) for t in times)]
        for method in ("bezier-slerp", "squad", "rotation-spline", "fixed-catmull-rom", "slerp"):
            with self.subTest(method=method):
                self.export_and_check(keys, keys + at, method, tolerance=0.05, times=times)

    def test_a_scenario_gives_its_keys_order_and_long_way(self):
        """export --scenario takes a file's keys as interp --scenario does: the same
        .glb, byte for byte, as the arguments the file stands for."""
        here = os.path.dirname(os.path.abspath(__file__))
        loop = os.path.join(here, "..", "..", "assets", "scenarios", "sequence-loop.json")
        keys = ["--key", "0:fixed:xyz:0,0,0", "--key", "1:fixed:xyz:0,90,0", "--key", "2:fixed:xyz:-90,0,0",
                "--key", "3:fixed:xyz:0,0,0"]
        a, b = self.out("file.glb"), self.out("args.glb")
        p = run("export", "--scenario", loop, "--method", "squad", "-o", a)
        self.assertEqual(p.returncode, 0, p.stderr)
        p = run("export", *keys, "--method", "squad", "-o", b)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(open(a, "rb").read() == open(b, "rb").read(), "the file's sequence is not --key's")
        # Two keys with their order and the long way.
        two = self.out("two.json")
        with open(two, "w") as f:
            json.dump({"keys": {"from": "axis:1,1,0:30", "to": "axis:0,1,1:120"}, "long_way": True, "order": "zyx"}, f)
        c, d = self.out("two-file.glb"), self.out("two-args.glb")
        self.assertEqual(run("export", "--scenario", two, "--method", "fixed", "-o", c).returncode, 0)
        self.assertEqual(run("export", "--from", "axis:1,1,0:30", "--to", "axis:0,1,1:120", "--long-way", "--order",
                             "zyx", "--method", "fixed", "-o", d).returncode, 0)
        self.assertTrue(open(c, "rb").read() == open(d, "rb").read(), "the file's keys, order and long way differ")
        # --order given beside the file replaces its order.
        e = self.out("two-xyz.glb")
        self.assertEqual(run("export", "--scenario", two, "--order", "xyz", "--method", "fixed", "-o", e).returncode, 0)
        self.assertTrue(open(c, "rb").read() != open(e, "rb").read(), "--order did not replace the file's")
        # Keys beside the file are refused, naming the argument; nothing is written.
        target = self.out("never.glb")
        p = run("export", "--scenario", loop, "--from", "quat:1,0,0,0", "--method", "slerp", "-o", target)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--from: the keys come from --scenario", p.stderr)
        p = run("export", "--scenario", self.out("missing.json"), "--method", "slerp", "-o", target)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--scenario: ", p.stderr)
        self.assertIn("missing.json", p.stderr)
        self.assertFalse(os.path.exists(target))

    def test_refusals_leave_nothing(self):
        keys = ["--from", "fixed:xyz:0,90,0", "--to", "fixed:xyz:90,45,90"]
        target = self.out("never.glb")
        for args, needle in [
                (keys + ["--method", "matrix", "-o", target], "--method 'matrix'"),
                (keys + ["--method", "slerp", "-o", self.out("never.png")], "-o '"),
                (keys + ["--method", "squid", "-o", target], "--method 'squid'"),
                (keys + ["--method", "slerp", "--tolerance", "0", "-o", target], "--tolerance '0'"),
                (keys + ["--method", "slerp", "--duration", "-1", "-o", target], "--duration '-1'"),
                (["--from", "fixed:xyz:0,90", "--to", "quat:1,0,0,0", "--method", "slerp", "-o", target], "--from"),
                (["--key", "0:quat:1,0,0,0", "--key", "0:quat:1,0,0,0", "--method", "slerp", "-o", target], "--key"),
                (keys + ["--method", "gltf-cubicspline", "-o", target], "--method 'gltf-cubicspline'"),
                (keys + ["--method", "slerp", "--aircraft", self.out("missing.glb"), "-o", target], "--aircraft")]:
            with self.subTest(args=args):
                p = run("export", *args)
                self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
                self.assertTrue(p.stderr.startswith("attitude: error: " + needle) or needle in p.stderr, p.stderr)
                self.assertEqual(p.stdout, "")
                self.assertFalse(os.path.exists(target))
        # Not ours to replace: a symbolic link and a folder stay as they are.
        link = self.out("link.glb")
        os.symlink(self.out("elsewhere"), link)
        folder = self.out("folder.glb")
        os.mkdir(folder)
        for path in (link, folder):
            p = run("export", *keys, "--method", "slerp", "-o", path)
            self.assertEqual(p.returncode, 2, p.stderr)
        self.assertTrue(os.path.islink(link) and not os.path.exists(self.out("elsewhere")))
        self.assertTrue(os.path.isdir(folder))


def main():
    global ATTITUDE, NODE, VALIDATOR
    ap = argparse.ArgumentParser()
    ap.add_argument("--attitude", required=True)
    ap.add_argument("--node", required=True)
    ap.add_argument("--validator", required=True)
    args, rest = ap.parse_known_args()
    ATTITUDE, NODE, VALIDATOR = args.attitude, args.node, args.validator
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
