#!/usr/bin/env python3
"""The viewer's input at a classroom machine's frame rates, under Xvfb (ctest
label `viewer`): every key press and click that xdotool sends reaches the
panels though the viewer draws only five frames a second (--slow-frames 200),
forms of several numbers keep what was typed across Tab and apply on Enter,
a double click on a dragged number types into it, digits typed into a field
do not toggle methods (the shortcuts 1 to 5), Ctrl+A and slow typing reach a
field though the viewer went idle between keys, the start card opens a preset,
a Ctrl+click marks the picked vertex in every viewport and picks on any part
of the white fuselage; and --play plays,
a moving picture is drawn at --moving-samples (1 by default) while a still
window is at the scenario's samples again, and --print-input-times stamps a
press when its frame is presented.

Fields are aimed at by the viewer's --print-fields lines ("attitude view:
field NAME at X,Y WxH", window coordinates); the clicks and keys still go
through the X server, GLFW and the viewer's input queue.

  xvfb-run -a -s "-screen 0 1400x1200x24" xvfb_input.py --attitude BIN --backend gl
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xvfb_viewer  # noqa: E402  (the Viewer process, xdotool and image helpers)
from xvfb_viewer import ViewerHelpers, auto_cells, differing_fraction, xdotool  # noqa: E402

ARGS = None
FIELD = re.compile(r"attitude view: field (\S+) at (-?\d+),(-?\d+) (\d+)x(\d+)")


class InputHelpers(ViewerHelpers):
    def fields(self):
        """Every field's latest rectangle from the lines printed so far."""
        found = {}
        for line in list(self.viewer.all_lines):
            m = FIELD.match(line.strip())
            if m:
                found[m.group(1)] = tuple(int(v) for v in m.groups()[1:])
        return found

    def field(self, name, timeout=None):
        """A field's rectangle once it has settled: printed, and not moved
        for a second (a popup's first frame is laid out off screen; a column
        reflows when a panel opens)."""
        deadline = time.monotonic() + (timeout or ARGS.timeout)
        seen, since = None, None
        while time.monotonic() < deadline:
            f = self.fields().get(name)
            if f != seen:
                seen, since = f, time.monotonic()
            elif f and time.monotonic() - since > 1.0:
                return f
            time.sleep(0.1)
        self.fail(f"no field {name}; fields: {sorted(self.fields())}")

    def click(self, x, y, repeat=1):
        xdotool("mousemove", "--window", self.window, "--sync", str(x), str(y))
        xdotool("click", "--repeat", str(repeat), "--delay", "60", "1")

    def click_field(self, name, dx=8):
        x, y, w, h = self.field(name)
        self.click(x + dx, y + h // 2)

    def fast_keys(self, *keys):
        """Quicker than the frames: 20 ms apart, at 200 ms a frame."""
        xdotool("windowfocus", "--sync", self.window)
        xdotool("key", "--delay", "20", *keys)

    def type_fields(self, values):
        """Each value typed over a field's text, Tab to the next, Return after the last."""
        keys = []
        for i, v in enumerate(values):
            keys += ["ctrl+a", *[{"-": "minus", ".": "period"}.get(c, c) for c in v]]
            keys.append("Return" if i == len(values) - 1 else "Tab")
        self.fast_keys(*keys)

    def key_from_once_changed(self, before):
        """keys.from of the exported setup once it is no longer `before` (or at the timeout)."""
        deadline = time.monotonic() + ARGS.timeout
        while time.monotonic() < deadline:
            spec = self.exported_keys()["keys"]["from"]
            if spec != before:
                break
            time.sleep(1)
        return spec

    def type_30_into_k0s_first_angle(self):
        """A double click on K0's fixed angles (0, 90, 0), 30 typed, Enter:
        the exported setup once K0 has changed (or at the timeout)."""
        x, y, w, h = self.field("K0.angles")
        self.click(x + 10, y + h // 2, repeat=2)
        self.fast_keys("ctrl+a", "3", "0", "Return")
        deadline = time.monotonic() + ARGS.timeout
        while True:
            scenario = self.exported_keys()
            if scenario["keys"]["from"] != "fixed:xyz:0,90,0" or time.monotonic() > deadline:
                return scenario
            time.sleep(1)

    def exported_keys(self):
        _, scenario = self.export()
        return scenario


class SlowFrames(InputHelpers, unittest.TestCase):
    """At five frames a second, as a class's old laptop may draw the viewer."""

    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        xvfb_viewer.ARGS = ARGS
        if "observer" in self.id():
            # Tall: the keys panel above would push the observer's fields
            # below a 800-row window's bottom edge (the column scrolls).
            self.start("--slow-frames", "200", "--print-fields", "--open", "observer", size="1280x1150")
        else:
            self.start("--slow-frames", "200", "--print-fields", "--open", "keys", size="1280x800")

    def tearDown(self):
        self.stop()

    def choose_form(self, form):
        self.click_field("K0.edit-as", dx=20)
        self.click_field(f"K0.edit-as.{form}", dx=20)
        self.field(f"K0.{form}.0")

    def test_typing_tab_backspace_and_enter_in_a_quaternion_are_all_seen(self):
        self.choose_form("quat")
        before = self.exported_keys()
        # w: "123456789" and eight quick Backspaces leave "1"; Tab keeps it;
        # x: 1, y: 0, z: 0; Enter applies all four at once: 90 deg about x.
        self.click_field("K0.quat.0")
        keys = ["ctrl+a", *"123456789"] + ["BackSpace"] * 8 + ["Tab", "ctrl+a", "1", "Tab", "ctrl+a", "0", "Tab",
                                                                "ctrl+a", "0", "Return"]
        self.fast_keys(*keys)
        deadline = time.monotonic() + ARGS.timeout
        while True:
            scenario = self.exported_keys()
            if scenario["keys"]["from"] != before["keys"]["from"] or time.monotonic() > deadline:
                break
            time.sleep(1)
        spec = scenario["keys"]["from"]
        self.assertTrue(spec.startswith("quat:"), spec)
        q = [float(v) for v in spec.split(":", 1)[1].split(",")]
        half = math.sqrt(0.5)
        for got, want in zip(q, [half, half, 0, 0]):
            self.assertAlmostEqual(got, want, places=9, msg=f"K0 is {spec}: a key press was lost or Tab dropped a value")
        # The digits went to the field, not to the shortcuts (1 and 3 toggle methods).
        self.assertEqual(scenario["methods"], before["methods"])
        self.assertEqual(scenario["t"], before["t"])

    def test_a_quaternion_component_typed_with_an_exponent_keeps_its_e(self):
        # ImGui's double fields dropped the letter e: "1e-3" became "1-3",
        # read as 1, a 90-degree turn where 0.11 degrees was typed.
        self.choose_form("quat")
        before = self.exported_keys()["keys"]["from"]
        self.click_field("K0.quat.0")
        self.type_fields(["1", "1e-3", "-0", "+0"])
        spec = self.key_from_once_changed(before)
        self.assertTrue(spec.startswith("quat:"), spec)
        q = [float(v) for v in spec.split(":", 1)[1].split(",")]
        n = math.hypot(1, 1e-3)
        for got, want in zip(q, [1 / n, 1e-3 / n, 0, 0]):
            self.assertAlmostEqual(got, want, places=12, msg=f"K0 is {spec}")

    def test_a_number_the_grammar_refuses_is_refused_naming_its_field(self):
        self.choose_form("quat")
        before = self.exported_keys()["keys"]["from"]
        self.click_field("K0.quat.0")
        self.type_fields(["1", "1.2.3", "0", "0"])
        line = self.viewer.wait_for("attitude view: key 0: quaternion x: '1.2.3' is not a number", ARGS.timeout)
        self.assertIsNotNone(line, "no refusal naming the field")
        self.assertEqual(self.exported_keys()["keys"]["from"], before)

    def test_an_observer_eye_past_the_scenario_limit_is_refused_with_the_files_words(self):
        # It was taken: the viewports went blank and the export did not read back.
        before = self.exported_keys()["observer"]
        self.click_field("observer.0")
        self.type_fields(["1e13", "0", "0"])
        line = self.viewer.wait_for("attitude view: observer: EYE: 1e+13 is out of range (at most 1e+12 in magnitude)",
                                    ARGS.timeout)
        self.assertIsNotNone(line, "the eye at 1e13 was not refused")
        self.assertEqual(self.exported_keys()["observer"], before)

    def test_a_refused_matrix_stays_as_typed_and_says_why(self):
        self.choose_form("matrix")
        before = self.exported_keys()["keys"]["from"]
        self.click_field("K0.matrix.1")
        self.fast_keys("ctrl+a", "2", "Return")  # row 1 starts with 2: a stretch
        line = self.viewer.wait_for("attitude view: key 0: matrix: not a rotation", ARGS.timeout)
        self.assertIn("det", line)
        self.assertEqual(self.exported_keys()["keys"]["from"], before)
        # A rotation typed over all nine fields, row by row with Tab, is applied at once.
        self.click_field("K0.matrix.0")
        typed = ["0", "-1", "0", "1", "0", "0", "0", "0", "1"]
        self.type_fields(typed)
        spec = self.key_from_once_changed(before)
        self.assertEqual([float(v) for v in spec.split(":", 1)[1].split(",")], [float(v) for v in typed], spec)

    def test_a_matrix_typed_with_four_digits_takes_its_nearest_rotation(self):
        self.choose_form("matrix")
        before = self.exported_keys()["keys"]["from"]
        self.click_field("K0.matrix.0")
        self.type_fields(["0.866", "-0.5", "0", "0.5", "0.866", "0", "0", "0", "1"])  # Rz(30 deg), rounded
        self.assertIsNotNone(self.viewer.wait_for("attitude view: key 0: matrix: not a rotation", ARGS.timeout))
        self.assertEqual(self.exported_keys()["keys"]["from"], before)
        self.click_field("K0.matrix.nearest")
        spec = self.key_from_once_changed(before)
        values = [float(v) for v in spec.split(":", 1)[1].split(",")]
        self.assertTrue(spec.startswith("matrix:"), spec)
        c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
        for got, want in zip(values, [c, -s, 0, s, c, 0, 0, 0, 1]):
            self.assertAlmostEqual(got, want, delta=2e-4, msg=spec)

    def test_a_double_click_types_into_a_dragged_angle(self):
        scenario = self.type_30_into_k0s_first_angle()
        self.assertEqual(scenario["keys"]["from"], "fixed:xyz:30,90,0")
        self.assertEqual(len(scenario["methods"]), 5, "the digits toggled methods")

    def test_the_observer_form_keeps_each_field_across_tab(self):
        before = self.exported_keys()["observer"]
        self.click_field("observer.0")
        self.fast_keys("ctrl+a", "4", "Tab", "ctrl+a", "5", "Tab", "ctrl+a", "6", "Return")
        deadline = time.monotonic() + ARGS.timeout
        while time.monotonic() < deadline:
            observer = self.exported_keys()["observer"]
            if observer["eye"] != before["eye"]:
                break
            time.sleep(1)
        self.assertEqual(observer["eye"], [4, 5, 6])
        self.assertEqual(observer["coi"], before["coi"])


class IdleBetweenKeys(InputHelpers, unittest.TestCase):
    """At the viewer's own frame rate, with the viewer gone idle (waiting for
    events, drawing nothing) between a click and the keys, or between every
    key of a slow typist: the first event wakes it alone, the rest arrive in
    the frames after, split where quick keys never are."""

    SPEC = "fixed:zyx:10,20,30"
    NAMES = {":": "colon", ",": "comma"}

    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        xvfb_viewer.ARGS = ARGS
        self.start("--print-fields", "--open", "keys", size="1280x800")

    def tearDown(self):
        self.stop()

    def cpu_ticks(self):
        with open(f"/proc/{self.viewer.process.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return int(fields[11]) + int(fields[12])  # utime + stime

    def assert_idle_for(self, seconds):
        """The viewer draws nothing for `seconds` (a frame here is tens of ms of CPU)."""
        time.sleep(0.3)  # its last frames after the event
        before = self.cpu_ticks()
        time.sleep(seconds)
        used = (self.cpu_ticks() - before) / os.sysconf("SC_CLK_TCK")
        self.assertLess(used, 0.05 * seconds, "the viewer did not go idle: the test would not test waking")

    def spec_once_changed(self):
        deadline = time.monotonic() + ARGS.timeout
        while True:
            spec = self.exported_keys()["keys"]["from"]
            if spec != "fixed:xyz:0,90,0" or time.monotonic() > deadline:
                return spec
            time.sleep(0.5)

    def test_ctrl_a_after_the_viewer_went_idle_selects_the_field(self):
        # Ctrl woke the viewer alone; A's press, Ctrl's release and A's
        # release came in the next frame, and ImGui read A without Ctrl
        # (the field got "fxixed:..." from the caret at the click).
        self.click_field("K0.spec")
        self.assert_idle_for(0.7)
        self.fast_keys("ctrl+a", *[self.NAMES.get(c, c) for c in self.SPEC], "Return")
        self.assertEqual(self.spec_once_changed(), self.SPEC)

    def test_a_slow_typist_idle_between_every_key_loses_nothing(self):
        self.click_field("K0.spec")
        xdotool("windowfocus", "--sync", self.window)
        keys = ["ctrl+a", *[self.NAMES.get(c, c) for c in self.SPEC + "9"], "BackSpace", "Left", "Delete", "0",
                "End", "Return"]
        for k in keys:
            xdotool("key", k)
            time.sleep(0.3)  # past the four frames the viewer draws after an event
        self.assertEqual(self.spec_once_changed(), self.SPEC)


class StartCardAndPicking(InputHelpers, unittest.TestCase):
    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        xvfb_viewer.ARGS = ARGS
        self.start("--print-fields", size="1280x720")

    def tearDown(self):
        self.stop()

    def test_the_start_card_opens_a_preset_and_goes(self):
        self.field("start-card")
        self.click_field("start-card.gimbal-lock", dx=12)
        self.viewer.wait_for("attitude view: preset gimbal-lock", ARGS.timeout)
        # The card is gone: the next frames print no start-card field again,
        # and the keys are the preset's.
        count = sum(1 for line in self.viewer.all_lines if "field start-card " in line)
        time.sleep(1.0)
        self.key("Right")
        time.sleep(1.0)
        self.assertEqual(sum(1 for line in self.viewer.all_lines if "field start-card " in line), count)
        self.assertEqual(self.exported_keys()["name"], "gimbal-lock")

    def test_ctrl_click_marks_the_picked_vertex_in_every_viewport(self):
        _, before = self.screenshot()
        x, y = self.cell_centre(3)  # slerp
        xdotool("mousemove", "--window", self.window, "--sync", str(x), str(y))
        xdotool("keydown", "ctrl")
        xdotool("click", "1")
        xdotool("keyup", "ctrl")
        self.viewer.wait_for("attitude view: picked vertex ", ARGS.timeout)
        _, after = self.screenshot()
        cells = auto_cells(after[0], after[1], 5)
        from xvfb_viewer import crop
        for i, cell in enumerate(cells):
            changed = differing_fraction(crop(before, cell), crop(after, cell), 40)
            self.assertGreater(changed, 0.0002, f"viewport {i} shows no pick marker")
            self.assertLess(changed, 0.02, f"viewport {i} changed more than a marker would")


    def test_ctrl_click_anywhere_on_the_white_fuselage_picks_a_vertex(self):
        # Inside the fuselage's large triangles a pixel can be farther than
        # a pick radius from every vertex: a pick by vertex distance alone
        # said "no vertex within reach" there. The pick hits the triangle
        # under the cursor and takes its nearest vertex.
        _, image = self.screenshot()
        width, height, data = image
        cx, cy, cw, ch = auto_cells(width, height, 5)[3]  # slerp

        def white(x, y):
            i = (y * width + x) * 3
            r, g, b = data[i], data[i + 1], data[i + 2]
            return min(r, g, b) > 170 and max(r, g, b) - min(r, g, b) < 25

        inside = [(x, y) for y in range(cy + 3, cy + ch - 3, 3) for x in range(cx + 3, cx + cw - 3, 3)
                  if all(white(x + dx, y + dy) for dx in (-3, 0, 3) for dy in (-3, 0, 3))]
        self.assertGreater(len(inside), 20, "no white fuselage found in slerp's cell")
        inside.sort()
        for x, y in [inside[k * (len(inside) - 1) // 5] for k in range(6)]:
            with self.subTest(pixel=(x, y)):
                xdotool("mousemove", "--window", self.window, "--sync", str(self.frame[0] + x), str(self.frame[1] + y))
                time.sleep(0.3)
                xdotool("keydown", "ctrl")
                xdotool("click", "1")
                xdotool("keyup", "ctrl")
                line = self.viewer.wait_for("attitude view: ", ARGS.timeout)
                while not (line.startswith("attitude view: picked") or line.startswith("attitude view: no vertex")):
                    line = self.viewer.wait_for("attitude view: ", ARGS.timeout)
                self.assertTrue(line.startswith("attitude view: picked vertex "), f"at {x},{y}: {line}")
                self.assertIn(" in slerp: ", line)


class MovingFrames(InputHelpers, unittest.TestCase):
    """--play plays, a moving picture is drawn with --moving-samples (default
    1), and once still the window shows the scenario's samples again."""

    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        xvfb_viewer.ARGS = ARGS

    def tearDown(self):
        self.stop()

    def frames_and_samples(self, *extra):
        self.start("--print-frame-times", "--exit-after-frames", "14", *extra, size="1000x600")
        line = self.viewer.wait_for("attitude view: samples per pixel of those frames:", ARGS.timeout)
        self.assertIsNotNone(line, "no samples line at exit")
        return line.split(":", 2)[2].strip()

    def test_play_draws_moving_frames_at_the_moving_samples(self):
        # Started playing, every timed frame moves: 1 sample (default), or
        # what --moving-samples asks; paused, the scenario's 4.
        self.assertEqual(self.frames_and_samples("--play"), "1 in 12")
        self.stop()
        self.assertEqual(self.frames_and_samples("--play", "--moving-samples", "4"), "4 in 12")
        self.stop()
        self.assertEqual(self.frames_and_samples(), "4 in 12")

    def test_print_input_times_says_when_a_press_was_shown(self):
        # The benchmark's clock (tools/bench/input_latency.py): CLOCK_MONOTONIC,
        # after the press was sent and before the line was read.
        self.start("--play", "--print-input-times", size="1000x600")
        xdotool("windowfocus", "--sync", self.window)
        sent = time.monotonic()
        xdotool("key", "F9")
        line = self.viewer.wait_for("attitude view: key 298 shown at ", ARGS.timeout)
        read = time.monotonic()
        self.assertIsNotNone(line, "no line for the press")
        shown = float(line.rsplit(" ", 1)[1])
        self.assertLess(sent, shown)
        self.assertLess(shown, read)

    def test_a_still_window_shows_the_scenarios_samples(self):
        self.start("--play", size="1000x600")
        time.sleep(1.5)
        self.key("space")  # pause
        time.sleep(1.5)
        _, still = self.grab_window("still.png")
        _, f12 = self.screenshot()  # the frame's own plan, at the scenario's samples
        from xvfb_viewer import crop
        x, y, w, h = self.frame
        window_frame = crop(still, (x, y, w, h))
        # A one-sample frame differs from the four-sample image in about 1.3 %
        # of its pixels by more than 16 levels (attitude shot of this frame at
        # image.samples=1 and 4); the still frame only where edges land at the
        # frame's offset in the window (under 0.3 %, as in xvfb_viewer).
        self.assertLess(differing_fraction(window_frame, f12, 16), 0.003, "the still window is not at full samples")


class Presentation(InputHelpers, unittest.TestCase):
    """The Vulkan window shows its frames through a swapchain or through X11
    shared memory (--vk-present; render/x11_shm_present.hpp): lavapipe on
    Xvfb, which has no DRI3, takes shared memory by default, and either way
    the window shows the frame F12 saves (colours in the right channels)."""

    MODES = {"auto": "shown through X11 shared memory", "x11-shm": "shown through X11 shared memory",
             "swapchain": "shown by a swapchain"}

    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        xvfb_viewer.ARGS = ARGS
        if ARGS.backend != "vulkan":
            self.skipTest("the Vulkan window's presentation")

    def tearDown(self):
        self.stop()

    def test_each_presentation_is_the_one_asked_for(self):
        for mode, says in self.MODES.items():
            with self.subTest(mode=mode):
                try:
                    self.start("--vk-present", mode, "--print-frame-times", "--exit-after-frames", "4", size="800x500")
                    line = self.viewer.wait_for("attitude view: drawn by Vulkan", ARGS.timeout)
                    self.assertIsNotNone(line, "no 'drawn by' line at exit")
                    self.assertIn(says, line)
                finally:
                    self.stop()  # before the next start: xdotool finds windows by name

    def test_without_mit_shm_auto_takes_the_swapchain_and_x11_shm_says_why(self):
        # An X server of its own, with MIT-SHM switched off.
        base = ["xvfb-run", "-a", "-s", "-screen 0 800x600x24 -extension MIT-SHM", ARGS.attitude, "view", "--backend",
                "vulkan", "--size", "640x400", "--exit-after-frames", "3", "--print-frame-times"]
        r = subprocess.run(base, capture_output=True, text=True, timeout=ARGS.timeout)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("shown by a swapchain)", r.stdout)
        r = subprocess.run(base + ["--vk-present", "x11-shm"], capture_output=True, text=True, timeout=ARGS.timeout)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertEqual(r.stderr.strip(), "attitude: error: Vulkan: the window's frames cannot be shown through X11 "
                         "shared memory (--vk-present x11-shm): the X server has no MIT-SHM extension")

    def test_the_window_shows_what_f12_saves_through_each_presentation(self):
        from xvfb_viewer import crop
        for mode in ("x11-shm", "swapchain"):
            with self.subTest(mode=mode):
                try:
                    self.start("--vk-present", mode, size="1000x600")
                    time.sleep(1.0)
                    _, shown = self.grab_window(f"shown-{mode}.png")
                    _, f12 = self.screenshot()
                    x, y, w, h = self.frame
                    # The same sRGB bytes both ways: they differ only where the
                    # frame's edges land at its offset in the window (as in
                    # MovingFrames). Red and blue swapped: 4.5 % of the pixels.
                    self.assertLess(differing_fraction(crop(shown, (x, y, w, h)), f12, 16), 0.003,
                                    f"the window ({mode}) does not show the frame F12 saves")
                finally:
                    self.stop()


class PanelsFit(InputHelpers, unittest.TestCase):
    """Every panel open, nothing in a column reaches past its edge (the columns
    have no horizontal scrollbar, so it would be cut off): the viewer's
    --print-fields says "panel NAME cuts off content N pixels past its edge"."""

    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        xvfb_viewer.ARGS = ARGS

    def tearDown(self):
        self.stop()

    def test_no_panel_cuts_off_its_content(self):
        every_panel = "time,keys,methods,observer,model,readouts,plots,pipeline"
        for size in ("1024x640", "1280x720", "1600x900"):
            for preset in ([], ["--preset", "sequence-loop"], ["--preset", "round-off"], ["--preset", "euler-wobble"]):
                with self.subTest(size=size, preset=preset):
                    self.start("--print-fields", "--open", every_panel, *preset, size=size)
                    time.sleep(1.5)  # a few frames: the columns settle their scrollbars
                    cut = [line for line in self.viewer.all_lines if "cuts off content" in line]
                    self.stop()
                    self.assertEqual(cut, [], f"{size} {preset}")

    def test_no_panel_cuts_off_its_content_at_a_projectors_scale(self):
        # Two columns of panels sized for 1.5 or 2 do not fit beside the frame
        # in these windows: one column holds both (viewer_state.hpp,
        # DockLayout). Before, 1280x720 at 1.5 cut 85 and 96 pixels off.
        every_panel = "time,keys,methods,observer,model,readouts,plots,pipeline"
        for size, scale in (("1024x640", "1.5"), ("1024x640", "2"), ("1280x720", "1.5"), ("1280x720", "2"),
                            ("1600x900", "1.5"), ("1600x900", "2")):
            for preset in ([], ["--preset", "round-off"]):
                with self.subTest(size=size, scale=scale, preset=preset):
                    self.start("--print-fields", "--open", every_panel, "--ui-scale", scale, *preset, size=size)
                    time.sleep(1.5)
                    cut = [line for line in self.viewer.all_lines if "cuts off content" in line]
                    self.stop()
                    self.assertEqual(cut, [], f"{size} at {scale} {preset}")


def parse_arguments():
    """(ARGS, the rest for unittest): the options of every Xvfb viewer test file."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--attitude", required=True)
    parser.add_argument("--backend", default="gl", choices=["gl", "vulkan"])
    parser.add_argument("--timeout", type=float, default=120)
    parser.add_argument("--keep", action="store_true")
    args, rest = parser.parse_known_args()
    args.artifacts = None
    return args, rest


def main():
    global ARGS
    ARGS, rest = parse_arguments()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)


if __name__ == "__main__":
    main()
