#!/usr/bin/env python3
"""Two attitude binaries, A and B, timed interleaved: A, B, B, A, A, B, ...
so that the machine's drift, and going first, touch both alike. Prints each case's medians, the ratio
B / A and the spread; it is a benchmark, not a test (exit 0 unless a command
fails).

  tools/bench/compare_shots.py A B [--runs 11] [--seq-runs 3]

Cases: one five-method row shot at 1280x720 on OpenGL and on Vulkan, and a
120-frame row sequence on each (frames per second end to end).
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def timed(cmd):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--runs", type=int, default=11)
    parser.add_argument("--seq-runs", type=int, default=3)
    args = parser.parse_args()
    out = tempfile.mkdtemp(prefix="compare_shots.")
    cases = []
    for backend in ("gl", "vulkan"):
        one = ["shot", "--backend", backend, "--size", "1280x720", "--quiet", "-o"]
        cases.append((f"one shot, {backend}", one, "one.png", args.runs, None))
    for backend in ("gl", "vulkan"):
        seq = ["shot", "--backend", backend, "--size", "1280x720", "--layout", "row", "--frames", "120", "--quiet", "-o"]
        cases.append((f"120 frames, {backend}", seq, "seq.png", args.seq_runs, 120))
    print(f"A = {args.a}\nB = {args.b}\n{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}")
    for name, argv, file, runs, frames in cases:
        times = {"A": [], "B": []}
        for binary in (args.a, args.b):  # warm Mesa's shader cache first
            timed([binary, *argv, os.path.join(out, file)])
        for i in range(runs):
            # A then B, then B then A: neither always goes first.
            pair = (("A", args.a), ("B", args.b))
            for label, binary in pair if i % 2 == 0 else pair[::-1]:
                times[label].append(timed([binary, *argv, os.path.join(out, label + file)]))
        ma, mb = statistics.median(times["A"]), statistics.median(times["B"])
        spread = lambda t: (max(t) - min(t)) / statistics.median(t) * 100
        line = f"{name:22s} A {ma:7.3f} s  B {mb:7.3f} s  B/A {mb / ma:5.3f}  (spread A {spread(times['A']):4.1f} %, B {spread(times['B']):4.1f} %, {runs} runs each)"
        if frames:
            line += f"  fps A {frames / ma:5.1f} B {frames / mb:5.1f}"
        print(line, flush=True)
    subprocess.run(["rm", "-rf", out])


if __name__ == "__main__":
    sys.exit(main())
