#!/usr/bin/env python3
"""attitude shot through the command line: output files, determinism, the
error paths (bad scenario: 2; no OpenGL driver or Vulkan loader: 1), and no
partial files, on both backends.

usage: test_shot.py --attitude BIN --fake-gl-dir DIR
"""
import json
import os
import re
import resource
import signal
import stat
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import roundoff_reference  # noqa: E402

ATTITUDE = None
FAKE_GL = None


def run(*args, env=None):
    return subprocess.run([ATTITUDE, *args], capture_output=True, text=True, timeout=120, env=env)


class InScratchFolder(unittest.TestCase):
    """Each test in a folder of its own, removed afterwards."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.tmp = self.dir.name

    def tearDown(self):
        self.dir.cleanup()

    def path(self, name):
        return os.path.join(self.tmp, name)


class Shot(InScratchFolder):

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
        for name in ("gimbal-lock", "matrix-nonsense", "aircraft-placement", "up-vector-flip", "round-off"):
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

    def test_egl_device_is_a_context_choice_and_draws_the_same_picture(self):
        a, b = self.path("egl.png"), self.path("egl-device.png")
        for ctx, out in (("egl", a), ("egl-device", b)):
            r = run("shot", "--gl-context", ctx, "-o", out, "--size", "320x180")
            self.assertEqual(r.returncode, 0, r.stderr)
        with open(a, "rb") as fa, open(b, "rb") as fb:
            self.assertEqual(fa.read(), fb.read(), "the same Mesa llvmpipe behind both platforms")
        r = run("shot", "--help")
        self.assertIn("egl-device", r.stdout)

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

    def test_an_output_in_no_folder_is_refused_before_rendering(self):
        out = os.path.join(self.tmp, "no-such-dir", "x.png")
        r = run("shot", "-o", out, "--size", "64x64")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("there is no folder " + os.path.join(self.tmp, "no-such-dir"), r.stderr)
        self.assertEqual(os.listdir(self.tmp), [])


class OutputPaths(InScratchFolder):
    """-o writes a new name or over a regular file, and nothing else: what is
    at the path otherwise is someone else's (the tests run as root, where no
    permission would stop a rename over a device)."""

    def refused(self, output, words, *extra):
        r = run("shot", "-o", output, "--size", "64x64", *extra)
        self.assertEqual(r.returncode, 2, "%s: %s" % (output, r.stderr))
        self.assertTrue(r.stderr.startswith("attitude: error: -o " + output + ": "), r.stderr)
        self.assertIn(words, r.stderr)
        self.assertEqual(r.stdout, "")
        return r

    def test_links_folders_devices_and_fifos_are_refused_and_left_alone(self):
        target = self.path("target.png")
        with open(target, "w") as f:
            f.write("keep me")
        os.symlink(target, self.path("link.png"))
        os.mkdir(self.path("folder.png"))
        os.mkfifo(self.path("fifo.png"))
        os.mknod(self.path("null.png"), 0o600 | stat.S_IFCHR, os.makedev(1, 3))
        before = sorted(os.listdir(self.tmp))
        self.refused(self.path("link.png"), "is a symbolic link (to %s)" % target)
        self.refused(self.path("folder.png"), "is a folder")
        self.refused(self.path("fifo.png"), "is a FIFO")
        self.refused(self.path("null.png"), "is a device")
        self.refused("/dev/null", "no extension")
        # A sequence: every frame's name is checked before the first renders.
        os.symlink(target, self.path("seq-0002.png"))
        before.append("seq-0002.png")
        self.refused(self.path("seq.png"), "seq-0002.png: is a symbolic link", "--frames", "3")
        self.assertEqual(sorted(os.listdir(self.tmp)), sorted(before))
        with open(target) as f:
            self.assertEqual(f.read(), "keep me")
        self.assertTrue(os.path.islink(self.path("link.png")))
        self.assertTrue(stat.S_ISFIFO(os.lstat(self.path("fifo.png")).st_mode))
        self.assertTrue(stat.S_ISCHR(os.lstat(self.path("null.png")).st_mode))
        self.assertTrue(stat.S_ISCHR(os.lstat("/dev/null").st_mode))

    def test_a_regular_file_is_replaced_whole(self):
        out = self.path("old.png")
        with open(out, "w") as f:
            f.write("an older render")
        r = run("shot", "-o", out, "--size", "64x64")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_unknown_and_missing_extensions_are_refused_listing_the_known(self):
        self.refused(self.path("x.jpg"), "unknown image type '.jpg' (attitude writes .png, .mp4, .webm, .gif, .apng)")
        self.refused(self.path("x"), "no extension (attitude writes .png, .mp4, .webm, .gif, .apng")
        self.refused(self.path("a%s.png"), "not %d, %Nd, %0Nd or %%")
        self.refused(self.path("a%d-%d.png"), "more than one frame number")
        self.assertEqual(os.listdir(self.tmp), [])
        r = run("shot", "-o", self.path("UPPER.PNG"), "--size", "64x64")
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_standard_output_takes_one_png(self):
        r = subprocess.run([ATTITUDE, "shot", "-o", "-", "--size", "96x64"], capture_output=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(b"wrote standard output", r.stderr)
        out = self.path("same.png")
        self.assertEqual(run("shot", "-o", out, "--size", "96x64").returncode, 0)
        with open(out, "rb") as f:
            self.assertEqual(r.stdout, f.read())
        self.refused("-", "standard output takes one image, and this shot has 3 frames", "--frames", "3")

    def test_sequences_take_a_pattern(self):
        r = run("shot", "-o", self.path("f-%03d.png"), "--frames", "3", "--layout", "single", "--methods", "slerp",
                "--size", "64x64", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run("shot", "-o", self.path("100%%-%d.png"), "--frames", "2", "--layout", "single", "--methods", "slerp",
                "--size", "64x64", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)),
                         ["100%-0.png", "100%-1.png", "f-000.png", "f-001.png", "f-002.png"])

    def test_shorthand_options_are_named_as_typed(self):
        r = run("shot", "-o", self.path("x.png"), "--size", "100000x100000")
        self.assertEqual(r.returncode, 2)
        self.assertIn("attitude: error: --size 100000x100000: width: 100000 is out of range", r.stderr)
        r = run("shot", "-o", self.path("x.png"), "--from", "fixed:xyz:1,2")
        self.assertTrue(r.stderr.startswith("attitude: error: --from fixed:xyz:1,2: "), r.stderr)


def png_pixels(path):
    """(width, height, RGBA bytes) of an 8-bit RGB or RGBA PNG, decoded here with
    zlib alone: a second reader beside stb_image, with every filter type."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(kind + body) == crc, "bad CRC in %s" % kind
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, header
    bpp = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), w * bpp
    out, prev = bytearray(), bytearray(stride)
    for y in range(h):
        f, row = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = row[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                row[i] = (row[i] + a) & 255
            elif f == 2:
                row[i] = (row[i] + b) & 255
            elif f == 3:
                row[i] = (row[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            else:
                assert f == 0, "filter %d" % f
        prev = row
        if bpp == 4:
            out += row
        else:
            for x in range(w):
                out += row[3 * x:3 * x + 3] + b"\xff"
    return w, h, bytes(out)


def magick_pixels(path):
    """The same through ImageMagick, a third reader (None when it is missing)."""
    try:
        r = subprocess.run(["convert", path, "-depth", "8", "rgba:-"], capture_output=True, timeout=60)
    except FileNotFoundError:
        return None
    return r.stdout if r.returncode == 0 else None


REPORT = re.compile(r"^round-off (\S+) (float|double)( orthonormalized)? frame (\d+): drift (\S+) "
                    r"coplanarity (\S+) orthonormality (\S+)$")


class RoundOff(InScratchFolder):
    """The moon-orbit preset (section 2.1.8): it renders on both backends, the
    same bytes every time, and the numbers it reports (the ones its labels
    show) are those of an independent re-run of the experiment."""

    def reports(self, stdout):
        return [REPORT.match(line).groups() for line in stdout.splitlines() if line.startswith("round-off ")]

    def test_preset_renders_on_both_backends_with_the_same_bytes_each_time(self):
        for backend in ("gl", "vulkan"):
            outs = [os.path.join(self.tmp, "%s-%d.png" % (backend, i)) for i in range(2)]
            for out in outs:
                r = run("shot", "--preset", "round-off", "--backend", backend, "-o", out, "--size", "640x360")
                self.assertEqual(r.returncode, 0, r.stderr)
                got = self.reports(r.stdout)
                self.assertEqual([g[0] for g in got], ["transform-points", "update-matrix", "rebuild-from-angle"])
                self.assertTrue(all(g[1] == "float" and g[3] == "100000" for g in got), got)
            with open(outs[0], "rb") as a, open(outs[1], "rb") as b:
                self.assertEqual(a.read(), b.read(), backend)
            w, h, pixels = png_pixels(outs[0])
            self.assertEqual((w, h), (640, 360))
            # Not a blank frame: the orbit, the earth, three moons and labels.
            self.assertGreater(len(set(pixels[i:i + 4] for i in range(0, len(pixels), 4))), 50)

    def test_reported_numbers_are_those_of_an_independent_run(self):
        for precision in ("float", "double"):
            out = os.path.join(self.tmp, precision + ".png")
            r = run("shot", "--preset", "round-off", "-o", out, "--size", "320x180",
                    "--set", "roundoff.frames=1500", "--set", "roundoff.frames_per_orbit=100",
                    "--set", "roundoff.precision=" + precision)
            self.assertEqual(r.returncode, 0, r.stderr)
            got = self.reports(r.stdout)
            self.assertEqual(len(got), 3, r.stdout)
            for approach, prec, _, frame, drift, coplanarity, ortho in got:
                want = roundoff_reference.run(approach, prec, int(frame), 100)
                where = "%s %s" % (approach, prec)
                # Drift: the C++ exact orbit is long double, ours Decimal.
                self.assertAlmostEqual(float(drift) / want[0], 1.0, delta=1e-5, msg=where)
                self.assertAlmostEqual(float(coplanarity) / want[1], 1.0, delta=1e-6, msg=where)
                if want[2] is None:
                    self.assertEqual(ortho, "none", where)
                elif want[2] == 0:
                    self.assertEqual(float(ortho), 0.0, where)
                else:
                    self.assertAlmostEqual(float(ortho) / want[2], 1.0, delta=1e-6, msg=where)
            # The chapter's point in float: the rebuilt matrix stays rigid, the
            # other two do not.
            if precision == "float":
                by = {g[0]: g for g in got}
                self.assertGreater(float(by["update-matrix"][6]), 1e-5)
                self.assertLess(float(by["rebuild-from-angle"][6]), 1e-6)
                self.assertGreater(float(by["transform-points"][5]), 100 * float(by["update-matrix"][5]))

    def test_frames_make_a_sequence_over_growing_frame_counts(self):
        out = os.path.join(self.tmp, "seq.png")
        r = run("shot", "--preset", "round-off", "-o", out, "--size", "240x135", "--frames", "3",
                "--set", "roundoff.frames=2000", "--set", "roundoff.approaches=update-matrix")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["seq-0000.png", "seq-0001.png", "seq-0002.png"])
        got = self.reports(r.stdout)
        self.assertEqual([(g[0], g[3]) for g in got], [("update-matrix", "0"), ("update-matrix", "1000"),
                                                       ("update-matrix", "2000")])
        # Frame 0 is the initial placement: off only by the moon's points rounded to float.
        self.assertLess(float(got[0][4]), 1e-6)
        self.assertGreater(float(got[2][4]), 100 * float(got[0][4]))

    def test_bad_round_off_settings_exit_2(self):
        for sets in (["roundoff.frames=0"], ["roundoff.approaches=spin"], ["roundoff.precision=half"],
                     ["roundoff.magnify=0"], ["roundoff.frames=10000000"]):  # the last: too many point steps
            args = ["shot", "--preset", "round-off", "-o", os.path.join(self.tmp, "x.png")]
            for s in sets:
                args += ["--set", s]
            r = run(*args)
            self.assertEqual(r.returncode, 2, "%s: %s" % (sets, r.stderr))
            self.assertTrue(r.stderr.startswith("attitude: error: "), r.stderr)
            self.assertIn("roundoff.", r.stderr)
            self.assertEqual(os.listdir(self.tmp), [])


class Framing(InScratchFolder):
    """observer.framing: "fixed" takes the scenario's 24 degrees across, so a
    wide single viewport cuts the aircraft off at its foot; "fit" frames the
    model's sphere on the viewport's smaller side (the height here), so the
    whole aircraft, its key ghosts included, is inside the frame."""

    def rows_touched(self, framing):
        out = self.path(f"{framing}.png")
        r = run("shot", "-o", out, "--quiet", "--size", "1280x720", "--set", "methods=slerp", "--set", "layout=single",
                "--set", f"observer.framing={framing}")
        self.assertEqual(r.returncode, 0, r.stderr)
        w, h, rgba = png_pixels(out)
        background = bytes(rgba[0:4])  # the top-left corner
        def drawn(y):
            row = rgba[y * w * 4:(y + 1) * w * 4]
            return sum(1 for x in range(w) if bytes(row[4 * x:4 * x + 4]) != background)
        return drawn(h - 1), drawn(h - 8)

    def test_fit_keeps_the_aircraft_inside_a_wide_viewport_and_fixed_does_not(self):
        self.assertGreater(self.rows_touched("fixed")[0], 20, "fixed framing no longer reaches the foot: test is moot")
        self.assertEqual(self.rows_touched("fit"), (0, 0))


class PngWriting(InScratchFolder):
    """The PNG writer: three decoders agree on the pixels of a real render, an
    opaque one and a transparent one; a failing writer in a sequence stops the
    run with exit 1."""

    def test_three_readers_agree_on_opaque_and_transparent_renders(self):
        for extra in ([], ["--transparent"]):
            out = os.path.join(self.tmp, "x.png")
            r = run("shot", "--preset", "gimbal-lock", "-o", out, "--size", "400x240", *extra)
            self.assertEqual(r.returncode, 0, r.stderr)
            w, h, pixels = png_pixels(out)
            self.assertEqual((w, h), (400, 240))
            # What was drawn, where nothing covers the background: the far
            # corners are #20242a (or clear with --transparent).
            for x, y in ((w - 1, 0), (w - 1, h - 1), (w // 2, h - 1)):
                i = 4 * (y * w + x)
                self.assertEqual(pixels[i:i + 4], b"\0\0\0\0" if extra else b"\x20\x24\x2a\xff", (x, y, extra))
            alphas = set(pixels[3::4])
            if extra:
                self.assertIn(0, alphas, "a transparent background")
                self.assertGreater(len(alphas), 2, "and anti-aliased edges")
            else:
                self.assertEqual(alphas, {255})
            magick = magick_pixels(out)
            if magick is None:
                self.skipTest("ImageMagick's convert is not installed")
            self.assertEqual(magick, pixels, "ImageMagick decodes other pixels %s" % extra)

    def test_a_folder_in_the_way_of_a_frame_is_refused_before_rendering(self):
        blocker = os.path.join(self.tmp, "seq-0001.png")
        os.mkdir(blocker)
        out = os.path.join(self.tmp, "seq.png")
        r = run("shot", "-o", out, "--frames", "30", "--layout", "single", "--methods", "slerp", "--size", "64x64")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("seq-0001.png: is a folder", r.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["seq-0001.png"])

    def test_a_sequence_whose_frames_cannot_be_written_exits_1_and_leaves_no_file(self):
        # Files may grow to 1000 bytes at most (RLIMIT_FSIZE; SIGXFSZ
        # ignored, so a write past it fails with EFBIG): every PNG fails to
        # write, at run time.
        def small_files():
            resource.setrlimit(resource.RLIMIT_FSIZE, (1000, 1000))
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)

        out = os.path.join(self.tmp, "seq.png")
        r = subprocess.run([ATTITUDE, "shot", "-o", out, "--frames", "30", "--layout", "single", "--methods", "slerp",
                            "--size", "64x64"], capture_output=True, text=True, timeout=120, preexec_fn=small_files)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertTrue(r.stderr.startswith("attitude: error: "), r.stderr)
        self.assertIn("seq-0000.png: cannot write (File too large)", r.stderr)
        self.assertEqual(os.listdir(self.tmp), [], "no frame, no temporary")


def png_chunks(path):
    """[(type, data)] of a PNG, every CRC checked."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, chunks = 8, []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(kind + body) == crc, "bad CRC in %s" % kind
        chunks.append((kind.decode("latin-1"), body))
        pos += 12 + length
    return chunks


def itxt(body):
    """(keyword, text) of an iTXt chunk, read by the PNG specification's layout."""
    keyword, rest = body.split(b"\0", 1)
    compressed, method, rest = rest[0], rest[1], rest[2:]
    assert method == 0
    _language, rest = rest.split(b"\0", 1)
    _translated, text = rest.split(b"\0", 1)
    return keyword.decode("latin-1"), (zlib.decompress(text) if compressed else text).decode("utf-8")


class PngMetadata(InScratchFolder):
    """What a figure says beside its pixels: sRGB, its print size, the program,
    and the scenario, from which --scenario-from renders it again."""

    def test_a_shot_records_colour_space_print_size_program_and_scenario(self):
        out = self.path("fig.png")
        r = run("shot", "--preset", "gimbal-lock", "--size", "320x180", "--dpi", "300", "--set",
                "description=Kardanische Sperre \u2014 \u4e07\u5411\u9501", "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        chunks = png_chunks(out)
        kinds = [k for k, _ in chunks]
        self.assertEqual(kinds[0], "IHDR")
        self.assertLess(kinds.index("iTXt"), kinds.index("IDAT"), "the text before the image data")
        body = dict(chunks)
        self.assertEqual(body["sRGB"], b"\0", "perceptual")
        self.assertEqual(struct.unpack(">I", body["gAMA"])[0], 45455)
        self.assertEqual(struct.unpack(">IIB", body["pHYs"]), (11811, 11811, 1), "300 dpi in pixels per metre")
        self.assertTrue(body["tEXt"].startswith(b"Software\0attitude "), body["tEXt"])
        texts = dict(itxt(b) for k, b in chunks if k == "iTXt")
        scenario = json.loads(texts["attitude-scenario"])
        self.assertEqual(scenario["name"], "gimbal-lock")
        self.assertEqual(scenario["description"], "Kardanische Sperre \u2014 \u4e07\u5411\u9501")
        self.assertEqual((scenario["image"]["width"], scenario["image"]["height"]), (320, 180))
        # Without --dpi, no pHYs; without the scenario when asked.
        plain = self.path("plain.png")
        self.assertEqual(run("shot", "--size", "64x64", "--no-embedded-scenario", "-o", plain).returncode, 0)
        kinds = [k for k, _ in png_chunks(plain)]
        self.assertNotIn("pHYs", kinds)
        self.assertNotIn("iTXt", kinds)
        self.assertIn("sRGB", kinds)

    def test_scenario_option_is_the_positional_scenario(self):
        # One grammar: shot, view, interp and export take --scenario FILE.
        here = os.path.dirname(os.path.abspath(__file__))
        preset = os.path.join(here, "..", "..", "assets", "scenarios", "matrix-nonsense.json")
        by_position, by_option = self.path("position.png"), self.path("option.png")
        r = run("shot", preset, "--size", "160x90", "-o", by_position)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run("shot", "--scenario", preset, "--size", "160x90", "-o", by_option)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(open(by_position, "rb").read(), open(by_option, "rb").read())
        never = self.path("never.png")
        r = run("shot", preset, "--scenario", preset, "-o", never)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--scenario", r.stderr)
        self.assertFalse(os.path.exists(never))
        # view without a display renders the same scenario headless (--fallback).
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        viewed, viewed_by_position = self.path("viewed.png"), self.path("viewed-position.png")
        r = run("view", "--scenario", preset, "--fallback", viewed, env=env)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run("view", preset, "--fallback", viewed_by_position, env=env)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(open(viewed, "rb").read(), open(viewed_by_position, "rb").read())
        bundled = self.path("bundled.png")
        self.assertEqual(run("view", "--fallback", bundled, env=env).returncode, 0)
        self.assertNotEqual(open(viewed, "rb").read(), open(bundled, "rb").read(), "--scenario was not read")

    def test_scenario_from_renders_the_figure_again_byte_for_byte(self):
        for backend in ("gl", "vulkan"):
            first, again = self.path(backend + "-1.png"), self.path(backend + "-2.png")
            r = run("shot", "--backend", backend, "--preset", "matrix-nonsense", "--size", "400x240",
                    "--from", "axis:0,1,0:80", "--set", "overlays.ground_grid=true", "-o", first)
            self.assertEqual(r.returncode, 0, r.stderr)
            r = run("shot", "--backend", backend, "--scenario-from", first, "-o", again)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(open(first, "rb").read(), open(again, "rb").read(), backend)
        # Overrides apply on top of the embedded scenario.
        smaller = self.path("smaller.png")
        r = run("shot", "--scenario-from", self.path("gl-1.png"), "--size", "200x120", "-o", smaller)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(struct.unpack(">II", dict(png_chunks(smaller))["IHDR"][:8]), (200, 120))
        scenario = json.loads(dict(itxt(b) for k, b in png_chunks(smaller) if k == "iTXt")["attitude-scenario"])
        self.assertEqual(scenario["keys"]["from"], "axis:0,1,0:80")
        self.assertTrue(scenario["overlays"]["ground_grid"])

    def test_scenario_from_refuses_what_holds_no_scenario(self):
        bare = self.path("bare.png")
        self.assertEqual(run("shot", "--size", "64x64", "--no-embedded-scenario", "-o", bare).returncode, 0)
        notes = self.path("notes.txt")
        open(notes, "w").write("not a png")
        for args, words in [
            (["--scenario-from", bare], bare + ": holds no scenario"),
            (["--scenario-from", notes], notes + ": not a PNG file"),
            (["--scenario-from", self.tmp], self.tmp + ": not a regular file"),
            (["--scenario-from", self.path("none.png")], "none.png: not a regular file"),
            (["--scenario-from", bare, "--preset", "gimbal-lock"], "give one of them"),
            (["--dpi", "0"], "--dpi 0: expected dots per inch"),
            (["--dpi", "lots"], "--dpi lots: expected dots per inch"),
        ]:
            r = run("shot", *args, "-o", self.path("out.png"))
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            self.assertIn(words, r.stderr, args)
            self.assertFalse(os.path.exists(self.path("out.png")))
        # A scenario that was tampered with is refused as a scenario file would be.
        fig = self.path("fig.png")
        self.assertEqual(run("shot", "--size", "64x64", "-o", fig).returncode, 0)
        data = open(fig, "rb").read()
        chunks = png_chunks(fig)
        out = bytearray(data[:8])
        for kind, body in chunks:
            if kind == "iTXt" and body.startswith(b"attitude-scenario\0"):
                text = json.loads(itxt(body)[1])
                text["observer"]["fov_deg"] = 200
                body = b"attitude-scenario\0\0\0\0\0" + json.dumps(text).encode()
            out += struct.pack(">I", len(body)) + kind.encode() + body + struct.pack(">I", zlib.crc32(kind.encode() + body))
        open(fig, "wb").write(bytes(out))
        r = run("shot", "--scenario-from", fig, "-o", self.path("out.png"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn(fig + " (its embedded scenario): $.observer.fov_deg: 200 is out of range", r.stderr)


class Crop(InScratchFolder):
    """--crop: the drawn content plus a margin, the same rectangle for every
    frame of a sequence, recorded so that --scenario-from cuts it again."""

    def test_a_crop_is_the_drawn_part_of_the_full_render_plus_the_margin(self):
        full, cut = self.path("full.png"), self.path("cut.png")
        args = ["--preset", "matrix-nonsense", "--size", "640x480", "--background", "#ffffff"]
        self.assertEqual(run("shot", *args, "-o", full).returncode, 0)
        r = run("shot", *args, "--crop", "--crop-margin", "5", "-o", cut)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("cropped from 640x480", r.stdout)
        fw, fh, fp = png_pixels(full)
        cw, ch, cp = png_pixels(cut)
        x, y, w, h = (int(v) for v in dict(itxt(b) for k, b in png_chunks(cut) if k == "iTXt")["attitude-crop"].split(","))
        self.assertEqual((w, h), (cw, ch))
        self.assertLess(ch, fh, "a 4:3 image of a row of five has empty rows")
        for row in range(ch):  # the crop is exactly that part of the full render
            self.assertEqual(cp[4 * cw * row:4 * cw * (row + 1)], fp[4 * (fw * (y + row) + x):4 * (fw * (y + row) + x + cw)])
        # Everything outside the rectangle is background, and the content
        # comes within the margin of each side the image did not stop it at.
        white = b"\xff\xff\xff\xff"
        def is_background(px, py):
            i = 4 * (fw * py + px)
            return all(abs(a - b) <= 1 for a, b in zip(fp[i:i + 4], white))
        outside = [(px, py) for py in range(0, fh, 3) for px in range(0, fw, 3) if not (x <= px < x + w and y <= py < y + h)]
        self.assertTrue(all(is_background(px, py) for px, py in outside))
        if y > 0:
            self.assertFalse(all(is_background(px, y + 5) for px in range(fw)), "content on the row past the top margin")
        if y + h < fh:
            self.assertFalse(all(is_background(px, y + h - 6) for px in range(fw)), "and before the bottom margin")
        # Rendered again from the figure: the same crop, byte for byte.
        again = self.path("again.png")
        self.assertEqual(run("shot", "--scenario-from", cut, "-o", again).returncode, 0)
        self.assertEqual(open(cut, "rb").read(), open(again, "rb").read())
        # At another size the old rectangle means nothing: not cropped.
        bigger = self.path("bigger.png")
        self.assertEqual(run("shot", "--scenario-from", cut, "--size", "800x600", "-o", bigger).returncode, 0)
        self.assertEqual(png_pixels(bigger)[:2], (800, 600))

    def test_a_cropped_sequence_has_one_size_and_transparent_crops_by_alpha(self):
        out = self.path("seq.png")
        r = run("shot", "--preset", "matrix-nonsense", "--size", "320x240", "--layout", "single", "--methods", "slerp",
                "--frames", "4", "--transparent", "--crop", "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        sizes = {png_pixels(self.path("seq-%04d.png" % i))[:2] for i in range(4)}
        self.assertEqual(len(sizes), 1, sizes)
        (w, h), = sizes
        self.assertLess(w * h, 320 * 240)
        for i in range(4):
            _, _, px = png_pixels(self.path("seq-%04d.png" % i))
            self.assertEqual(px[3::4][0], 0, "a transparent margin")

    def test_bad_crop_options_exit_2(self):
        for args, words in [(["--crop-margin", "4"], "--crop-margin: only with --crop"),
                            (["--crop", "--crop-margin", "-1"], "--crop-margin -1: expected a whole number"),
                            (["--crop", "--crop-margin", "2.5"], "--crop-margin 2.5: expected a whole number")]:
            r = run("shot", *args, "-o", self.path("x.png"))
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            self.assertIn(words, r.stderr)
            self.assertFalse(os.path.exists(self.path("x.png")))


if __name__ == "__main__":
    args = sys.argv[1:]
    ATTITUDE = args[args.index("--attitude") + 1]
    FAKE_GL = args[args.index("--fake-gl-dir") + 1]
    unittest.main(argv=[sys.argv[0]], verbosity=2)
