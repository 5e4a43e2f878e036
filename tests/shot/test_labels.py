#!/usr/bin/env python3
"""The figures' labels and lines, measured in what attitude shot writes, at 1280x720,
1920x1080 and 3840x2160 on the default dark background, on white, and
transparent (laid over white and over black, as on a slide):

- legible: the contrast between the ink and what surrounds each glyph (the
  background, or the halo) is at least 4.5:1, WCAG 2's AA level for text;
- anti-aliased: a fair share of the glyphs' edge pixels lie between ink and
  surround (bitmap glyphs, as stb_easy_font drew them, have none);
- one size that scales with the image: the first line's ink is as tall as
  DejaVu Sans Mono's digits and capitals at the size the plan chose
  (scene/frame.hpp label_style), within 2 pixels and 3 % (opaque images).

Pixels come from ImageMagick (`convert`), the label's corner of the image only.

usage: test_labels.py --attitude BIN
"""
import os
import subprocess
import sys
import tempfile
import unittest

ATTITUDE = None
SIZES = [(1280, 720), (1920, 1080), (3840, 2160)]
LIGHT_INK, DARK_INK = (246, 246, 246), (0x1d, 0x21, 0x25)  # scene/frame.cpp label_inks


def run(*args):
    return subprocess.run([ATTITUDE, *args], capture_output=True, text=True, timeout=300)


def linear(c):
    c /= 255.0
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def luminance(p):
    return 0.2126 * linear(p[0]) + 0.7152 * linear(p[1]) + 0.0722 * linear(p[2])


def contrast(a, b):
    hi, lo = max(a, b), min(a, b)
    return (hi + 0.05) / (lo + 0.05)


def corner(path, w, h, under=None):
    """The top-left w x h pixels as rows of (r, g, b), laid over `under` when given."""
    cmd = ["convert", path]
    if under:
        cmd += ["-background", under, "-flatten"]
    cmd += ["-crop", f"{w}x{h}+0+0", "+repage", "-depth", "8", "rgb:-"]
    data = subprocess.run(cmd, capture_output=True, check=True, timeout=120).stdout
    assert len(data) == w * h * 3, (len(data), w, h)
    return [[tuple(data[(y * w + x) * 3:(y * w + x) * 3 + 3]) for x in range(w)] for y in range(h)]


def near(p, q, tolerance):
    return all(abs(a - b) <= tolerance for a, b in zip(p, q))


class Labels(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def measure(self, pixels, ink, size):
        """(contrast of ink against its surround, share of edge pixels between the
        two, height in rows of the first line's ink)."""
        h, w = len(pixels), len(pixels[0])
        is_ink = [[near(pixels[y][x], ink, 4) for x in range(w)] for y in range(h)]
        inks = [(x, y) for y in range(h) for x in range(w) if is_ink[y][x]]
        self.assertGreater(len(inks), 50, "no ink in the label's corner")
        # The surround: pixels `reach` steps (8-neighbour) from the nearest
        # ink, past the glyphs' own anti-aliased edges (which widen with the
        # size) and inside the halo's full width.
        reach = max(2, round(size / 18))
        dist = [[0 if is_ink[y][x] else -1 for x in range(w)] for y in range(h)]
        frontier = inks
        for step in range(1, reach + 1):
            nxt = []
            for x, y in frontier:
                for dx in (-1, 0, 1):
                    for dy in (-1, 0, 1):
                        u, v = x + dx, y + dy
                        if 0 <= u < w and 0 <= v < h and dist[v][u] < 0:
                            dist[v][u] = step
                            nxt.append((u, v))
            frontier = nxt
        ring = sorted(luminance(pixels[v][u]) for u, v in frontier)
        self.assertGreater(len(ring), 50)
        surround = ring[len(ring) // 2]
        ink_l = luminance(ink)
        # Edge pixels: 4-neighbours of ink that are not ink; "between" when
        # their luminance lies strictly inside (ink, surround).
        lo, hi = sorted((ink_l, surround))
        edges = between = 0
        for x, y in inks:
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                u, v = x + dx, y + dy
                if 0 <= u < w and 0 <= v < h and not is_ink[v][u]:
                    edges += 1
                    l = luminance(pixels[v][u])
                    between += lo + 0.02 * (hi - lo) < l < hi - 0.02 * (hi - lo)
        # The first line: rows from the first with ink to the first empty row after it.
        rows = [any(is_ink[y]) for y in range(h)]
        top = rows.index(True)
        bottom = top
        while bottom < h and rows[bottom]:
            bottom += 1
        return contrast(ink_l, surround), between / max(edges, 1), bottom - top

    def test_labels_are_legible_anti_aliased_and_scale_on_every_background(self):
        for w, h in SIZES:
            size = max(12, round(h / 40))
            pad = max(3, round(size / 3))
            # The first viewport's label: "matrix  t=0.50" over "det ...".
            region = (w // 5, pad + int(2.5 * size) + pad)
            for name, extra, unders in (("dark", [], [None]), ("white", ["--background", "#ffffff"], [None]),
                                        ("transparent", ["--transparent"], ["white", "black"])):
                out = os.path.join(self.dir.name, f"{name}-{w}.png")
                r = run("shot", "--size", f"{w}x{h}", *extra, "-o", out, "--quiet")
                self.assertEqual(r.returncode, 0, r.stderr)
                for under in unders:
                    ink = DARK_INK if name == "white" else LIGHT_INK
                    ratio, smooth, line = self.measure(corner(out, *region, under), ink, size)
                    what = f"{w}x{h} {name}{' over ' + under if under else ''}"
                    print(f"{what:32s} size {size:2d}: contrast {ratio:5.2f}, edges between {smooth:.2f}, "
                          f"first line {line} rows")
                    self.assertGreaterEqual(ratio, 4.5, what)
                    self.assertGreaterEqual(smooth, 0.25, f"{what}: the glyphs' edges are not anti-aliased")
                    # "matrix  t=0.50": capitals-height digits and the t's
                    # ascender reach about 0.76 em above the baseline, nothing
                    # descends below it. (Over a backdrop, the halo's soft
                    # outer edge has ink-grey pixels too: measured opaque only.)
                    if under is None:
                        self.assertAlmostEqual(line, 0.76 * size, delta=2 + 0.03 * size, msg=what)


class Lines(unittest.TestCase):
    """The overlay lines' width scales with the image (1.5 pixels per 720 rows)
    and their edges are smooth: across the world y axis, the coverage summed
    over a row (each pixel's share of the way from the background to the
    line's colour, in linear light) is the width asked for."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def width_across_y_axis(self, path, w, h):
        data = subprocess.run(["convert", path, "-crop", f"{w}x{h // 2}+0+0", "+repage", "-depth", "8", "rgb:-"],
                              capture_output=True, check=True, timeout=120).stdout
        green = lambda i: data[i + 1] > data[i] + 40 and data[i + 1] > data[i + 2] + 40
        top = next(y for y in range(h // 2) if any(green((y * w + x) * 3) for x in range(w)))
        row = top + max(4, h // 100)
        xs = [x for x in range(w) if green((row * w + x) * 3)]
        self.assertTrue(xs and xs[-1] - xs[0] < 20, f"one thin line in row {row}: {xs[:5]}...")
        bg_g = linear(data[(row * w + 2) * 3 + 1])
        line_g = 0.8  # scene/frame.cpp: the world y axis, linear (0.2, 0.8, 0.2)
        covered = 0.0
        for x in range(xs[0] - 3, xs[-1] + 4):
            covered += (linear(data[(row * w + x) * 3 + 1]) - bg_g) / (line_g - bg_g)
        partial = sum(1 for x in range(xs[0] - 3, xs[-1] + 4)
                      if 0.08 < (linear(data[(row * w + x) * 3 + 1]) - bg_g) / (line_g - bg_g) < 0.92)
        return covered, partial

    def test_lines_are_as_wide_as_the_image_asks_and_anti_aliased(self):
        only_axes = ["--layout", "single", "--methods", "slerp"] + [
            x for o in ("labels", "local_axes", "key_ghosts", "nose_path", "rotation_axis")
            for x in ("--set", f"overlays.{o}=false")]
        for w, h in SIZES:
            out = os.path.join(self.dir.name, f"axes-{w}.png")
            r = run("shot", "--size", f"{w}x{h}", *only_axes, "-o", out, "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            width, partial = self.width_across_y_axis(out, w, h)
            want = 1.5 * h / 720
            print(f"{w}x{h}: the world y axis covers {width:.2f} pixels across (asked {want:.2f}), "
                  f"{partial} partly covered pixels")
            self.assertAlmostEqual(width, want, delta=0.3 + 0.05 * want)
            self.assertGreaterEqual(partial, 1, "a hard-edged line")
        # And as wide as a scenario says.
        out = os.path.join(self.dir.name, "wide.png")
        r = run("shot", "--size", "1280x720", *only_axes, "--set", "overlays.line_width=6", "-o", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(self.width_across_y_axis(out, 1280, 720)[0], 6, delta=0.6)

    def test_sizes_in_points_are_drawn_at_the_dpi(self):
        only_axes = ["--set", "overlays.labels=false", "--set", "overlays.local_axes=false",
                     "--set", "overlays.nose_path=false", "--set", "overlays.rotation_axis=false",
                     "--set", "overlays.key_ghosts=false", "--methods", "slerp", "--layout", "single"]
        # 2 points at 216 dpi: 6 pixels.
        out = os.path.join(self.dir.name, "points.png")
        r = run("shot", "--size", "1280x720", *only_axes, "--dpi", "216", "--set", "overlays.line_width=2pt",
                "-o", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(self.width_across_y_axis(out, 1280, 720)[0], 6, delta=0.6)
        # 9 points at 300 dpi are 37.5 pixels: the same image as label_size=37.5.
        def pixels(*extra):
            path = os.path.join(self.dir.name, "label.png")
            r = run("shot", "--size", "1280x720", "--dpi", "300", *extra, "-o", path, "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            return subprocess.run(["convert", path, "rgba:-"], capture_output=True, check=True).stdout
        in_points = pixels("--set", "overlays.label_size=9pt")
        self.assertEqual(in_points, pixels("--set", "overlays.label_size=37.5"))
        self.assertNotEqual(in_points, pixels("--set", "overlays.label_size=18.75"))  # 9pt at 150 dpi
        # Points without a dpi are refused, and nothing is written.
        refused = os.path.join(self.dir.name, "refused.png")
        r = run("shot", "--set", "overlays.label_size=9pt", "-o", refused)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("overlays.label_size: 9pt is in points, which needs image.dpi", r.stderr)
        self.assertFalse(os.path.exists(refused))


if __name__ == "__main__":
    args = sys.argv[1:]
    ATTITUDE = os.path.abspath(args[args.index("--attitude") + 1])
    del args[args.index("--attitude"):args.index("--attitude") + 2]
    unittest.main(argv=[sys.argv[0], *args], verbosity=2)
