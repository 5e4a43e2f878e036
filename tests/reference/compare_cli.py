#!/usr/bin/env python3
"""Compare `attitude interp --json` (two keys and keyframe sequences) and `attitude pipeline
--json` with the independent references in spec_reference.py and sequence_reference.py.

usage: python3 compare_cli.py --attitude PATH_TO_BINARY [--cases N] [--seed S]
                              [--no-structured] [--verbose] [--max-report K]

A fixed list of structured cases (the chapter's presets and the documented edge rules)
runs first, then N seeded random cases (random.Random(seed), deterministic).  Every field
of the reference's JSON is compared with the program's: numbers to 1e-9 absolute, or
relative for magnitudes above 1; strings, booleans and null exactly; list lengths exactly.
Quaternions under "quat" are compared up to an overall sign, except in the samples of the
methods whose quaternion's sign shows the path (SIGNED_QUAT_METHODS).  A sequence sample's
angular_velocity and angular_acceleration, found by differences on both sides, are compared
as vectors to 1e-9 times the sample's own scale (max(1, |w|) and max(1, |w|^2, |alpha|)).  A case is skipped (and counted, with the reason) only when the reference lands
next to a documented threshold or tie where the answer is legitimately discontinuous or
ill-conditioned (spec_reference.SENSITIVE).  Exit status 1 when any case fails (a mismatch,
a non-zero exit, output that is not JSON), else 0.
"""

import argparse
import collections
import json
import math
import os
import random
import re
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spec_reference as ref  # noqa: E402
import sequence_reference as seqref  # noqa: E402

TOL = 1e-9


# ---------------------------------------------------------------------------
# formatting command-line values
# ---------------------------------------------------------------------------

def num(x):
    """A number as text that round-trips (repr for floats, plain digits for ints)."""
    return str(x) if isinstance(x, int) else repr(float(x))


def nums(xs):
    return ",".join(num(x) for x in xs)


def opt(argv, name, value):
    """Append an option; a value starting with '-' uses the --opt=value form."""
    if value.startswith("-"):
        argv.append("%s=%s" % (name, value))
    else:
        argv.extend([name, value])


# ---------------------------------------------------------------------------
# random data
# ---------------------------------------------------------------------------

def rand_unit(rng):
    while True:
        v = [rng.gauss(0.0, 1.0) for _ in range(3)]
        n = ref.norm(v)
        if n > 1e-3:
            return [c / n for c in v]


def rand_quat(rng):
    while True:
        q = [rng.gauss(0.0, 1.0) for _ in range(4)]
        if ref.norm(q) > 1e-3:
            return q


def rand_angle(rng, lo, hi, nice):
    if nice:
        step = rng.choice([15, 30, 45, 90])
        return rng.choice(range(int(lo // step) * step, int(hi) + 1, step))
    return rng.uniform(lo, hi)


def rand_spec(rng):
    kind = rng.choice(["fixed", "euler", "axis", "quat", "exp", "matrix", "look"])
    nice = rng.random() < 0.08       # a few exact multiples of 15 degrees
    if kind in ("fixed", "euler"):
        order = rng.choice(ref.ORDERS)
        return "%s:%s:%s" % (kind, order, nums([rand_angle(rng, -180, 180, nice)
                                                  for _ in range(3)]))
    if kind == "axis":
        scale = 10 ** rng.uniform(-1, 1)
        axis = [scale * c for c in rand_unit(rng)]
        return "axis:%s:%s" % (nums(axis), num(rand_angle(rng, -360, 360, nice)))
    if kind == "quat":
        scale = 10 ** rng.uniform(-1, 1)
        return "quat:" + nums([scale * c for c in rand_quat(rng)])
    if kind == "exp":
        return "exp:" + nums([rng.uniform(0.0, 4.0) * c for c in rand_unit(rng)])
    if kind == "matrix":
        m = ref.quat_to_matrix(ref.quat_normalized(rand_quat(rng)))
        return "matrix:" + ",".join("%.17g" % x for r in m for x in r)
    d = [rng.uniform(0.2, 5.0) * c for c in rand_unit(rng)]
    if rng.random() < 0.5:
        return "look:" + nums(d)
    while True:
        up = [rng.uniform(0.2, 5.0) * c for c in rand_unit(rng)]
        if ref.norm(ref.cross(d, up)) > 0.1 * ref.norm(d) * ref.norm(up):
            return "look:%s:%s" % (nums(d), nums(up))


def rand_interp_case(rng):
    s0 = rand_spec(rng)
    s1 = s0 if rng.random() < 0.03 else rand_spec(rng)
    r = rng.random()
    if r < 0.12:
        methods = None                                  # the default five
    elif r < 0.22:
        methods = ["all"]
    else:
        methods = rng.sample(ref.METHODS_ALL, rng.randint(1, 8))
    comma = rng.random() < 0.5
    if rng.random() < 0.12:
        ts = None
    else:
        ts = [rng.random() for _ in range(rng.randint(0, 5))] + [0.0, 1.0]
        if rng.random() < 0.3:
            ts.append(0.5)
        rng.shuffle(ts)
    order = None if rng.random() < 0.3 else rng.choice(ref.ORDERS)
    long_way = rng.random() < 0.25
    return interp_case(s0, s1, methods, ts, order, long_way, comma)


def finish_interp_args(argv, order, long_way):
    """The options both interp forms end with: --order, --long-way, --json."""
    if order is not None:
        opt(argv, "--order", order)
    if long_way:
        argv.append("--long-way")
    argv.append("--json")


def interp_case(s0, s1, methods=None, ts=None, order=None, long_way=False, comma=True):
    argv = ["interp"]
    opt(argv, "--from", s0)
    opt(argv, "--to", s1)
    if methods is not None:
        if comma:
            opt(argv, "--method", ",".join(methods))
        else:
            for m in methods:
                opt(argv, "--method", m)
    if ts is not None:
        opt(argv, "--t", nums(ts))
    finish_interp_args(argv, order, long_way)

    def expected():
        return ref.interp_json(s0, s1, methods, ts, order or "xyz", long_way)
    return argv, expected


def rand_sequence_case(rng):
    """A keyframe sequence (SPEC section 9): 2 to 5 keys, each a random step of at most
    2 radians from the one before (so that no segment sits at 180 degrees, where the
    curves are ambiguous), written in random representations at random times."""
    n = rng.randint(2, 5)
    q = ref.quat_normalized(rand_quat(rng))
    t = rng.uniform(-5.0, 5.0)
    keys = []
    for i in range(n):
        kind = rng.choice(["fixed", "euler", "axis", "quat", "exp", "matrix"])
        m = ref.quat_to_matrix(q)
        if kind in ("fixed", "euler"):
            order = rng.choice(ref.ORDERS)
            ang = (ref.matrix_to_fixed if kind == "fixed" else ref.matrix_to_euler)(order, m)
            spec = "%s:%s:%s" % (kind, order, nums(ang))
        elif kind == "axis":
            axis, th = ref.axis_angle_from_quat(ref.quat_canonical_sign(q))
            spec = "axis:%s:%s" % (nums(axis), num(math.degrees(th)))
        elif kind == "quat":
            spec = "quat:" + nums(q if rng.random() < 0.5 else [-c for c in q])
        elif kind == "exp":
            spec = "exp:" + nums(ref.exp_from_quat(ref.quat_canonical_sign(q)))
        else:
            spec = "matrix:" + ",".join("%.17g" % x for r in m for x in r)
        keys.append((t, spec))
        t += rng.uniform(0.2, 2.0)
        step = ref.quat_from_axis_angle(rand_unit(rng), rng.uniform(0.05, 2.0))
        q = ref.quat_normalized(ref.quat_mul(step, q))
    r = rng.random()
    if r < 0.2:
        methods = None
    elif r < 0.35:
        methods = ["all"]
    else:
        methods = rng.sample(ref.METHODS_ALL + seqref.CURVES, rng.randint(1, 6))
    times = None
    if rng.random() < 0.7:
        t0, t1 = keys[0][0], keys[-1][0]
        times = [rng.uniform(t0, t1) for _ in range(rng.randint(1, 4))] + [t0, t1]
        rng.shuffle(times)
    order = None if rng.random() < 0.3 else rng.choice(ref.ORDERS)
    long_way = rng.random() < 0.15
    return sequence_case(keys, methods, times, order, long_way)


def sequence_case(keys, methods=None, times=None, order=None, long_way=False):
    argv = ["interp"]
    for t, spec in keys:
        opt(argv, "--key", "%s:%s" % (num(t), spec))
    if methods is not None:
        opt(argv, "--method", ",".join(methods))
    if times is not None:
        opt(argv, "--at", nums(times))
    finish_interp_args(argv, order, long_way)

    def expected():
        return seqref.sequence_json(keys, methods, times, order or "xyz", long_way)
    return argv, expected


def pipeline_case(eye, coi, up=None, tilt=None, fov=60.0, fov_axis=None, near=1.0,
                  far=100.0, size=(640, 480), points=()):
    argv = ["pipeline"]
    opt(argv, "--eye", nums(eye))
    opt(argv, "--coi", nums(coi))
    if up is not None:
        opt(argv, "--up", nums(up))
    if tilt is not None:
        opt(argv, "--tilt", num(tilt))
    opt(argv, "--fov", num(fov))
    if fov_axis is not None:
        opt(argv, "--fov-axis", fov_axis)
    opt(argv, "--near", num(near))
    opt(argv, "--far", num(far))
    opt(argv, "--size", "%dx%d" % size)
    for p in points:
        opt(argv, "--point", nums(p))
    argv.append("--json")

    def expected():
        return ref.pipeline_json(eye, coi, up, tilt, fov, fov_axis or "vertical", near,
                                 far, size, points)
    return argv, expected


def rand_pipeline_case(rng):
    eye = [rng.uniform(-20, 20) for _ in range(3)]
    d = [rng.uniform(0.5, 50) * c for c in rand_unit(rng)]
    up = tilt = None
    r = rng.random()
    if r < 0.05:
        # exactly degenerate: the view direction along a world axis, or UP = 2 w
        axis = rng.randrange(3)
        d = [0.0, 0.0, 0.0]
        d[axis] = rng.choice([-1, 1]) * rng.uniform(0.5, 50)
    coi = [e + c for e, c in zip(eye, d)]
    r2 = rng.random()
    if r2 < 0.4:
        up = [rng.uniform(0.2, 5) * c for c in rand_unit(rng)]
        if r < 0.05 and rng.random() < 0.5:
            up = [2.0 * (c - e) for c, e in zip(coi, eye)]
    elif r2 < 0.7:
        tilt = rng.uniform(-180, 180)
    fov = rng.uniform(5, 170)
    fov_axis = rng.choice([None, "vertical", "horizontal"])
    near = rng.uniform(0.01, 5)
    far = near + rng.uniform(0.1, 1000)
    size = (rng.randint(1, 4000), rng.randint(1, 4000))
    # points: mostly in or around the view volume, some behind the observer
    u, v, w, _, _ = ref.observer(eye, coi, up, tilt)
    aspect = size[0] / size[1]
    T = math.tan(math.radians(fov) / 2)
    tx, ty = (T * aspect, T) if (fov_axis or "vertical") == "vertical" else (T, T / aspect)
    points = []
    for _ in range(rng.randint(0, 6)):
        kind = rng.random()
        if kind < 0.6:
            ze = rng.uniform(near * 0.8, far * 1.1)
            xe = rng.uniform(-1.3, 1.3) * tx * ze
            ye = rng.uniform(-1.3, 1.3) * ty * ze
        elif kind < 0.85:
            ze = -rng.uniform(0.01, far)
            xe, ye = rng.uniform(-10, 10), rng.uniform(-10, 10)
        else:
            xe, ye, ze = (rng.uniform(-50, 50) for _ in range(3))
        points.append([eye[i] + xe * u[i] + ye * v[i] + ze * w[i] for i in range(3)])
    return pipeline_case(eye, coi, up, tilt, fov, fov_axis, near, far, size, points)


def structured_cases():
    """The chapter's presets and the documented edge rules, exactly representable."""
    ts = [0.0, 0.25, 0.5, 0.75, 1.0]
    c = []
    # gimbal lock preset, Figures 2.17-2.19; readouts at exact gimbal lock
    c.append(interp_case("fixed:xyz:0,90,0", "fixed:xyz:90,45,90", ["all"], ts))
    c.append(interp_case("fixed:xyz:0,90,0", "fixed:xyz:90,45,90", ["all"], ts, "zyx"))
    # matrix nonsense preset (+90 -> -90 about y) written so that q0 . q1 is exactly 0
    c.append(interp_case("quat:1,0,1,0", "quat:1,0,-1,0", ["all"], ts))
    c.append(interp_case("quat:1,0,1,0", "quat:1,0,-1,0", ["all"], ts, None, True))
    # (no t = 1 here: a 180-degree result has a legitimately ambiguous axis readout)
    c.append(interp_case("quat:1,0,0,0", "quat:0,0,1,0", ["all"], [0.0, 0.25, 0.5, 0.75]))
    # equal keys: nlerp branch, and the long way's full turn
    for lw in (False, True):
        # (nlerp the long way between equal keys passes through 0 at t = 0.5: undefined)
        c.append(interp_case("fixed:xyz:10,20,30", "fixed:xyz:10,20,30",
                             ref.METHODS_ALL[:-1], ts, None, lw))
        c.append(interp_case("quat:0.5,-0.5,0.5,0.5", "quat:-0.5,0.5,-0.5,-0.5",
                             ["slerp", "matrix", "axis-angle", "nlerp"], [0.0, 0.25, 0.75, 1.0],
                             None, lw))
    # axis-angle rules: zero angle, both zero, antiparallel, parallel, above 180
    c.append(interp_case("axis:1,0,0:0", "axis:0,0,1:90", ["axis-angle", "expmap"], ts))
    c.append(interp_case("axis:1,0,0:0", "axis:0,1,0:0", ["axis-angle"], ts))
    c.append(interp_case("axis:1,2,3:40", "axis:-1,-2,-3:100", ["axis-angle"], ts))
    c.append(interp_case("axis:1,2,3:40", "axis:2,4,6:-250", ["axis-angle"], ts))
    c.append(interp_case("axis:0,0,1:-30", "axis:0,1,0:300", ["axis-angle"], ts))
    # exponential map reduction; authored exp with |v| > pi
    c.append(interp_case("exp:0,0,4", "exp:3,-2,1", ["expmap", "slerp"], ts))
    # authored fixed / Euler in the same and the reversed order
    for order in ("xyz", "zyx"):
        c.append(interp_case("fixed:xyz:10,120,-30", "euler:zyx:20,-150,40",
                             ["fixed", "euler"], ts, order))
    c.append(interp_case("euler:yzy:-12,140,77", "fixed:xzx:100,-60,170", ["fixed", "euler"],
                         ts, "yzy"))
    # look specs, the aircraft (Eqs 2.16-2.20), and an exact matrix
    c.append(interp_case("look:3,-4,5", "look:1,0,0:0,0,1", ["all"], ts, "zxz"))
    c.append(interp_case("matrix:0,-1,0,1,0,0,0,0,1", "look:-2,1,0.5", ["all"], ts))
    # pipeline: default up, the aircraft placement, degenerate up, tilt, horizontal fov
    pts = [[20, -10, 35], [23, -14, 40], [0, 0, 0], [21, -9, 36], [19, -10, 34.5]]
    c.append(pipeline_case([0, 0, 0], [20, -10, 35], None, None, 60, None, 1, 100,
                           (640, 480), pts))
    c.append(pipeline_case([0, 5, 0], [0, 0, 0], None, None, 45, None, 1, 10, (100, 80),
                           [[0, 0, 0], [1, 0, 1], [0, 6, 0]]))
    c.append(pipeline_case([1, 2, 3], [1, 2, -7], [0, 0, 5], None, 45, "horizontal", 0.5, 20,
                           (64, 32), [[1, 2, -1], [2, 3, -5]]))
    c.append(pipeline_case([0, -3, 0], [0, 0, 0], None, 30, 90, None, 1, 10, (100, 100),
                           [[0.5, 0, 0.5], [0, 2, 0]]))
    c.append(pipeline_case([0, 0, 0], [0, 0, -10], None, -45, 90, "vertical", 1, 100,
                           (200, 100), [[0, 0, -1.5], [0, 0, -99], [1, 1, -2], [0, 0, 5]]))
    return c


# ---------------------------------------------------------------------------
# comparison
# ---------------------------------------------------------------------------

# Methods whose reported quaternion is the curve's own, its sign showing the path
# (docs/conventions.md); every other method reports the canonical one (w >= 0).
SIGNED_QUAT_METHODS = ("slerp", "nlerp", "bezier-slerp", "squad", "rotation-spline",
                       "gltf-step", "gltf-linear", "gltf-cubicspline")


def is_num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def is_vec3(x):
    return isinstance(x, list) and len(x) == 3 and all(is_num(c) for c in x)


def close(a, b):
    return abs(a - b) <= TOL * max(1.0, abs(a))


def compare(exp, got, path, out, extra, sign_free=False):
    """Append (path, expected, got) for every difference."""
    if isinstance(exp, dict):
        if not isinstance(got, dict):
            out.append((path, exp, got))
            return
        for k, v in exp.items():
            p = "%s.%s" % (path, k)
            if k not in got:
                out.append((p, v, "<missing>"))
                continue
            sf = sign_free
            if k == "quat":
                sf = exp.get("method") not in SIGNED_QUAT_METHODS
            if k in ("axis", "exp") and is_num(exp.get("angle_deg")) and \
                    exp["angle_deg"] > 180.0 - 1e-7:
                sf = True       # (A, 180) and (-A, 180) are the same rotation
            if k == "fixed_deg" and isinstance(got[k], list) and len(got[k]) == 3 \
                    and all(is_num(x) for x in got[k]):
                g = list(got[k])
                for idx in (0, 2):   # a readout at the +-180 wrap: compare modulo 360
                    if abs(v[idx]) > 180.0 - 1e-7 and abs(g[idx]) > 180.0 - 1e-7 \
                            and (v[idx] > 0) != (g[idx] > 0):
                        g[idx] += 360.0 if v[idx] > 0 else -360.0
                compare(v, g, p, out, extra, False)
                continue
            if k in ("angular_velocity", "angular_acceleration") and is_vec3(v) and is_vec3(got[k]):
                # Differences (both sides, SPEC section 9): the error scales with
                # the sample's own rates, |w| for w and max(|w|^2, |alpha|) for alpha.
                w = exp.get("angular_velocity")
                wn = ref.norm(w) if is_vec3(w) else 0.0
                scale = max(1.0, wn) if k == "angular_velocity" else max(1.0, wn * wn, ref.norm(v))
                if ref.norm([a - b for a, b in zip(v, got[k])]) > TOL * scale:
                    out.append((p, v, got[k]))
                continue
            compare(v, got[k], p, out, extra, sf)
        for k in got:
            if k not in exp:
                extra.add(re.sub(r"\[\d+\]", "[*]", "%s.%s" % (path, k)))
        return
    if isinstance(exp, list):
        if not isinstance(got, list) or len(got) != len(exp):
            out.append((path, exp, got))
            return
        if sign_free and all(is_num(x) for x in exp) and all(is_num(x) for x in got):
            if all(close(a, b) for a, b in zip(exp, got)) or \
               all(close(a, -b) for a, b in zip(exp, got)):
                return
            out.append((path + " (up to sign)", exp, got))
            return
        for i, (a, b) in enumerate(zip(exp, got)):
            compare(a, b, "%s[%d]" % (path, i), out, extra, sign_free)
        return
    if is_num(exp):
        if not is_num(got) or not close(exp, got):
            out.append((path, exp, got))
        return
    if exp != got or type(exp) is not type(got):
        out.append((path, exp, got))


def check_contract(got):
    """Checks on the program's interp output alone (the canonical ranges and signs of
    conventions.md), which the sign-free and modulo-360 comparisons above would hide."""
    bad = []
    if not isinstance(got, dict) or "samples" not in got:
        return bad
    order = got.get("order", "xyz")
    for name in ("from", "to"):
        q = got.get(name, {}).get("quat") if isinstance(got.get(name), dict) else None
        if isinstance(q, list) and q and is_num(q[0]) and q[0] < 0:
            bad.append(("$.%s.quat" % name, "canonical w >= 0", q))
    for i, smp in enumerate(got["samples"]):
        p = "$.samples[%d]" % i
        try:
            if smp["method"] not in SIGNED_QUAT_METHODS and smp["quat"][0] < 0:
                bad.append((p + ".quat", "canonical w >= 0", smp["quat"]))
            a, b, c = smp["fixed_deg"]
            okb = (0 <= b <= 180) if order[0] == order[2] else (-90 <= b <= 90)
            if not (-180 < a <= 180 and -180 < c <= 180 and okb):
                bad.append((p + ".fixed_deg", "canonical range for " + order,
                            smp["fixed_deg"]))
            if not 0 <= smp["angle_deg"] <= 180:
                bad.append((p + ".angle_deg", "in [0, 180]", smp["angle_deg"]))
            if ref.norm(smp["exp"]) > math.pi + 1e-12:
                bad.append((p + ".exp", "|v| <= pi", smp["exp"]))
        except (KeyError, TypeError, ValueError, IndexError):
            pass        # shape problems are reported by the comparison
    return bad


# ---------------------------------------------------------------------------
# driver
# ---------------------------------------------------------------------------

def run_case(binary, argv, expected, max_report):
    """Returns ('pass' | 'fail' | 'skip', reasons or lines)."""
    cmd = [binary] + argv
    cmdline = shlex.join(cmd)
    ref.SENSITIVE.clear()
    try:
        exp = expected()
        ref_error = None
    except ValueError as e:
        exp, ref_error = None, str(e)
    reasons = list(ref.SENSITIVE)
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        return "fail", ["$ " + cmdline, "  could not run: %s" % e]
    if ref_error is not None:
        if proc.returncode == 2:
            return "pass", []
        return "fail", ["$ " + cmdline, "  reference rejects the input (%s) but exit status "
                        "is %d" % (ref_error, proc.returncode)]
    if proc.returncode != 0:
        return "fail", ["$ " + cmdline, "  exit status %d; stderr: %s"
                        % (proc.returncode, proc.stderr.strip()[:2000])]
    try:
        got = json.loads(proc.stdout)
    except ValueError as e:
        return "fail", ["$ " + cmdline, "  stdout is not JSON: %s" % e]
    diffs = check_contract(got) if argv[0] == "interp" else []
    if reasons and not diffs:
        return "skip", reasons
    if not reasons:
        compare(exp, got, "$", diffs, run_case.extra)
    if not diffs:
        return "pass", []
    lines = ["$ " + cmdline]
    for p, e, g in diffs[:max_report]:
        if isinstance(e, str) and not p.endswith(("spec", "representation", "method",
                                                  "fov_axis", "order")):
            lines.append("  %s: contract says %s, attitude %s" % (p, e, json.dumps(g)))
        else:
            lines.append("  %s: reference %s, attitude %s"
                         % (p, json.dumps(e), json.dumps(g)))
    if len(diffs) > max_report:
        lines.append("  ... and %d more differences" % (len(diffs) - max_report))
    run_case.diff_paths.update(re.sub(r"\[\d+\]", "[*]", p) for p, _, _ in diffs)
    return "fail", lines


run_case.extra = set()
run_case.diff_paths = collections.Counter()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--attitude", required=True, help="path to the attitude binary")
    ap.add_argument("--cases", type=int, default=300, help="random cases (default 300)")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    ap.add_argument("--no-structured", action="store_true",
                    help="skip the fixed list of structured cases")
    ap.add_argument("--verbose", action="store_true", help="print skipped cases too")
    ap.add_argument("--max-report", type=int, default=12,
                    help="differences printed per failing case (default 12)")
    args = ap.parse_args()

    binary = args.attitude
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        print("compare_cli: %s is not an executable file" % binary)
        return 1

    rng = random.Random(args.seed)
    cases = [] if args.no_structured else structured_cases()
    for _ in range(args.cases):
        r = rng.random()
        cases.append(rand_interp_case(rng) if r < 0.55 else
                     rand_sequence_case(rng) if r < 0.75 else rand_pipeline_case(rng))

    passed = failed = 0
    skipped = collections.Counter()
    for argv, expected in cases:
        status, info = run_case(binary, argv, expected, args.max_report)
        if status == "pass":
            passed += 1
        elif status == "skip":
            skipped[info[0]] += 1
            if args.verbose:
                print("skip: %s\n  %s" % (shlex.join([binary] + argv), "; ".join(info)))
        else:
            failed += 1
            print("\n".join(info))
    if skipped:
        print("skipped %d case(s) next to a documented threshold or tie:"
              % sum(skipped.values()))
        for reason, n in skipped.most_common():
            print("  %d x %s" % (n, reason))
    if run_case.extra:
        print("fields the program prints beyond the reference (not compared): "
              + ", ".join(sorted(run_case.extra)))
    if run_case.diff_paths:
        print("differing fields, by count: " + ", ".join(
            "%s x%d" % (p, n) for p, n in run_case.diff_paths.most_common()))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
