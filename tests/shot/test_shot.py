#!/usr/bin/env python3
"""attitude shot through the command line: output files, determinism, the
error paths (bad scenario: 2; no OpenGL driver or Vulkan loader: 1), and no
partial files, on both backends.

usage: test_shot.py --attitude BIN --fake-gl-dir DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ATTITUDE = None
FAKE_GL = None


def run(*args, env=None):
    return subprocess.run([ATTITUDE, *args], capture_output=True, text=True, timeout=120, env=env)


class Shot(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.tmp = self.dir.name

    def tearDown(self):
        self.dir.cleanup()

    def path(self, name):
        return os.path.join(self.tmp, name)

    def test_default_comparison_writes_one_png_and_says_where(self):
        out = self.path("row.png")
        r = run("shot", "-o", out, "--size", "320x180")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(out, r.stdout)
        with open(out, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertEqual([n for n in os.listdir(self.tmp)], ["row.png"])  # no temporary left over

    def test_same_command_same_bytes(self):
        a, b = self.path("a.png"), self.path("b.png")
        for out in (a, b):
            r = run("shot", "--preset", "gimbal-lock", "-o", out, "--size", "400x225")
            self.assertEqual(r.returncode, 0, r.stderr)
        with open(a, "rb") as fa, open(b, "rb") as fb:
            self.assertEqual(fa.read(), fb.read())

    def test_frames_make_a_numbered_sequence(self):
        out = self.path("seq.png")
        r = run("shot", "-o", out, "--frames", "3", "--layout", "single", "--methods", "slerp", "--size", "64x64")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["seq-0000.png", "seq-0001.png", "seq-0002.png"])

    def test_every_preset_renders(self):
        for name in ("gimbal-lock", "matrix-nonsense", "aircraft-placement", "up-vector-flip"):
            out = self.path(name + ".png")
            r = run("shot", "--preset", name, "-o", out, "--size", "320x180")
            self.assertEqual(r.returncode, 0, name + ": " + r.stderr)

    def test_bad_input_exits_2_and_writes_nothing(self):
        bad = self.path("bad.json")
        with open(bad, "w") as f:
            json.dump({"keys": {"from": "fixed:xyz:0,0,0", "to": "quat:1,0,0,0"}, "colour": "red"}, f)
        cases = [
            ("shot", bad, "-o", self.path("x.png")),
            ("shot", "--preset", "no-such-preset", "-o", self.path("x.png")),
            ("shot", "--from", "fixed:xyz:1,2", "-o", self.path("x.png")),
            ("shot", "--set", "observer.fov_deg=200", "-o", self.path("x.png")),
            ("shot", "--model", self.path("missing.glb"), "-o", self.path("x.png")),
            ("shot", "--backend", "metal", "-o", self.path("x.png")),
            ("shot", "--gl-context", "wgl", "-o", self.path("x.png")),
        ]
        for args in cases:
            r = run(*args)
            self.assertEqual(r.returncode, 2, "%s: %s" % (args, r.stderr))
            self.assertTrue(r.stderr.startswith("attitude: error: "), r.stderr)
            self.assertNotIn("x.png", os.listdir(self.tmp))
        r = run("shot", bad, "-o", self.path("x.png"))
        self.assertIn("$.colour", r.stderr)

    def test_no_opengl_driver_exits_1_with_advice(self):
        env = dict(os.environ, LD_LIBRARY_PATH=FAKE_GL)
        out = self.path("x.png")
        r = run("shot", "-o", out, env=env)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("no headless OpenGL", r.stderr)
        self.assertIn("Install Mesa", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_egl_and_osmesa_draw_the_same_picture(self):
        a, b = self.path("egl.png"), self.path("osmesa.png")
        for ctx, out in (("egl", a), ("osmesa", b)):
            r = run("shot", "--gl-context", ctx, "-o", out, "--size", "320x180")
            self.assertEqual(r.returncode, 0, r.stderr)
        with open(a, "rb") as fa, open(b, "rb") as fb:
            self.assertEqual(fa.read(), fb.read(), "the same Mesa llvmpipe behind both contexts")

    def test_vulkan_shot_writes_a_png(self):
        out = self.path("vk.png")
        r = run("shot", "--backend", "vulkan", "-o", out, "--size", "320x180")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("Vulkan on llvmpipe", r.stdout)
        with open(out, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertEqual(os.listdir(self.tmp), ["vk.png"])

    def test_vulkan_same_command_same_bytes_and_validation_is_clean(self):
        a, b = self.path("a.png"), self.path("b.png")
        for out, extra in ((a, []), (b, ["--validation", "--vk-device", "llvmpipe"])):
            r = run("shot", "--backend", "vulkan", "--preset", "gimbal-lock", "-o", out, "--size", "400x225", *extra)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stderr, "")
        with open(a, "rb") as fa, open(b, "rb") as fb:
            self.assertEqual(fa.read(), fb.read())

    def test_no_vulkan_loader_exits_1_with_advice(self):
        env = dict(os.environ, LD_LIBRARY_PATH=FAKE_GL)  # holds an empty libvulkan.so.1
        out = self.path("x.png")
        r = run("shot", "--backend", "vulkan", "-o", out, env=env)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertTrue(r.stderr.startswith("attitude: error: "), r.stderr)
        self.assertIn("no Vulkan loader: install libvulkan1 and mesa-vulkan-drivers, or try --backend gl", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_no_vulkan_device_exits_1_naming_the_drivers(self):
        env = dict(os.environ, VK_ICD_FILENAMES=self.path("no-such-icd.json"), VK_DRIVER_FILES=self.path("no-such-icd.json"))
        out = self.path("x.png")
        r = run("shot", "--backend", "vulkan", "-o", out, env=env)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("no Vulkan device", r.stderr)
        self.assertIn("no-such-icd.json", r.stderr)
        self.assertIn("mesa-vulkan-drivers", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_unknown_vulkan_device_exits_1_listing_the_devices(self):
        out = self.path("x.png")
        r = run("shot", "--backend", "vulkan", "--vk-device", "nosuch", "-o", out)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("no Vulkan device matches 'nosuch'", r.stderr)
        self.assertIn("llvmpipe", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_vulkan_options_need_the_vulkan_backend(self):
        for extra in (["--vk-device", "llvmpipe"], ["--validation"]):
            r = run("shot", "-o", self.path("x.png"), *extra)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("--backend vulkan", r.stderr)

    def test_unwritable_output_is_a_runtime_error_and_leaves_nothing(self):
        out = os.path.join(self.tmp, "no-such-dir", "x.png")
        r = run("shot", "-o", out, "--size", "64x64")
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("cannot write", r.stderr)


if __name__ == "__main__":
    args = sys.argv[1:]
    ATTITUDE = args[args.index("--attitude") + 1]
    FAKE_GL = args[args.index("--fake-gl-dir") + 1]
    unittest.main(argv=[sys.argv[0]], verbosity=2)
