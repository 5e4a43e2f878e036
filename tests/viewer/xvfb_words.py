#!/usr/bin/env python3
"""What a class reads on the viewer's screen, under Xvfb (ctest label
`viewer`): the defects of the classroom issue that are words and places,
each checked in the running window.

The words are the viewer's --print-text lines, read back from what it drew
(viewer/screen_text.hpp: ImGui's glyph quads, the frame's labels) at each
F12; the places are --print-fields' panel, frame and viewport lines; input
goes through xdotool, the X server and GLFW as a user's does.

  LongWay        W: the slerp label counts the long way (236.2 of 315 at 0.75)
  AuthoredOrder  a key written in zyx, interpolated in xyz, says so
  GimbalRings    each ring named, the lock banner whole, rings clipped to
                 their viewport however far one zooms
  RoundOff       Ctrl+R says what it does; a plain click keeps the camera
  Numbers        no -0.00 anywhere, a typed 30 degrees reads 30
  ExportName     an edited preset is exported under a name of its own
  Plots          titles, a printed range, a t axis, hover gives t
  Glyphs         every character drawn has a glyph (a refusal's norm bars too),
                 each drawn texel for pixel on whole pixels (crisp)
  Layout         no panel over a viewport at any size, after a resize too;
                 the panels opaque

  xvfb-run -a -s "-screen 0 1700x1000x24" xvfb_words.py --attitude BIN --backend gl
"""
import os
import re
import shutil
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xvfb_viewer  # noqa: E402
import xvfb_input  # noqa: E402
from xvfb_input import InputHelpers  # noqa: E402
from xvfb_viewer import crop, differing_fraction, xdotool  # noqa: E402

ARGS = None
EVERY_PANEL = "time,keys,methods,observer,model,readouts,plots,pipeline"
RECT = r"(-?\d+),(-?\d+) (\d+)x(\d+)"


class Words(InputHelpers):
    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        xvfb_viewer.ARGS = ARGS
        xvfb_input.ARGS = ARGS

    def tearDown(self):
        self.stop()

    def words(self, keys="F12"):
        """F12; the panels' and the frame's lines drawn in that frame, and
        the lines that drew a character without its glyph."""
        start = len(self.viewer.all_lines)
        self.screenshot_path(keys)
        lines = [line.rstrip("\n") for line in self.viewer.all_lines[start:]]
        self.last_lines = lines

        def after(prefix):
            return [line[len(prefix):] for line in lines if line.startswith(prefix)]

        return (after("attitude view: panel text: "), after("attitude view: frame text: "),
                [line for line in lines if line.startswith("attitude view: no glyph")])

    def words_until(self, wanted):
        """words() again until `wanted(panel lines)` holds (or the timeout)."""
        deadline = time.monotonic() + ARGS.timeout
        while True:
            found = self.words()
            if wanted(found[0]) or time.monotonic() > deadline:
                return found
            time.sleep(0.5)

    def type_spec(self, spec):
        """K0's spec field: `spec` typed over it, then Enter."""
        self.click_field("K0.spec")
        names = {":": "colon", ",": "comma", ".": "period", "-": "minus"}
        self.fast_keys("ctrl+a", *[names.get(c, c) for c in spec], "Return")

    def glyphs(self):
        """(drawn, resampled) glyphs of the panels at the last words()."""
        for line in self.last_lines:
            m = re.match(r"attitude view: panel glyphs: (\d+) drawn, (\d+) resampled$", line)
            if m:
                return int(m.group(1)), int(m.group(2))
        self.fail(f"no glyph count in {self.last_lines}")

    def rects(self, kind):
        """The latest rectangle of each `kind` (panel, viewport) printed so far."""
        found = {}
        for line in list(self.viewer.all_lines):
            m = re.match(rf"attitude view: {kind} (\S+) at {RECT}$", line.strip())
            if m:
                found[m.group(1)] = tuple(int(v) for v in m.groups()[1:])
        return found

    def latest_frame(self):
        frame = None
        for line in list(self.viewer.all_lines):
            m = re.match(r"attitude view: frame (\d+)x(\d+) at (\d+),(\d+) of the window", line.strip())
            if m:
                w, h, x, y = (int(v) for v in m.groups())
                frame = (x, y, w, h)
        return frame


def overlap(a, b):
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    return max(0, min(ax + aw, bx + bw) - max(ax, bx)) * max(0, min(ay + ah, by + bh) - max(ay, by))


class LongWay(Words, unittest.TestCase):
    def test_the_slerp_label_counts_the_long_way_past_half_way(self):
        # Keys 45 degrees apart about z, t = 0.75: the short way has turned
        # 33.75 of 45; the long way (W) 0.75 of 315 = 236.25 (it said 123.7
        # of 45.0: the angle between K0 and q(t), which wraps past 180).
        self.start("--print-text", "--set", "keys.from=axis:0,0,1:0", "--set", "keys.to=axis:0,0,1:45", "--set", "t=0.75",
                   size="1280x720")
        _, frame, _ = self.words()
        self.assertIn("33.8 of 45.0 deg", frame)
        self.key("w")
        _, frame, _ = self.words()
        turned = [line for line in frame if line.endswith(" of 315.0 deg")]
        self.assertEqual(len(turned), 1, frame)
        self.assertAlmostEqual(float(turned[0].split()[0]), 236.25, delta=0.051, msg=frame)


class AuthoredOrder(Words, unittest.TestCase):
    def test_a_key_written_in_another_order_says_so_in_the_angle_viewports(self):
        self.start("--print-text", "--set", "keys.from=fixed:zyx:30,40,50", size="1280x720")
        _, frame, _ = self.words()
        self.assertIn("K0 fixed zyx -> xyz", frame)
        self.stop()
        # The same key written in the method's order: nothing to say.
        self.start("--print-text", "--set", "keys.from=fixed:xyz:30,40,50", size="1280x720")
        _, frame, _ = self.words()
        self.assertFalse([line for line in frame if "->" in line], frame)


class GimbalRings(Words, unittest.TestCase):
    # The rings, their labels and the banner are the frame plan's
    # (overlays.gimbal_rings): frame text, in F12 and in attitude shot.
    def test_each_ring_is_named_and_the_lock_banner_is_whole(self):
        # 1280x720: the row's cells are 256 pixels wide; the banner was cut
        # off at "...turn abou" there.
        self.start("--print-text", "--preset", "gimbal-lock", size="1280x720")
        self.key("g")
        _, frame, _ = self.words()
        for ring in ("a (xyz x)", "b (xyz y)", "c (xyz z)"):
            self.assertIn(ring, frame)
        self.assertIn("GIMBAL LOCK: rings c and a turn about one line", " ".join(frame),
                      f"the banner is cut off: {frame}")
        # Away from the lock (t = 1: the middle angle is 45), no banner.
        self.key("End")
        _, frame, _ = self.words()
        self.assertFalse([line for line in frame if "GIMBAL" in line], frame)
        for ring in ("a (xyz x)", "b (xyz y)", "c (xyz z)"):
            self.assertIn(ring, frame)

    def test_in_a_small_window_at_a_projectors_scale_the_cues_stay_whole_and_once(self):
        # 1024x640 at 2x: the full labels overlapped each other at the lock
        # (two rings share their top) and the banner took most of the cell.
        self.start("--print-text", "--preset", "gimbal-lock", "--ui-scale", "2", size="1024x640")
        self.key("g")
        _, frame, _ = self.words()
        for short, full in (("a", "a (xyz x)"), ("b", "b (xyz y)"), ("c", "c (xyz z)")):
            self.assertEqual(frame.count(short) + frame.count(full), 1, f"{full!r} in {frame}")
        self.assertIn("GIMBAL", " ".join(frame))

    def test_the_rings_stay_in_their_viewport_however_far_one_zooms(self):
        self.start("--print-fields", "--preset", "gimbal-lock", size="1280x720")
        viewports = self.rects("viewport")
        fx, fy, fw, fh = self.frame
        x, y, w, h = viewports["fixed"]
        self.mouse_to(x + w // 2, y + h // 2)
        xdotool("click", "--repeat", "14", "--delay", "80", "4")  # the wheel: zoom in, x 0.9 a step
        time.sleep(1.5)
        _, without = self.screenshot()
        self.key("g")
        _, rings = self.screenshot()
        for name, (vx, vy, vw, vh) in viewports.items():
            cell = (vx - fx, vy - fy, vw, vh)
            changed = differing_fraction(crop(rings, cell), crop(without, cell), 40)
            if name == "fixed":
                self.assertGreater(changed, 0.01, "no rings drawn in the fixed viewport")
            else:
                self.assertEqual(changed, 0, f"a ring reaches into the {name} viewport")


class RoundOff(Words, unittest.TestCase):
    def test_ctrl_r_says_what_it_does_and_a_click_leaves_the_moon_as_it_is(self):
        self.start("--print-text", "--preset", "round-off", size="1280x720")
        self.key("ctrl+r")
        panels, _, _ = self.words()
        self.assertIn("reset: the round-off experiment is drawn as it was opened; nothing to reset", " ".join(panels))
        # Each series' drift at the end, whole (as a plot's overlay it was
        # cut off at the plot's edge: "orthonormalised: 0.014 at th").
        self.assertEqual(" ".join(panels).count(" at the end"), 8, panels)
        _, before = self.screenshot()
        x, y, w, h = self.frame
        self.mouse_to(x + w // 2, y + h // 2)
        xdotool("click", "1")
        time.sleep(0.8)
        panels, _, _ = self.words()
        _, after = self.screenshot()
        self.assertNotIn("left the scenario's arc", " ".join(panels))
        self.assertEqual(differing_fraction(before, after, 0), 0.0, "a plain click moved the round-off camera")


class Numbers(Words, unittest.TestCase):
    MINUS_ZERO = re.compile(r"(?<![\w.])-0(\.0+)?(?![\d.]*[1-9])(?!\d)")

    def test_no_number_on_screen_is_minus_zero(self):
        # Every panel open; readouts of the keys where round-off leaves
        # -1e-17 in a matrix or an angle (it printed "-0.00" and "-0.0000").
        for preset in ([], ["--preset", "gimbal-lock"], ["--preset", "up-vector-flip"], ["--preset", "sequence-loop"]):
            with self.subTest(preset=preset):
                self.start("--print-text", "--open", EVERY_PANEL, *preset, size="1600x900")
                panels, frame, _ = self.words()
                self.key("End")
                more_panels, more_frame, _ = self.words()
                self.stop()
                for line in panels + frame + more_panels + more_frame:
                    self.assertIsNone(self.MINUS_ZERO.search(line), f"{preset}: {line!r}")

    def test_a_key_typed_as_30_degrees_reads_30(self):
        # 30 degrees is 0.5235987755982988 rad, whose exact degrees are
        # 29.999999999999996: the spec line printed that.
        self.start("--print-text", "--print-fields", "--open", "keys", size="1280x800")
        self.type_spec("axis:0,0,1:30")
        panels, _, _ = self.words_until(lambda p: any(line.startswith("authored: axis") for line in p))
        authored = [line for line in panels if line.startswith("authored:")]
        self.assertEqual(authored, ["authored: axis   spec: axis:0,0,1:30"], panels)
        self.assertFalse([line for line in panels if re.search(r"\d\.\d{7,}", line)], "a number with more than six decimals")


class ExportName(Words, unittest.TestCase):
    def test_an_edited_preset_is_exported_under_a_name_of_its_own(self):
        self.start("--print-fields", "--preset", "gimbal-lock", "--open", "keys", size="1280x800")
        self.assertEqual(self.exported_keys()["name"], "gimbal-lock")
        scenario = self.type_30_into_k0s_first_angle()
        self.assertEqual(scenario["keys"]["from"], "fixed:xyz:30,90,0")
        self.assertEqual(scenario["name"], "gimbal-lock-edited")


class Plots(Words, unittest.TestCase):
    def test_each_plot_has_a_title_a_range_and_t_under_the_pointer(self):
        self.start("--print-text", "--print-fields", "--open", "plots", size="1600x900")
        panels, _, _ = self.words()
        for title in ("angular speed (deg per unit t)", "degrees from slerp", "determinant"):
            self.assertIn(title, panels)
        # The y range printed beside each plot (bottom, middle, top) and the
        # t axis under it; slerp's flat 0 degrees from itself sits on a range
        # of at least 5 degrees, not on a span of its own rounding.
        self.assertEqual(sum(1 for line in panels if re.fullmatch(r"0 +0\.5 +t = 1", line)), 3, panels)
        # Each plot's three numbers, top to bottom, under its title: from 0
        # (no value is negative here) to at least the plot's least span, so
        # slerp's flat lines (a constant speed, 0 degrees from itself, det 1)
        # read as flat, not as a span of their own rounding.
        for title, least in (("angular speed (deg per unit t)", 10), ("degrees from slerp", 5), ("determinant", 1)):
            at = panels.index(title)
            top, middle, bottom = (float(v) for v in panels[at + 1:at + 4])
            self.assertEqual(bottom, 0, panels[at:at + 4])
            self.assertGreaterEqual(top - bottom, least, panels[at:at + 4])
            self.assertAlmostEqual(middle, (top + bottom) / 2, msg=panels[at:at + 4])
        # The cursor at the current t: the white line's column, at t = 0.5
        # and after End (t = 1), half the plot's width further right.
        px, py, pw, ph = self.field("plots.0")
        cursors = []
        for keys in ([], ["End"]):
            if keys:
                self.key(*keys)
                time.sleep(0.8)
            _, (width, _, data) = self.grab_window(f"plots-{len(cursors)}.png")
            white = [sum(1 for row in range(py, py + ph) if min(data[(row * width + col) * 3:(row * width + col) * 3 + 3]) >= 190)
                     for col in range(px, px + pw)]
            best = max(range(pw), key=lambda i: white[i])
            self.assertGreater(white[best], ph // 2, "no white t cursor across the plot")
            cursors.append(px + best)
        self.assertAlmostEqual(cursors[1] - cursors[0], pw * 0.45, delta=pw * 0.08,
                               msg=f"the t cursor at t = 0.5 and 1: columns {cursors}")
        x, y, w, h = self.field("plots.1")  # degrees from slerp
        self.mouse_to(x + w // 4, y + h // 3)
        panels, _, _ = self.words()
        hovered = [line for line in panels if re.fullmatch(r"t = 0\.\d{3}", line)]
        self.assertEqual(len(hovered), 1, panels)
        # A quarter of the plot's width, less the numbers' column on its left.
        self.assertTrue(0.1 < float(hovered[0][4:]) < 0.3, hovered)
        self.assertTrue([line for line in panels if line.startswith("slerp") and line.split()[-1] == "0"], panels)


class Glyphs(Words, unittest.TestCase):
    def test_every_character_on_screen_has_a_glyph(self):
        # A narrow column prints the readouts in short ("°"); the round-off
        # and sequence panels and the refusal of a stretched matrix print
        # their own words. ProggyClean showed "?" for each of these.
        drawn_beyond_ascii = set()
        for size, preset in (("1024x640", []), ("1600x900", ["--preset", "sequence-loop"]),
                             ("1600x900", ["--preset", "round-off"])):
            with self.subTest(size=size, preset=preset):
                self.start("--print-text", "--open", EVERY_PANEL, *preset, size=size)
                panels, frame, missing = self.words()
                self.stop()
                self.assertEqual(missing, [], f"{size} {preset}")
                drawn_beyond_ascii |= {c for line in panels for c in line if ord(c) > 126}
        self.assertIn("°", drawn_beyond_ascii)

    def test_a_refused_matrix_reads_as_written(self):
        # The refusal names |M^T M - I| with a double bar, a superscript T
        # and a minus sign: it read "?M?M ? I?_F" in ProggyClean.
        self.start("--print-text", "--print-fields", "--open", "keys", size="1280x800")
        self.type_spec("matrix:2,0,0,0,1,0,0,0,1")
        panels, _, missing = self.words_until(lambda p: "not a rotation" in " ".join(p))
        self.assertEqual(missing, [])
        self.assertIn("\u2016M\u1d40M \u2212 I\u2016_F", " ".join(panels))

    def test_the_panels_text_is_drawn_texel_for_pixel_on_whole_pixels(self):
        # Crisp: each glyph is its atlas texels one to a pixel, at a whole
        # pixel. ImGui's default (three samples across, pens between pixels)
        # resampled every glyph and blurred it: "8" read as "0" in
        # "Frame 80.8 ms". At the start and after Ctrl+= (a new atlas).
        self.start("--print-text", size="1280x720")
        for step in ("at the start", "after Ctrl+="):
            with self.subTest(step=step):
                if step != "at the start":
                    self.key("ctrl+equal")
                    self.viewer.wait_for("attitude view: panels at 1.25x", ARGS.timeout)
                    time.sleep(0.5)
                self.words()
                drawn, resampled = self.glyphs()
                self.assertGreater(drawn, 500)
                self.assertEqual(resampled, 0, f"{resampled} of {drawn} glyphs resampled")

    def test_a_character_the_face_lacks_is_reported(self):
        # The check itself: a file name in a script the face does not cover
        # (DejaVu Sans Mono has no CJK) in the status line's refusal.
        work = tempfile.mkdtemp(prefix="attitude-glyphs-")
        self.addCleanup(shutil.rmtree, work, True)
        bad = os.path.join(work, "\u98db\u884c\u6a5f.glb")
        with open(bad, "wb") as f:
            f.write(b"not a glb")
        self.start("--print-text", "--drop", bad, size="1280x720")
        self.viewer.wait_for("attitude view: ", ARGS.timeout)
        time.sleep(1.0)
        _, _, missing = self.words()
        self.assertTrue(missing, "the CJK file name drew without a report")
        self.assertIn("panels", missing[0])


class Layout(Words, unittest.TestCase):
    def assert_nothing_over_the_frame(self, width, height, what):
        deadline = time.monotonic() + ARGS.timeout
        while time.monotonic() < deadline:
            frame, panels = self.latest_frame(), self.rects("panel")
            if frame and frame[2] + frame[0] <= width and frame[3] + frame[1] <= height and "attitude" in panels:
                break
            time.sleep(0.3)
        time.sleep(1.0)  # a few frames: the columns settle
        frame, panels, viewports = self.latest_frame(), self.rects("panel"), self.rects("viewport")
        self.assertEqual(set(panels), {"attitude", "Why", "status"}, what)
        for name, rect in panels.items():
            x, y, w, h = rect
            self.assertTrue(0 <= x and 0 <= y and x + w <= width and y + h <= height, f"{what}: {name} {rect} off the window")
            self.assertEqual(overlap(rect, frame), 0, f"{what}: {name} {rect} over the frame {frame}")
            for method, viewport in viewports.items():
                self.assertEqual(overlap(rect, viewport), 0, f"{what}: {name} {rect} over {method} {viewport}")
        for method, (x, y, w, h) in viewports.items():
            fx, fy, fw, fh = frame
            self.assertTrue(fx <= x and fy <= y and x + w <= fx + fw and y + h <= fy + fh, f"{what}: {method} outside the frame")
        self.assertGreater(frame[2] * frame[3], 0.3 * width * height, f"{what}: the frame is small: {frame}")
        return panels

    def test_the_panels_are_opaque(self):
        # ImGui's dark window background is #0f0f0f at alpha 0.94; drawn
        # opaque it is that colour exactly over the window's clear colour.
        # At 0.88 (before) it read (17, 18, 18) over the scenario's #20242a.
        self.start("--print-fields", size="1600x900")
        panels = self.assert_nothing_over_the_frame(1600, 900, "1600x900")
        _, grab = self.grab_window()
        x, y, w, h = panels["Why"]  # its foot is empty with the panels closed
        width, _, data = grab
        for px, py in ((x + w // 2, y + h - 12), (x + w // 3, y + h - 40)):
            i = (py * width + px) * 3
            self.assertEqual(tuple(data[i:i + 3]), (15, 15, 15), f"the Why panel at {px},{py}")

    def test_no_panel_is_over_a_viewport_at_any_size(self):
        for size in ("1024x640", "1280x720", "1600x900"):
            for preset in ([], ["--preset", "matrix-nonsense"]):
                with self.subTest(size=size, preset=preset):
                    self.start("--print-fields", "--open", EVERY_PANEL, *preset, size=size)
                    width, height = (int(v) for v in size.split("x"))
                    self.assert_nothing_over_the_frame(width, height, f"{size} {preset}")
                    self.stop()

    def test_after_the_window_shrinks_every_panel_is_on_it_and_beside_the_frame(self):
        self.start("--print-fields", "--open", EVERY_PANEL, size="1600x900")
        self.assert_nothing_over_the_frame(1600, 900, "1600x900")
        xdotool("windowsize", "--sync", self.window, "1024", "640")
        self.assert_nothing_over_the_frame(1024, 640, "shrunk to 1024x640")
        xdotool("windowsize", "--sync", self.window, "1500", "860")
        self.assert_nothing_over_the_frame(1500, 860, "grown to 1500x860")


def main():
    global ARGS
    ARGS, rest = xvfb_input.parse_arguments()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)


if __name__ == "__main__":
    main()
