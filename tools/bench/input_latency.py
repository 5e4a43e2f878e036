#!/usr/bin/env python3
"""Input to screen: how long a key press takes to reach a presented frame of
a playing viewer, under an X server (run it under xvfb-run). Prints figures,
not pass/fail; tools/bench/viewer_bench.sh runs it for both backends.

  input_latency.py --attitude BIN [--backend gl|vulkan] [--size 1600x900] [--presses 40]

Each press is sent with `xdotool key F9` (a key the viewer binds to nothing),
its time read from CLOCK_MONOTONIC just before xdotool starts; the viewer,
started with --print-input-times, prints "attitude view: key K shown at T"
(CLOCK_MONOTONIC too) once the frame that took the press is presented. The
figure is T minus the send time: xdotool's own start-up (a few ms) is in it,
so it errs long. Presses are 150 to 350 ms apart (random, seeded), so they
fall at every phase of a frame.
"""
import argparse
import queue
import random
import re
import statistics
import subprocess
import sys
import threading
import time

SHOWN = re.compile(r"attitude view: key (\d+) shown at ([0-9.]+)")
GLFW_KEY_F9 = 298


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--attitude", required=True)
    parser.add_argument("--backend", default="gl")
    parser.add_argument("--size", default="1600x900")
    parser.add_argument("--presses", type=int, default=40)
    args = parser.parse_args()

    viewer = subprocess.Popen([args.attitude, "view", "--backend", args.backend, "--size", args.size, "--play", "--open",
                               "plots", "--no-vsync", "--print-input-times"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = queue.Queue()
    threading.Thread(target=lambda: [lines.put(line) for line in viewer.stdout], daemon=True).start()

    def next_line(prefix, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = lines.get(timeout=0.2)
            except queue.Empty:
                if viewer.poll() is not None:
                    break
                continue
            if line.startswith(prefix):
                return line
        return None

    try:
        if not next_line("attitude view: first frame", 120):
            print(f"input_latency: error: the {args.backend} viewer did not start", file=sys.stderr)
            return 1
        window = subprocess.run(["xdotool", "search", "--sync", "--name", "^attitude view"], capture_output=True,
                                text=True, check=True, timeout=30).stdout.split()[0]
        subprocess.run(["xdotool", "windowfocus", "--sync", window], check=True, timeout=30)
        time.sleep(1.0)  # past the first frames' shader compiles
        rng = random.Random(20261222)
        latencies = []
        for _ in range(args.presses):
            sent = time.monotonic()
            subprocess.run(["xdotool", "key", "F9"], check=True, timeout=30)
            line = next_line("attitude view: key ", 10)
            m = SHOWN.match(line or "")
            if not m or int(m.group(1)) != GLFW_KEY_F9:
                print(f"input_latency: error: no frame showed a press ({line!r})", file=sys.stderr)
                return 1
            latencies.append((float(m.group(2)) - sent) * 1000.0)
            time.sleep(rng.uniform(0.15, 0.35))
    finally:
        viewer.kill()
        viewer.wait()
        viewer.stdout.close()
    latencies.sort()
    p95 = latencies[min(len(latencies) - 1, int(0.95 * len(latencies)))]
    median = statistics.median(latencies)
    verdict = "met" if median < 100 else "not met"
    print(f"input to screen, {args.backend}, {args.size}: median {median:.1f} ms, p95 {p95:.1f} ms, max "
          f"{latencies[-1]:.1f} ms ({len(latencies)} presses while playing)   target: under 100 ms: {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
