#!/usr/bin/env python3
"""attitude shot's animated outputs (.mp4 .webm .gif .apng), read back by
FFmpeg's own decoders (ffprobe and ffmpeg, separate programs from the
libraries attitude links): frame count, size, duration, codec, pixel format,
transparency, and the first and last frames against the PNGs of the same
frames (PSNR at least 40 dB; lossless APNG exactly). Then the refusals: a
frame rate without an animated output or out of range, one frame, a frame
number in the name, transparency in H.264, and nothing at the path clobbered
(a symbolic link, a FIFO, a folder, a device node made here, as root).

usage: test_animation.py --attitude BIN
"""
import json
import os
import re
import stat
import subprocess
import sys
import tempfile
import unittest

ATTITUDE = None
FRAMES = 12
FPS = 24
SIZE = "320x180"


def run(*args):
    return subprocess.run([ATTITUDE, *args], capture_output=True, text=True, timeout=300)


def probe(path):
    r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_streams", "-show_format", "-of", "json", path],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise AssertionError(f"ffprobe cannot read {path}: {r.stderr}")
    info = json.loads(r.stdout)
    return info["streams"][0], info["format"]


def frame_times(path):
    """Each decoded frame's presentation time, in seconds."""
    r = subprocess.run(["ffprobe", "-v", "error", "-show_entries", "frame=best_effort_timestamp_time", "-of", "json",
                        path], capture_output=True, text=True, timeout=120)
    return [float(f["best_effort_timestamp_time"]) for f in json.loads(r.stdout)["frames"]]


def decode_frame(clip, index, out):
    """Frame `index` of the clip as RGBA PNG, decoded by ffmpeg."""
    r = subprocess.run(["ffmpeg", "-v", "error", "-y", "-i", clip, "-vf", f"select=eq(n\\,{index})", "-frames:v", "1",
                        "-pix_fmt", "rgba", out], capture_output=True, text=True, timeout=120)
    if r.returncode != 0 or not os.path.exists(out):
        raise AssertionError(f"ffmpeg cannot decode frame {index} of {clip}: {r.stderr}")


# The pixel formats two images are compared in: RGB, or the encoded YUV
# (BT.709, limited range, as attitude writes it). yuv420p keeps one chroma
# sample per 2x2 pixels, which alone caps the RGB PSNR of a 1-pixel coloured
# line drawing at about 35 dB at 320x180 and 40.6 dB at 1280x720 (measured
# with lossless H.264); comparing in yuv420p measures what the encoder lost.
TO_RGB = "format=rgb24"
TO_YUV420 = "scale=out_color_matrix=bt709:out_range=tv,format=yuv420p"


def psnr(a, b, a_index=0, space=TO_RGB):
    """ffmpeg's PSNR (the average over the planes of `space`) of frame a_index of
    `a` (an image or a clip) and the image `b`; inf when equal."""
    graph = f"[0:v]select=eq(n\\,{a_index}),{space}[x];[1:v]{space}[y];[x][y]psnr"
    r = subprocess.run(["ffmpeg", "-v", "info", "-i", a, "-i", b, "-lavfi", graph, "-frames:v", "1", "-f", "null", "-"],
                       capture_output=True, text=True, timeout=120)
    m = re.search(r"PSNR .*average:(\S+)", r.stderr)
    if not m:
        raise AssertionError(f"no PSNR from ffmpeg for {a} and {b}: {r.stderr[-2000:]}")
    return float("inf") if m.group(1) == "inf" else float(m.group(1))


class InScratchFolder(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.tmp = self.dir.name

    def tearDown(self):
        self.dir.cleanup()

    def path(self, name):
        return os.path.join(self.tmp, name)


class RoundTrip(InScratchFolder):
    """Each kind written, then decoded: what was asked for is what plays."""

    SCENE = ["--preset", "gimbal-lock", "--layout", "row", "--size", SIZE, "--frames", str(FRAMES)]

    def write(self, name, *extra):
        out = self.path(name)
        r = run("shot", *self.SCENE, "--fps", str(FPS), "-o", out, *extra)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(f"{FRAMES} frames at {FPS} fps, 0.50 s", r.stdout)
        self.assertEqual(sorted(os.listdir(self.tmp)).count(name), 1)
        self.assertFalse([n for n in os.listdir(self.tmp) if ".tmp-" in n], "a temporary file left behind")
        return out

    def reference_frames(self, *extra):
        r = run("shot", *self.SCENE, "-o", self.path("ref-%02d.png"), *extra)
        self.assertEqual(r.returncode, 0, r.stderr)
        return [self.path(f"ref-{i:02d}.png") for i in (0, FRAMES - 1)]

    def check(self, name, codec, pix_fmt, min_psnr, width=320, height=180, extra=(), space=TO_RGB):
        clip = self.write(name, *extra)
        stream, fmt = probe(clip)
        self.assertEqual(stream["codec_name"], codec)
        self.assertEqual(stream["pix_fmt"], pix_fmt)
        self.assertEqual((stream["width"], stream["height"]), (width, height))
        self.assertEqual(int(stream["nb_read_frames"]), FRAMES)
        # The frames' times: evenly 1 / FPS apart (GIF keeps delays in
        # hundredths of a second: 1/24 s is 4 or 5 of them).
        times = frame_times(clip)
        self.assertEqual(len(times), FRAMES)
        slack = 0.011 if codec == "gif" else 1e-3
        for i, when in enumerate(times):
            self.assertAlmostEqual(when - times[0], i / FPS, delta=slack, msg=f"frame {i} of {name}")
        if fmt.get("duration", "N/A") != "N/A":  # the APNG demuxer reports none
            self.assertAlmostEqual(float(fmt["duration"]), FRAMES / FPS, delta=slack)
        refs = self.reference_frames(*extra)
        for index, ref in zip((0, FRAMES - 1), refs):
            value = psnr(clip, ref, index, space)
            self.assertGreaterEqual(value, min_psnr, f"{name} frame {index}: PSNR {value:.2f} dB")
        # The clip moves: its first and last frames differ as the PNGs do.
        self.assertLess(psnr(refs[0], refs[1]), 40)
        return clip

    def test_mp4_is_h264_yuv420p_that_matches_the_pngs(self):
        clip = self.check("clip.mp4", "h264", "yuv420p", 40, space=TO_YUV420)
        with open(clip, "rb") as f:
            head = f.read(1 << 16)
        # The index before the media data: a player starts before it has the whole file.
        self.assertLess(head.find(b"moov"), head.find(b"mdat"))
        self.assertGreater(head.find(b"moov"), 0)

    def test_webm_is_vp9_that_matches_the_pngs(self):
        self.check("clip.webm", "vp9", "yuv420p", 40, space=TO_YUV420)

    def test_gif_matches_the_pngs_and_loops(self):
        clip = self.check("clip.gif", "gif", "bgra", 40)
        with open(clip, "rb") as f:
            self.assertIn(b"NETSCAPE2.0\x03\x01\x00\x00", f.read())  # loop forever

    def test_apng_is_lossless_and_loops(self):
        clip = self.check("clip.apng", "apng", "rgb24", float("inf"))
        with open(clip, "rb") as f:
            data = f.read()
        i = data.find(b"acTL")
        self.assertGreater(i, 0)
        self.assertEqual(int.from_bytes(data[i + 4:i + 8], "big"), FRAMES)
        self.assertEqual(int.from_bytes(data[i + 8:i + 12], "big"), 0)  # plays: forever

    def test_transparent_apng_webm_and_gif_keep_their_alpha(self):
        clip = self.check("clear.apng", "apng", "rgba", float("inf"), extra=("--transparent",))
        corner = self.path("corner.png")
        decode_frame(clip, 0, corner)
        for name, codec in (("clear.gif", "gif"), ("clear.webm", "vp9")):
            out = self.write(name, "--transparent")
            stream, _ = probe(out)
            self.assertEqual(stream["codec_name"], codec)
            if codec == "vp9":
                self.assertEqual(stream.get("tags", {}).get("alpha_mode") or stream.get("tags", {}).get("ALPHA_MODE"),
                                 "1")
        # The corner of the decoded GIF frame is clear, its middle is not.
        raw = subprocess.run(["ffmpeg", "-v", "error", "-i", self.path("clear.gif"), "-frames:v", "1", "-f", "rawvideo",
                              "-pix_fmt", "rgba", "-"], capture_output=True, timeout=120).stdout
        self.assertEqual(len(raw), 320 * 180 * 4)
        self.assertEqual(raw[3], 0)
        alphas = raw[3::4]
        self.assertGreater(sum(1 for a in alphas if a == 255), 1000)

    def test_odd_size_mp4_is_padded_to_even(self):
        out = self.path("odd.mp4")
        r = run("shot", "--preset", "gimbal-lock", "--layout", "row", "--size", "321x181", "--frames", "3", "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        stream, _ = probe(out)
        self.assertEqual((stream["width"], stream["height"]), (322, 182))
        # The picture is the PNG's with its last column and row repeated.
        r = run("shot", "--preset", "gimbal-lock", "--layout", "row", "--size", "321x181", "--frames", "3", "-o",
                self.path("odd-%d.png"))
        self.assertEqual(r.returncode, 0, r.stderr)
        padded = self.path("padded.png")
        subprocess.run(["ffmpeg", "-v", "error", "-i", self.path("odd-0.png"), "-vf",
                        "pad=322:182:0:0,fillborders=right=1:bottom=1:mode=smear", padded], check=True, timeout=60)
        self.assertGreaterEqual(psnr(out, padded, 0, TO_YUV420), 40)


class Refusals(InScratchFolder):
    def refused(self, args, message):
        before = sorted(os.listdir(self.tmp))
        r = run("shot", *args)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(message, r.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), before, "something was written")
        return r

    def test_fps_needs_an_animated_output_and_a_sane_value(self):
        self.refused(["--frames", "3", "--fps", "30", "-o", self.path("f.png")],
                     "--fps 30: only for an animated output (-o NAME with .mp4, .webm, .gif, .apng)")
        for typed in ("0", "-5", "abc", "241", "nan"):
            self.refused(["--frames", "3", "--fps", typed, "-o", self.path("f.mp4")],
                         f"--fps {typed}: expected frames per second, a number in (0, 240]")

    def test_one_frame_is_not_a_clip(self):
        self.refused(["-o", self.path("one.gif")], "an animated file needs at least two frames, and this shot has 1")

    def test_a_frame_number_in_a_clip_name_is_refused(self):
        self.refused(["--frames", "3", "-o", self.path("c-%02d.mp4")], "takes no frame number (%d)")

    def test_mp4_has_no_transparency(self):
        self.refused(["--frames", "3", "--transparent", "-o", self.path("c.mp4")],
                     "H.264 video (.mp4) has no transparency; write .webm, .apng or .gif")

    def test_nothing_at_the_path_is_clobbered(self):
        victim = self.path("victim.txt")
        with open(victim, "w") as f:
            f.write("keep me")
        os.symlink(victim, self.path("link.mp4"))
        os.mkfifo(self.path("fifo.gif"))
        os.mkdir(self.path("folder.webm"))
        made = [("link.mp4", "a symbolic link"), ("fifo.gif", "a FIFO"), ("folder.webm", "a folder")]
        if os.geteuid() == 0:
            os.mknod(self.path("null.apng"), 0o666 | stat.S_IFCHR, os.makedev(1, 3))
            made.append(("null.apng", "a device"))
        for name, what in made:
            self.refused(["--frames", "3", "-o", self.path(name)], f"{self.path(name)}: is {what}")
        with open(victim) as f:
            self.assertEqual(f.read(), "keep me")
        self.assertTrue(os.path.islink(self.path("link.mp4")))
        self.assertTrue(stat.S_ISFIFO(os.lstat(self.path("fifo.gif")).st_mode))

    def test_a_regular_file_is_replaced_whole(self):
        out = self.path("old.gif")
        with open(out, "wb") as f:
            f.write(b"old bytes")
        r = run("shot", "--frames", "3", "--size", "160x90", "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out, "rb") as f:
            self.assertEqual(f.read(6), b"GIF89a")


if __name__ == "__main__":
    args = sys.argv[1:]
    ATTITUDE = os.path.abspath(args[args.index("--attitude") + 1])
    del args[args.index("--attitude"):args.index("--attitude") + 2]
    unittest.main(argv=[sys.argv[0], *args], verbosity=2)
