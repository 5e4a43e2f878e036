#!/usr/bin/env python3
"""The viewer end to end under a virtual X display (ctest label `viewer`).

Cases (--case):
  session   start `attitude view` on one backend; wait for its window and its
            first frame; F12 screenshots must show five viewports and change
            after Right (step), Space (play, then pause) and P (next preset);
            Ctrl+E exports the setup, and the project's golden harness
            (`attitude golden run`, SSIM included) passes the viewer's own
            F12 screenshot as the golden of that scenario; the screen grab
            shows the window with its panels; Escape closes the viewer with
            exit status 0 and the setup written by --export-on-exit.
            Also: left-drag orbits (F12 changes, the exported eye moves at
            the same distance from the COI), the wheel zooms (distance x
            0.9), Ctrl+click picks a vertex (stdout line), --drop of a good
            .glb replaces the model and of a bad one keeps it (message, F12
            unchanged, still running), fifty drops leave the device holding
            what one did, and --preset round-off shows the
            moon as `attitude shot` of its export draws it, with the plots.
  fallback  no display: exit 1 with a message naming the problem; with
            --fallback PATH exit 0 and PATH written by the headless renderer.

Run the session case under xvfb-run (tests/viewer/CMakeLists.txt does):
  xvfb-run -a -s "-screen 0 1600x1000x24" xvfb_viewer.py --attitude BIN --backend gl
"""
import argparse
import json
import os
import queue
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

ARGS = None
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# The scenario's background, #20242a: a pixel farther than this from it is
# something drawn (aircraft, overlay, label).
BACKGROUND = (0x20, 0x24, 0x2A)


def rgb_pixels(path):
    """(width, height, bytes RGB) of a PNG, through ImageMagick."""
    size = subprocess.run(["identify", "-format", "%w %h", path], check=True, capture_output=True, text=True).stdout
    width, height = (int(v) for v in size.split())
    data = subprocess.run(["convert", path, "-alpha", "off", "-depth", "8", "rgb:-"], check=True,
                          capture_output=True).stdout
    assert len(data) == width * height * 3, (path, len(data), width, height)
    return width, height, data


def differing_fraction(a, b, threshold):
    """The fraction of pixels with some channel differing by more than threshold (the golden rule)."""
    wa, ha, da = a
    wb, hb, db = b
    assert (wa, ha) == (wb, hb), f"sizes differ: {wa}x{ha} and {wb}x{hb}"
    if da == db:
        return 0.0
    differing = 0
    for i in range(0, len(da), 3):
        if abs(da[i] - db[i]) > threshold or abs(da[i + 1] - db[i + 1]) > threshold or abs(da[i + 2] - db[i + 2]) > threshold:
            differing += 1
    return differing / (wa * ha)


def golden_run(attitude, backend, scenario_path, screenshot_path, name="viewer-export"):
    """The project's golden harness on the viewer's screenshot: the exported
    scenario as NAME.json and the F12 image as its golden NAME.BACKEND.png
    (docs/golden.md; the driver record is optional, its absence only noted).
    Returns (exit status, output): 0 when `attitude shot`'s render of the
    scenario is within its golden tolerance (threshold, fraction and SSIM)."""
    work = tempfile.mkdtemp(prefix="attitude-view-golden-")
    try:
        goldens = os.path.join(work, "goldens")
        os.mkdir(goldens)
        shutil.copy(scenario_path, os.path.join(goldens, f"{name}.json"))
        shutil.copy(screenshot_path, os.path.join(goldens, f"{name}.{backend}.png"))
        r = subprocess.run([attitude, "golden", "run", goldens, "--backend", backend, "--results",
                            os.path.join(work, "results")], capture_output=True, text=True, timeout=600)
        return r.returncode, r.stdout + r.stderr
    finally:
        if not (ARGS and ARGS.keep):
            shutil.rmtree(work, ignore_errors=True)


def auto_cells(width, height, n):
    """docs/scenarios.md's auto layout, from its rule: the number of columns
    that makes a cell's smaller side largest (a tie: fewer rows), cells row
    by row, split at col * width // cols and row * height // rows."""
    best, best_cols = -1.0, n
    for cols in range(1, n + 1):
        rows = (n + cols - 1) // cols
        side = min(width / cols, height / rows)
        if side >= best - 1e-9:
            best, best_cols = side, cols
    rows = (n + best_cols - 1) // best_cols
    cells = []
    for m in range(n):
        c, r = m % best_cols, m // best_cols
        x0, x1 = c * width // best_cols, (c + 1) * width // best_cols
        y0, y1 = r * height // rows, (r + 1) * height // rows
        cells.append((x0, y0, x1 - x0, y1 - y0))
    return cells


def drawn_fraction_in(image, rect):
    """The fraction of the pixels of rect (x, y, w, h) that are not background."""
    width, _, data = image
    x0, y0, w, h = rect
    count = total = 0
    for y in range(y0, y0 + h, 2):
        for x in range(x0, x0 + w, 2):
            i = (y * width + x) * 3
            total += 1
            if abs(data[i] - BACKGROUND[0]) + abs(data[i + 1] - BACKGROUND[1]) + abs(data[i + 2] - BACKGROUND[2]) > 24:
                count += 1
    return count / max(total, 1)


def crop(image, rect):
    """The (width, height, rgb bytes) of rect (x, y, w, h) of an image."""
    width, _, data = image
    x0, y0, w, h = rect
    rows = [data[((y0 + y) * width + x0) * 3:((y0 + y) * width + x0 + w) * 3] for y in range(h)]
    return w, h, b"".join(bytes(r) for r in rows)


def drawn_fraction_per_column(image, columns):
    """For each of `columns` equal vertical strips, the fraction of pixels that are not background."""
    width, height, data = image
    counts = [0] * columns
    for y in range(0, height, 2):
        row = y * width * 3
        for x in range(0, width, 2):
            i = row + x * 3
            if abs(data[i] - BACKGROUND[0]) + abs(data[i + 1] - BACKGROUND[1]) + abs(data[i + 2] - BACKGROUND[2]) > 24:
                counts[x * columns // width] += 1
    per_column = (width // 2 // columns) * (height // 2)
    return [c / per_column for c in counts]


class Viewer:
    """An `attitude view` process, its stdout lines collected by a thread."""

    def __init__(self, args, cwd):
        self.lines = queue.Queue()
        self.all_lines = []
        self.process = subprocess.Popen(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.stderr = []
        self.readers = [threading.Thread(target=self._read, args=(self.process.stdout, self.lines), daemon=True),
                        threading.Thread(target=self._collect, args=(self.process.stderr,), daemon=True)]
        for reader in self.readers:
            reader.start()

    def _read(self, stream, out):
        for line in stream:
            self.all_lines.append(line)
            out.put(line.rstrip("\n"))

    def _collect(self, stream):
        for line in stream:
            self.stderr.append(line)

    def wait_for(self, prefix, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.2)
            except queue.Empty:
                if self.process.poll() is not None and self.lines.empty():
                    break
                continue
            if line.startswith(prefix):
                return line
        raise AssertionError(f"no line starting {prefix!r} within {timeout} s; stdout: {''.join(self.all_lines)!r} "
                             f"stderr: {''.join(self.stderr)!r} exit: {self.process.poll()}")

    def kill(self):
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
        # The reader threads see end of file once the process is gone; the
        # pipes are closed after them rather than left to the collector.
        for reader in self.readers:
            reader.join(timeout=5)
        for stream in (self.process.stdout, self.process.stderr):
            try:
                stream.close()
            except (OSError, ValueError):
                pass


def xdotool(*args, timeout=30):
    return subprocess.run(["xdotool", *args], check=True, capture_output=True, text=True, timeout=timeout).stdout.strip()


def send_wm_delete_window(window_id):
    """What a window manager's close button does: a WM_DELETE_WINDOW client
    message (xdotool's windowclose destroys the window instead, which no
    desktop does). Through libX11 with ctypes: Xvfb runs no window manager."""
    import ctypes
    import ctypes.util

    x11 = ctypes.cdll.LoadLibrary(ctypes.util.find_library("X11") or "libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XInternAtom.restype = ctypes.c_ulong
    x11.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x11.XSendEvent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_long, ctypes.c_void_p]
    x11.XFlush.argtypes = [ctypes.c_void_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]

    class ClientMessage(ctypes.Structure):
        _fields_ = [("type", ctypes.c_int), ("serial", ctypes.c_ulong), ("send_event", ctypes.c_int),
                    ("display", ctypes.c_void_p), ("window", ctypes.c_ulong), ("message_type", ctypes.c_ulong),
                    ("format", ctypes.c_int), ("data", ctypes.c_long * 5)]

    class Event(ctypes.Union):
        _fields_ = [("message", ClientMessage), ("pad", ctypes.c_long * 24)]

    display = x11.XOpenDisplay(None)
    assert display, "XOpenDisplay failed"
    event = Event()
    event.message.type = 33  # ClientMessage
    event.message.window = int(window_id)
    event.message.message_type = x11.XInternAtom(display, b"WM_PROTOCOLS", 0)
    event.message.format = 32
    event.message.data[0] = x11.XInternAtom(display, b"WM_DELETE_WINDOW", 0)
    event.message.data[1] = 0  # CurrentTime
    x11.XSendEvent(display, int(window_id), 0, 0, ctypes.byref(event))
    x11.XFlush(display)
    x11.XCloseDisplay(display)


class ViewerHelpers:
    """Keys, mouse, screenshots and exports for a test that has self.viewer,
    self.window (after start()), self.dir and self.shots."""

    def start(self, *extra, size="1000x600"):
        self.dir = tempfile.mkdtemp(prefix=f"attitude-view-{ARGS.backend}-")
        self.shots = os.path.join(self.dir, "shots")
        os.mkdir(self.shots)
        self.viewer = Viewer([ARGS.attitude, "view", "--backend", ARGS.backend, "--size", size, "--screenshot-dir",
                              self.shots, *extra], cwd=self.dir)
        self.viewer.wait_for("attitude view: first frame ", ARGS.timeout)
        self.read_frame()
        self.window = xdotool("search", "--sync", "--name", "^attitude view", timeout=ARGS.timeout).split()[0]

    def read_frame(self):
        """The frame between the docked columns: self.frame = (x, y, w, h) in the window."""
        line = self.viewer.wait_for("attitude view: frame ", ARGS.timeout)
        m = re.match(r"attitude view: frame (\d+)x(\d+) at (\d+),(\d+) of the window", line)
        self.assertIsNotNone(m, line)
        w, h, x, y = (int(v) for v in m.groups())
        self.frame = (x, y, w, h)

    def cell_centre(self, index, count=5):
        """Window coordinates of the centre of viewport `index` of `count`."""
        x, y, w, h = auto_cells(self.frame[2], self.frame[3], count)[index]
        return self.frame[0] + x + w // 2, self.frame[1] + y + h // 2

    def stop(self):
        if not hasattr(self, "viewer"):
            return
        self.viewer.kill()
        if ARGS.keep:
            print(f"kept {self.dir}", file=sys.stderr)
        else:
            shutil.rmtree(self.dir, ignore_errors=True)

    def key(self, *keys):
        # Sent to the focused window: Xvfb has no window manager, so the
        # viewer's window gets focus explicitly first.
        xdotool("windowfocus", "--sync", self.window)
        xdotool("key", "--delay", "60", *keys)

    def screenshot_path(self, keys="F12"):
        self.key(keys)
        line = self.viewer.wait_for("attitude view: screenshot ", ARGS.timeout)
        path = line.split("attitude view: screenshot ", 1)[1].strip()
        self.assertTrue(os.path.isfile(path), path)
        return path

    def screenshot(self):
        path = self.screenshot_path()
        return path, rgb_pixels(path)

    def grab_window(self, name="grab.png"):
        """What the X server shows of the window (ImageMagick's import): its path and pixels."""
        grab = os.path.join(self.dir, name)
        geometry = xdotool("getwindowgeometry", "--shell", self.window)
        g = dict(line.split("=", 1) for line in geometry.splitlines())
        subprocess.run(["import", "-window", "root", "-crop", f"{g['WIDTH']}x{g['HEIGHT']}+{g['X']}+{g['Y']}", "+repage", grab],
                       check=True, timeout=ARGS.timeout)
        return grab, rgb_pixels(grab)

    def export(self):
        """Ctrl+E: the setup as the viewer's scenario file, parsed."""
        self.key("ctrl+e")
        self.viewer.wait_for("attitude view: exported the setup to ", ARGS.timeout)
        path = os.path.join(self.dir, "attitude-view.json")
        with open(path) as f:
            return path, json.load(f)

    def mouse_to(self, x, y):
        """Window coordinates (the frame's pixels: no high DPI under Xvfb)."""
        xdotool("mousemove", "--window", self.window, "--sync", str(x), str(y))
        time.sleep(0.3)  # a frame or two, so that ImGui sees the position

    def pick_near_cell_centre(self, cell):
        """Ctrl+clicks around a cell's centre until one picks a vertex: its stdout line, or None."""
        cx, cy = self.cell_centre(cell)
        for dx, dy in ((0, 0), (4, 0), (-4, 0), (0, 4), (0, -4), (8, 8), (-8, -8), (12, 0), (-12, 0)):
            self.mouse_to(cx + dx, cy + dy)
            xdotool("keydown", "ctrl")
            time.sleep(0.2)
            xdotool("click", "1")
            time.sleep(0.2)
            xdotool("keyup", "ctrl")
            line = self.viewer.wait_for("attitude view: ", ARGS.timeout)
            if line.startswith("attitude view: picked vertex "):
                return line
            self.assertEqual(line, "attitude view: no vertex within reach of the mouse")
        return None

    def assert_quits_cleanly(self):
        self.key("Escape")
        try:
            status = self.viewer.process.wait(timeout=ARGS.timeout)
        except subprocess.TimeoutExpired:
            self.fail("the viewer did not exit after Escape")
        time.sleep(0.2)
        self.assertEqual(status, 0, "".join(self.viewer.stderr))


def distance(a, b):
    return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5


class ViewerSession(ViewerHelpers, unittest.TestCase):
    def setUp(self):
        self.assertTrue(os.environ.get("DISPLAY"), "run under xvfb-run")
        self.dir = tempfile.mkdtemp(prefix=f"attitude-view-{ARGS.backend}-")
        self.shots = os.path.join(self.dir, "shots")
        os.mkdir(self.shots)
        self.exported_on_exit = os.path.join(self.dir, "on-exit.json")
        self.viewer = Viewer([ARGS.attitude, "view", "--backend", ARGS.backend, "--size", "1500x860", "--screenshot-dir",
                              self.shots, "--export-on-exit", self.exported_on_exit], cwd=self.dir)

    def tearDown(self):
        self.viewer.kill()
        if ARGS.keep:
            print(f"kept {self.dir}", file=sys.stderr)
        else:
            shutil.rmtree(self.dir, ignore_errors=True)

    def assert_five_viewports(self, image, what):
        drawn = [drawn_fraction_in(image, cell) for cell in auto_cells(image[0], image[1], 5)]
        for i, fraction in enumerate(drawn):
            self.assertGreater(fraction, 0.01, f"{what}: viewport {i} shows nothing (drawn fractions {drawn})")

    def test_keys_screenshots_export_and_close(self):
        first = self.viewer.wait_for("attitude view: first frame ", ARGS.timeout)
        self.assertIn("OpenGL" if ARGS.backend == "gl" else "Vulkan", first)
        self.read_frame()
        self.window = xdotool("search", "--sync", "--name", "^attitude view", timeout=ARGS.timeout).split()[0]
        # Docked: the frame is what the columns and the status strip leave.
        fx, fy, fw, fh = self.frame
        self.assertTrue(0 < fx and fx + fw < 1500 and fy == 0 and fh < 860, self.frame)

        # F12: the frame without panels, the five methods in its rows and columns.
        path0, shot0 = self.screenshot()
        self.assertEqual(os.path.dirname(path0), self.shots)
        self.assertEqual(shot0[:2], (fw, fh))
        self.assert_five_viewports(shot0, "first screenshot")

        # Ctrl+E exports the setup; attitude shot renders it as the viewer drew it.
        self.key("ctrl+e")
        exported_line = self.viewer.wait_for("attitude view: exported the setup to ", ARGS.timeout)
        exported = os.path.join(self.dir, "attitude-view.json")
        self.assertIn("attitude-view.json", exported_line)
        with open(exported) as f:
            scenario = json.load(f)
        self.assertEqual((scenario["image"]["width"], scenario["image"]["height"]), (fw, fh))
        self.assertEqual(scenario["layout"], "auto")
        status, output = golden_run(ARGS.attitude, ARGS.backend, exported, path0)
        self.assertEqual(status, 0, f"attitude golden run: the export's render is not the viewer's F12:\n{output}")
        # The F12 image carries that setup itself: attitude shot --scenario-from renders it again.
        again = os.path.join(self.dir, "again.png")
        subprocess.run([ARGS.attitude, "shot", "--backend", ARGS.backend, "--scenario-from", path0, "-o", again, "--quiet"],
                       check=True, timeout=ARGS.timeout)
        self.assertLess(differing_fraction(rgb_pixels(again), shot0, 2), 0.0002,
                        "attitude shot --scenario-from the F12 image does not draw it")

        # Right: one frame forward; the labels' t and the poses move.
        self.key("Right")
        _, shot1 = self.screenshot()
        self.assertGreater(differing_fraction(shot0, shot1, 8), 0.0005, "Right changed nothing")

        # Space plays, Space pauses: t moves on.
        self.key("space")
        time.sleep(1.5)
        self.key("space")
        _, shot2 = self.screenshot()
        self.assertGreater(differing_fraction(shot1, shot2, 8), 0.002, "play changed nothing")

        # P: the next preset, a different pair of keys (and maybe layout).
        self.key("p")
        self.viewer.wait_for("attitude view: preset ", ARGS.timeout)
        _, shot3 = self.screenshot()
        self.assertGreater(differing_fraction(shot2, shot3, 8), 0.01, "P changed nothing")

        # Shift+F12: with the panels; the screen grab shows the same window.
        self.key("shift+F12")
        line = self.viewer.wait_for("attitude view: screenshot ", ARGS.timeout)
        with_panels_path = line.split("attitude view: screenshot ", 1)[1].strip()
        with_panels = rgb_pixels(with_panels_path)
        self.assertEqual(with_panels[:2], (1500, 860))
        # The panels are docked around the frame: the frame in the window is
        # the F12 image, untouched by any panel, and the columns are drawn.
        # Drawn at an offset in a larger target, edges and text land a few
        # hundredths of a pixel elsewhere (measured: 0.02 to 0.13 % of the
        # pixels differ by more than 2 levels); a panel would cover percents.
        self.assertLess(differing_fraction(crop(with_panels, self.frame), shot3, 16), 0.003,
                        "a panel covers part of the frame")
        self.assertGreater(drawn_fraction_in(with_panels, (0, 0, self.frame[0], 860)), 0.3, "Shift+F12 shows no left column")
        grab, grabbed = self.grab_window()
        self.assertEqual(grabbed[:2], (1500, 860))
        # The frame-time plot and readout change from frame to frame; the rest is the same picture.
        self.assertLess(differing_fraction(with_panels, grabbed, 8), 0.03, "the window does not show the frame the device drew")
        if ARGS.artifacts:
            os.makedirs(ARGS.artifacts, exist_ok=True)
            shutil.copy(grab, os.path.join(ARGS.artifacts, f"grab-{ARGS.backend}.png"))
            shutil.copy(path0, os.path.join(ARGS.artifacts, f"f12-{ARGS.backend}.png"))

        # Escape: a clean exit, the setup written on the way out.
        self.key("Escape")
        try:
            status = self.viewer.process.wait(timeout=ARGS.timeout)
        except subprocess.TimeoutExpired:
            self.fail("the viewer did not exit after Escape")
        time.sleep(0.2)
        self.assertEqual(status, 0, "".join(self.viewer.stderr))
        self.assertNotIn("LeakSanitizer", "".join(self.viewer.stderr))
        self.assertTrue(os.path.isfile(self.exported_on_exit))
        subprocess.run([ARGS.attitude, "shot", self.exported_on_exit, "-o", os.path.join(self.dir, "on-exit.png"), "--quiet"],
                       check=True, timeout=ARGS.timeout)

    def test_window_close_exits_cleanly(self):
        self.viewer.wait_for("attitude view: first frame ", ARGS.timeout)
        self.window = xdotool("search", "--sync", "--name", "^attitude view", timeout=ARGS.timeout).split()[0]
        send_wm_delete_window(self.window)
        try:
            status = self.viewer.process.wait(timeout=ARGS.timeout)
        except subprocess.TimeoutExpired:
            self.fail("the viewer did not exit when its window closed")
        time.sleep(0.2)  # the stderr reader's last lines (a sanitizer's report)
        self.assertEqual(status, 0, "".join(self.viewer.stderr))
        # Under tools/check-sanitizers.sh the binary has AddressSanitizer:
        # LeakSanitizer reports at exit (and exits non-zero) for any leak not
        # in tests/viewer/lsan.supp.
        self.assertNotIn("LeakSanitizer", "".join(self.viewer.stderr))
        self.assertNotIn("AddressSanitizer", "".join(self.viewer.stderr))


class ViewerMouse(ViewerHelpers, unittest.TestCase):
    """Orbit, zoom and pick with xdotool's mouse, at 1000x600: the five cells
    between the docked columns, where the viewer's frame line says (no panel
    covers any of them)."""

    def setUp(self):
        self.start()

    def tearDown(self):
        self.stop()

    def test_ctrl_click_picks_a_vertex_of_the_aircraft(self):
        # The aircraft's origin is at the centre of axis-angle's cell (the
        # third): some vertex is within the pick's 6 pixels of a point near it.
        picked = self.pick_near_cell_centre(2)
        self.assertIsNotNone(picked, "no Ctrl+click near axis-angle's cell centre picked a vertex")
        self.assertIn(" in axis-angle: object (", picked)

    def test_ctrl_plus_and_minus_scale_the_panels(self):
        # Ctrl+= and Ctrl+-: the font and the style rebuilt between frames,
        # the viewer still drawing (and the frame still clear of the panels).
        self.key("ctrl+equal")
        self.viewer.wait_for("attitude view: panels at 1.25x", ARGS.timeout)
        self.key("ctrl+minus")
        self.viewer.wait_for("attitude view: panels at 1.00x", ARGS.timeout)
        self.key("ctrl+minus")
        self.viewer.wait_for("attitude view: panels at 0.80x", ARGS.timeout)
        # Smaller panels leave a larger frame (the columns are 240 points at
        # least, fewer pixels at 0.8x), and F12 is that frame.
        width, height = rgb_pixels(self.screenshot_path())[:2]
        self.assertGreater(width, self.frame[2])
        self.assertGreater(height, self.frame[3])
        self.assert_quits_cleanly()

    def test_left_drag_orbits_and_the_wheel_zooms(self):
        path0 = self.screenshot_path()
        _, before = self.export()
        coi = before["observer"]["coi"]
        eye0 = before["observer"]["eye"]

        # Left drag in empty space (near the top of the first cell), 120 pixels right.
        x0, y0 = self.frame[0] + 20, self.frame[1] + 40
        self.mouse_to(x0, y0)
        xdotool("mousedown", "1")
        time.sleep(0.3)
        for x in range(x0 + 10, x0 + 130, 10):
            xdotool("mousemove", "--window", self.window, str(x), str(y0))
            time.sleep(0.08)
        time.sleep(0.3)
        xdotool("mouseup", "1")
        time.sleep(0.3)
        path1 = self.screenshot_path()
        _, orbited = self.export()
        eye1 = orbited["observer"]["eye"]
        self.assertGreater(distance(eye0, eye1), 0.1, f"the drag did not move the eye: {eye0} -> {eye1}")
        self.assertAlmostEqual(distance(eye1, coi), distance(eye0, coi), places=6)
        self.assertEqual(orbited["observer"]["coi"], coi)
        self.assertGreater(differing_fraction(rgb_pixels(path0), rgb_pixels(path1), 8), 0.002, "the orbit changed nothing")

        # The wheel, one step up (button 4): 0.9 times the distance to the COI.
        self.mouse_to(x0, y0)
        xdotool("click", "4")
        time.sleep(0.5)
        _, zoomed = self.export()
        eye2 = zoomed["observer"]["eye"]
        self.assertAlmostEqual(distance(eye2, coi), 0.9 * distance(eye1, coi), places=6)
        self.assert_quits_cleanly()


class ViewerMarks(ViewerHelpers, unittest.TestCase):
    """The pick's cross and the gimbal rings are plan content: F12 is the
    pixels attitude shot draws of the export, on each backend."""

    def setUp(self):
        self.start()

    def tearDown(self):
        self.stop()

    def test_f12_with_a_pick_and_the_gimbal_rings_is_the_shot_of_the_export(self):
        # The pick's cross and the rings with their labels and lock banner are
        # the plan's (overlays.picked_vertex, overlays.gimbal_rings): attitude
        # shot of the export draws the very pixels of F12.
        self.assertIsNotNone(self.pick_near_cell_centre(2), "no Ctrl+click picked a vertex")
        self.key("g")     # the gimbal rings
        self.key("Home")  # t = 0: fixed (0, 90, 0), the lock, with its banner
        time.sleep(1)
        path, shot = self.screenshot()
        self.key("ctrl+e")
        self.viewer.wait_for("attitude view: exported the setup to ", ARGS.timeout)
        exported = os.path.join(self.dir, "attitude-view.json")
        with open(exported) as f:
            scenario = json.load(f)
        self.assertIsInstance(scenario["overlays"]["picked_vertex"], int)
        self.assertTrue(scenario["overlays"]["gimbal_rings"])
        rendered = os.path.join(self.dir, "rendered.png")
        subprocess.run([ARGS.attitude, "shot", "--backend", ARGS.backend, exported, "-o", rendered, "--quiet"],
                       check=True, timeout=ARGS.timeout)
        self.assertEqual(differing_fraction(rgb_pixels(rendered), shot, 0), 0.0,
                         "attitude shot of the export is not F12's pixels")
        # And they are drawn: without them the shot differs.
        bare = os.path.join(self.dir, "bare.png")
        subprocess.run([ARGS.attitude, "shot", "--backend", ARGS.backend, exported, "--set", "overlays.picked_vertex=null",
                        "--set", "overlays.gimbal_rings=false", "-o", bare, "--quiet"], check=True, timeout=ARGS.timeout)
        self.assertGreater(differing_fraction(rgb_pixels(bare), shot, 2), 0.001, "F12 shows neither the pick nor the rings")


    def test_a_scenarios_own_pick_is_kept_and_one_past_the_model_refused(self):
        # Opening a scenario kept no pick before (the model's load cleared
        # it), so the export of a figure with a cross lost the cross.
        work = tempfile.mkdtemp(prefix="attitude-view-pick-")
        try:
            keys = {"from": "fixed:xyz:0,90,0", "to": "fixed:xyz:90,45,90"}
            for vertex, status in ((100, 0), (999999, 2)):
                path = os.path.join(work, f"pick-{vertex}.json")
                with open(path, "w") as f:
                    json.dump({"keys": keys, "overlays": {"picked_vertex": vertex}}, f)
                out = os.path.join(work, f"out-{vertex}.json")
                r = subprocess.run([ARGS.attitude, "view", "--backend", ARGS.backend, path, "--exit-after-frames", "3",
                                    "--export-on-exit", out], capture_output=True, text=True, timeout=ARGS.timeout)
                self.assertEqual(r.returncode, status, r.stderr)
                if status == 0:
                    with open(out) as f:
                        self.assertEqual(json.load(f)["overlays"]["picked_vertex"], vertex)
                else:
                    self.assertIn("overlays.picked_vertex: 999999 is past the model's vertices", r.stderr)
                    self.assertFalse(os.path.exists(out))
        finally:
            shutil.rmtree(work, ignore_errors=True)


class ViewerDrop(ViewerHelpers, unittest.TestCase):
    """Opening a model: --drop PATH goes through the drop callback after the
    first frame (xdotool cannot send XDND)."""

    def tearDown(self):
        self.stop()

    def test_a_bad_file_keeps_the_model_and_the_viewer_running(self):
        bad = os.path.join(tempfile.gettempdir(), f"attitude-view-bad-{os.getpid()}.glb")
        with open(bad, "wb") as f:
            f.write(b"glTF\x02\x00\x00\x00 this is not a binary glTF file")
        try:
            self.start("--drop", bad)
            line = self.viewer.wait_for("attitude view: model: ", ARGS.timeout)
        finally:
            os.remove(bad)
        self.assertIn(bad, line)
        self.assertIn("keeping the previous model", line)
        self.assertIsNone(self.viewer.process.poll(), "the viewer stopped")
        path = self.screenshot_path()
        exported, scenario = self.export()
        self.assertNotIn("bad", scenario["model"]["path"])
        status, output = golden_run(ARGS.attitude, ARGS.backend, exported, path)
        self.assertEqual(status, 0, output)
        # F12 unchanged: the same as a viewer that never saw the drop.
        reference = tempfile.mkdtemp(prefix="attitude-view-ref-")
        try:
            shot = os.path.join(reference, "shot.png")
            # The default comparison at the frame's size in its layout, the angle
            # of view along the cells' smaller side as the viewer's export says,
            # and its framing (fov_axis alone would choose fixed).
            subprocess.run([ARGS.attitude, "shot", "--set", f"size={self.frame[2]}x{self.frame[3]}", "--set", "layout=auto",
                            "--set", "observer.fov_axis=" + scenario["observer"]["fov_axis"],
                            "--set", "observer.framing=" + scenario["observer"]["framing"], "-o",
                            shot, "--backend", ARGS.backend, "--quiet"], check=True, timeout=ARGS.timeout)
            self.assertLessEqual(differing_fraction(rgb_pixels(path), rgb_pixels(shot), 2), 0.0002)
        finally:
            shutil.rmtree(reference, ignore_errors=True)
        self.assert_quits_cleanly()

    def test_a_good_glb_replaces_the_model(self):
        good = os.path.join(REPO, "tests", "model", "fixtures", "textured.glb")
        self.start("--drop", good)
        line = self.viewer.wait_for("attitude view: opened ", ARGS.timeout)
        self.assertIn("textured.glb", line)
        path = self.screenshot_path()
        exported, scenario = self.export()
        self.assertTrue(scenario["model"]["path"].endswith("textured.glb"), scenario["model"])
        status, output = golden_run(ARGS.attitude, ARGS.backend, exported, path)
        self.assertEqual(status, 0, output)
        reference = tempfile.mkdtemp(prefix="attitude-view-ref-")
        try:
            shot = os.path.join(reference, "shot.png")
            # The default comparison at the frame's size in its layout, the angle
            # of view along the cells' smaller side as the viewer's export says,
            # and its framing (fov_axis alone would choose fixed).
            subprocess.run([ARGS.attitude, "shot", "--set", f"size={self.frame[2]}x{self.frame[3]}", "--set", "layout=auto",
                            "--set", "observer.fov_axis=" + scenario["observer"]["fov_axis"],
                            "--set", "observer.framing=" + scenario["observer"]["framing"], "-o",
                            shot, "--backend", ARGS.backend, "--quiet"], check=True, timeout=ARGS.timeout)
            self.assertGreater(differing_fraction(rgb_pixels(path), rgb_pixels(shot), 8), 0.01,
                               "the dropped model looks like the aircraft")
        finally:
            shutil.rmtree(reference, ignore_errors=True)
        self.assert_quits_cleanly()


    def test_fifty_models_leave_the_device_as_one_did(self):
        """Each --drop opens one model a frame; a replaced model's mesh and
        textures leave the device, so after fifty, alternately textured and
        not, the device holds what it held after one."""
        aircraft = os.path.join(REPO, "assets", "aircraft.glb")
        textured = os.path.join(REPO, "tests", "model", "fixtures", "textured.glb")
        held = []
        for drops in ([aircraft], [textured, aircraft] * 25):
            args = [a for d in drops for a in ("--drop", d)]
            self.start(*args, "--print-device-objects")
            for _ in drops:
                self.viewer.wait_for("attitude view: opened ", ARGS.timeout)
            self.screenshot_path()  # a frame drawn after the last one opened
            self.assert_quits_cleanly()
            line = self.viewer.wait_for("attitude view: device objects at exit: ", ARGS.timeout)
            held.append(line.strip())
            self.stop()
        self.assertEqual(held[0], held[1])
        self.assertIn(" 1 meshes", held[0])


class ViewerRoundoff(ViewerHelpers, unittest.TestCase):
    """--preset round-off: the moon experiment, drawn as attitude shot draws
    its export, and the drift plot window."""

    def tearDown(self):
        self.stop()

    def test_round_off_preset_is_what_shot_renders(self):
        self.start("--preset", "round-off", size="1200x700")
        # Printed when the experiment is ready, before the first frame.
        plots = [l for l in self.viewer.all_lines if l.startswith("attitude view: round-off plots: ")]
        self.assertEqual(len(plots), 1, "".join(self.viewer.all_lines))
        self.assertIn("8 series", plots[0])
        path = self.screenshot_path()
        with_panels = self.screenshot_path("shift+F12")
        exported, scenario = self.export()
        self.assertIn("roundoff", scenario)
        self.assertEqual((scenario["image"]["width"], scenario["image"]["height"]), self.frame[2:])
        status, output = golden_run(ARGS.attitude, ARGS.backend, exported, path, name="round-off-export")
        self.assertEqual(status, 0, output)
        with_panels_image = rgb_pixels(with_panels)
        self.assertLess(differing_fraction(crop(with_panels_image, self.frame), rgb_pixels(path), 16), 0.003,
                        "a panel covers part of the moon's frame")  # the same tolerance as above
        self.assertGreater(drawn_fraction_in(with_panels_image, (0, 0, self.frame[0], with_panels_image[1])), 0.3,
                           "Shift+F12 shows no left column")
        if ARGS.artifacts:
            os.makedirs(ARGS.artifacts, exist_ok=True)
            shutil.copy(path, os.path.join(ARGS.artifacts, f"round-off-f12-{ARGS.backend}.png"))
            shutil.copy(with_panels, os.path.join(ARGS.artifacts, f"round-off-shift-f12-{ARGS.backend}.png"))
        self.assert_quits_cleanly()


class ViewerPlots(ViewerHelpers, unittest.TestCase):
    """--open plots: the right column's plots, one per quantity, each method's
    curve in its own colour (viewer_app.cpp series_colour, Okabe-Ito)."""

    COLOURS = {"matrix": (230, 158, 0), "fixed": (87, 181, 232), "axis-angle": (0, 158, 115),
               "slerp": (240, 227, 66), "expmap": (0, 115, 179)}

    def tearDown(self):
        self.stop()

    def count_near(self, image, region, rgb, tolerance=24):
        w, h, data = image
        x0, y0, x1, y1 = region
        n = 0
        for y in range(y0, y1):
            row = data[(y * w + x0) * 3:(y * w + x1) * 3]
            for i in range(0, len(row), 3):
                n += all(abs(row[i + k] - rgb[k]) <= tolerance for k in range(3))
        return n

    def test_open_plots_draws_every_method_in_its_colour_beside_the_frame(self):
        self.start("--open", "plots", size="1600x900")
        image = rgb_pixels(self.screenshot_path("shift+F12"))
        right = (self.frame[0] + self.frame[2], 0, image[0], image[1])
        counts = {name: self.count_near(image, right, rgb) for name, rgb in self.COLOURS.items()}
        print(f"plot pixels per method colour: {counts}")
        for name, n in counts.items():
            self.assertGreater(n, 20, f"{name}: its legend swatch or curve is missing ({counts})")
        # fixed's angular speed and distance from slerp are curves across the
        # column (a legend swatch alone is under 100 pixels).
        self.assertGreater(counts["fixed"], 400, counts)
        self.assert_quits_cleanly()


class NoDisplay(unittest.TestCase):
    def run_view(self, *extra):
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        return subprocess.run([ARGS.attitude, "view", *extra], env=env, capture_output=True, text=True, timeout=ARGS.timeout)

    def test_no_display_is_a_run_time_failure_with_a_message(self):
        r = self.run_view()
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("attitude: error:", r.stderr)
        self.assertIn("DISPLAY", r.stderr)

    def test_fallback_renders_headless_instead(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "comparison.png")
            r = self.run_view("--fallback", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(f"wrote {out} instead", r.stdout)
            self.assertTrue(r.stdout.startswith("no display ("), r.stdout)
            image = rgb_pixels(out)
            self.assertEqual(image[:2], (1280, 720))  # attitude shot's default comparison
            reference = os.path.join(d, "shot.png")
            subprocess.run([ARGS.attitude, "shot", "-o", reference, "--quiet"], check=True, timeout=ARGS.timeout)
            self.assertEqual(differing_fraction(image, rgb_pixels(reference), 0), 0.0)

    def test_bad_arguments_are_exit_2(self):
        for extra in (["--backend", "metal"], ["--size", "12x"], ["--preset", "no-such-preset"], ["/no/such/file.json"]):
            r = self.run_view("--fallback", "/nonexistent-dir/x.png", *extra)
            self.assertEqual(r.returncode, 2, (extra, r.stderr))
            self.assertIn("attitude: error:", r.stderr)
        r = self.run_view("--fallback", "/nonexistent-dir/x.png", "--open", "plots,charts")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("attitude: error: --open plots,charts: no panel 'charts' (panels: time, keys,", r.stderr)
        for extra in (["--moving-samples", "3"], ["--moving-samples", "four"]):
            r = self.run_view("--fallback", "/nonexistent-dir/x.png", *extra)
            self.assertEqual(r.returncode, 2, (extra, r.stderr))
            self.assertIn(f"attitude: error: --moving-samples '{extra[1]}': expected 1, 2, 4 or 8 samples per pixel", r.stderr)
        for extra in (["--ui-scale", "9"], ["--ui-scale", "big"], ["--ui-scale", "0.5"]):
            r = self.run_view("--fallback", "/nonexistent-dir/x.png", *extra)
            self.assertEqual(r.returncode, 2, (extra, r.stderr))
            self.assertIn(f"attitude: error: --ui-scale '{extra[1]}': expected a number from 0.75 to 2.5", r.stderr)
        r = self.run_view("--fallback", "/nonexistent-dir/x.png", "--backend", "vulkan", "--vk-present", "shm")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("attitude: error: --vk-present 'shm': expected auto, swapchain or x11-shm", r.stderr)
        r = self.run_view("--fallback", "/nonexistent-dir/x.png", "--vk-present", "x11-shm")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("attitude: error: --vk-present: only with --backend vulkan", r.stderr)


def main():
    global ARGS
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--attitude", required=True)
    parser.add_argument("--backend", default="gl", choices=["gl", "vulkan"])
    parser.add_argument("--case", default="session", choices=["session", "interaction", "marks", "fallback"])
    parser.add_argument("--only", help="run only the tests whose name contains this")
    parser.add_argument("--timeout", type=float, default=120, help="seconds to wait for each step")
    parser.add_argument("--keep", action="store_true", help="keep the work folder")
    parser.add_argument("--artifacts", help="copy the F12 screenshot and the screen grab here")
    ARGS, rest = parser.parse_known_args()
    cases = {"session": [ViewerSession], "interaction": [ViewerMouse, ViewerDrop, ViewerRoundoff, ViewerPlots],
             "marks": [ViewerMarks], "fallback": [NoDisplay]}[ARGS.case]
    loader = unittest.TestLoader()
    tests = [t for c in cases for t in loader.loadTestsFromTestCase(c) if not ARGS.only or ARGS.only in t.id()]
    suite = unittest.TestSuite(tests)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    sys.exit(0 if result.wasSuccessful() else 1)


if __name__ == "__main__":
    main()
