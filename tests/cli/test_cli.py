#!/usr/bin/env python3
"""Black-box tests of the `attitude` command line.

The contract is SPEC.md section 6, docs/cli.md and docs/conventions.md; the
expected numbers below are computed here from those documents (and the
chapter's worked examples), not taken from the program.

usage: python3 tests/cli/test_cli.py --attitude PATH_TO_BINARY [unittest options]

Standard library only.  Every failing assertion prints the command line that
failed, its exit status and what it printed.
"""

import json
import math
import os
import re
import shlex
import subprocess
import sys
import unittest

ATTITUDE = None
TIMEOUT_S = 30          # a run taking longer than this counts as a hang
TOL = 1e-12             # endpoint and exact-value comparisons
TOL_DEG = 1e-9          # angles in degrees

FIVE = ["matrix", "fixed", "axis-angle", "slerp", "expmap"]
EXTRAS = ["matrix-ortho", "euler", "nlerp"]
ALL_EIGHT = FIVE + EXTRAS
DEFAULT_T = [0.0, 0.25, 0.5, 0.75, 1.0]
ORDERS = "xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy zxz zyz".split()

NONFINITE_WORD = re.compile(r"(?i)(?<![a-z])(nan|inf|infinity)(?![a-z])")


# ---------------------------------------------------------------------------
# running the program
# ---------------------------------------------------------------------------

class Run:
    def __init__(self, argv, rc, out, err, hung=False):
        self.argv, self.rc, self.out, self.err, self.hung = argv, rc, out, err, hung

    @property
    def cmd(self):
        return shlex.join(["attitude"] + list(self.argv[1:]))

    def describe(self, limit=1500):
        def cut(s):
            return s if len(s) <= limit else s[:limit] + "...[%d more chars]" % (len(s) - limit)
        return ("\n  command: %s\n  binary:  %s\n  exit:    %s%s\n  stdout:  %r\n  stderr:  %r"
                % (self.cmd, self.argv[0], self.rc, " (hung, killed)" if self.hung else "",
                   cut(self.out), cut(self.err)))


def run(*args):
    argv = [ATTITUDE] + [str(a) for a in args]
    try:
        p = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True,
                           timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired as e:
        return Run(argv, None, (e.stdout or b"").decode("utf-8", "replace"),
                   (e.stderr or b"").decode("utf-8", "replace"), hung=True)
    return Run(argv, p.returncode, p.stdout.decode("utf-8", "replace"),
               p.stderr.decode("utf-8", "replace"))


def opt(name, value):
    """One option as argv words; a value starting with '-' uses the --opt=value form."""
    value = str(value)
    if value.startswith("-"):
        return ["%s=%s" % (name, value)]
    return [name, value]


def _reject_constant(name):
    raise ValueError("non-standard JSON constant %s" % name)


# ---------------------------------------------------------------------------
# small independent math (conventions.md)
# ---------------------------------------------------------------------------

def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))]
            for i in range(len(a))]


def det3(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def rot(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    if axis == "x":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def fixed_matrix(order, a, b, c):
    """Fixed angles: first ORDER[0] by a, then ORDER[1] by b, then ORDER[2] by c."""
    return matmul(rot(order[2], c), matmul(rot(order[1], b), rot(order[0], a)))


def euler_matrix(order, a, b, c):
    """Euler angles about the rotating axes: R_ORDER[0](a) R_ORDER[1](b) R_ORDER[2](c)."""
    return matmul(rot(order[0], a), matmul(rot(order[1], b), rot(order[2], c)))


def axis_angle_matrix(axis, deg):
    n = math.sqrt(sum(x * x for x in axis))
    x, y, z = (v / n for v in axis)
    t = math.radians(deg)
    c, s, C = math.cos(t), math.sin(t), 1 - math.cos(t)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def quat_matrix(q):
    n = math.sqrt(sum(v * v for v in q))
    w, x, y, z = (v / n for v in q)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return [aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw]


def quat_axis_angle(axis, deg):
    n = math.sqrt(sum(v * v for v in axis))
    h = math.radians(deg) / 2
    return [math.cos(h)] + [math.sin(h) * v / n for v in axis]


def rotation_angle_deg(a, b):
    """Rotation angle between the rotations of unit quaternions a and b, in [0, 180]."""
    if sum(x * y for x, y in zip(a, b)) < 0:
        b = [-x for x in b]
    d = math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
    s = math.sqrt(sum((x + y) ** 2 for x, y in zip(a, b)))
    return math.degrees(4 * math.atan2(d, s))


def column(m, j):
    return [m[i][j] for i in range(3)]


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


# ---------------------------------------------------------------------------
# base class with assertions that name the command line
# ---------------------------------------------------------------------------

class CliTestCase(unittest.TestCase):
    maxDiff = None

    def fail_run(self, r, why):
        self.fail("%s%s" % (why, r.describe()))

    def check(self, cond, r, why):
        if not cond:
            self.fail_run(r, why)

    def assert_no_crash(self, r):
        self.check(not r.hung, r, "the program hung (ran longer than %ss)" % TIMEOUT_S)
        self.check(r.rc is not None and r.rc >= 0, r,
                   "the program crashed (killed by signal %s)" % (-r.rc if r.rc else "?"))

    def assert_no_nonfinite(self, r, allow_echo=True):
        """No 'nan' or 'inf' anywhere.  In an error message, a word that the user
        typed (the message quotes the bad value) is allowed; anything else is not."""
        typed = set()
        if allow_echo:
            for word in NONFINITE_WORD.findall(" ".join(r.argv[1:])):
                word = word.lower()
                typed.add("nan" if word == "nan" else "inf")
        for stream, text in (("stdout", r.out), ("stderr", r.err)):
            for word in NONFINITE_WORD.findall(text):
                kind = "nan" if word.lower() == "nan" else "inf"
                if kind not in typed or stream == "stdout":
                    self.fail_run(r, "%s contains %r" % (stream, word))

    def run_ok(self, *args):
        r = run(*args)
        self.assert_no_crash(r)
        self.check(r.rc == 0, r, "expected exit status 0")
        self.assert_no_nonfinite(r, allow_echo=False)
        return r

    def run_json(self, *args):
        r = self.run_ok(*args)
        try:
            j = json.loads(r.out, parse_constant=_reject_constant)
        except ValueError as e:
            self.fail_run(r, "stdout is not one strict JSON object: %s" % e)
        self.check(isinstance(j, dict), r, "the JSON output is not an object")
        self.assert_no_unexpected_null(r, j)
        return r, j

    # Only these fields may be null (docs/cli.md); a null anywhere else is a NaN
    # or infinity that the JSON writer turned into null.
    NULLABLE = {"ndc", "screen", "tilt_deg"}

    def assert_no_unexpected_null(self, r, j):
        def walk(x, path, key):
            if x is None:
                self.check(key in self.NULLABLE, r, "unexpected null at %s (NaN or infinity?)" % path)
            elif isinstance(x, dict):
                for k, v in x.items():
                    walk(v, "%s.%s" % (path, k), k)
            elif isinstance(x, list):
                for k, v in enumerate(x):
                    walk(v, "%s[%d]" % (path, k), key if key in self.NULLABLE else None)
        walk(j, "$", None)

    def assert_bad_input(self, args, names):
        """Exit 2, nothing on stdout, one 'attitude: error: ' message on stderr
        naming (one of) `names`; no crash; no NaN/inf that the user did not type."""
        if isinstance(names, str):
            names = [names]
        r = run(*args)
        self.assert_no_crash(r)
        self.check(r.rc == 2, r, "expected exit status 2 (bad input)")
        self.check(r.out == "", r, "expected nothing on stdout")
        self.check(r.err.startswith("attitude: error: "), r,
                   "stderr must start with 'attitude: error: '")
        self.check(r.err.count("attitude: error:") == 1, r,
                   "expected exactly one error message on stderr")
        first = r.err.splitlines()[0] if r.err else ""
        self.check(any(n in first for n in names), r,
                   "the error message must name %s" % " or ".join(repr(n) for n in names))
        self.assert_no_nonfinite(r)
        return r

    def assert_close(self, r, got, want, tol, what):
        def walk(g, w, path):
            if isinstance(w, (list, tuple)):
                self.check(isinstance(g, list) and len(g) == len(w), r,
                           "%s%s: expected a list of %d, got %r" % (what, path, len(w), g))
                for k, (gg, ww) in enumerate(zip(g, w)):
                    walk(gg, ww, "%s[%d]" % (path, k))
            else:
                self.check(isinstance(g, (int, float)) and not isinstance(g, bool)
                           and abs(g - w) <= tol, r,
                           "%s%s: got %r, expected %r (tolerance %g)\n  full value: %r\n  expected:   %r"
                           % (what, path, g, w, tol, got, want))
        walk(got, want, "")

    def assert_matrix3(self, r, m, what):
        self.check(isinstance(m, list) and len(m) == 3
                   and all(isinstance(row, list) and len(row) == 3 for row in m), r,
                   "%s: expected a 3x3 matrix (three rows of three), got %r" % (what, m))

    def assert_matrix4(self, r, m, what):
        self.check(isinstance(m, list) and len(m) == 4
                   and all(isinstance(row, list) and len(row) == 4 for row in m), r,
                   "%s: expected a 4x4 matrix (four rows of four), got %r" % (what, m))


# ---------------------------------------------------------------------------
# 1. bad input
# ---------------------------------------------------------------------------

GOOD_KEY = "fixed:xyz:10,20,30"
NONFINITE = ["NaN", "nan", "inf", "-inf", "1e999", "-1e999", "Infinity", "-nan"]


def bad_specs():
    """(label, spec) pairs, each of which must be rejected."""
    cases = [("empty spec", "")]
    # Non-finite or overflowing numbers in each kind of spec, in each position.
    templates = [
        "fixed:xyz:{},0,0", "fixed:zyz:0,{},0", "fixed:xyz:0,0,{}",
        "euler:xyz:{},0,0", "euler:zxz:0,0,{}",
        "axis:{},0,1:30", "axis:0,{},0:30", "axis:0,1,0:{}",
        "quat:{},0,0,0", "quat:1,0,{},0", "quat:1,0,0,{}",
        "exp:{},0,0", "exp:0,0,{}",
        "matrix:{},0,0,0,1,0,0,0,1", "matrix:1,0,0,0,{},0,0,0,1", "matrix:1,0,0,0,1,0,0,0,{}",
        "look:{},0,1", "look:0,0,{}", "look:0,0,1:{},1,0", "look:0,0,1:0,1,{}",
    ]
    for t in templates:
        for v in NONFINITE:
            cases.append(("non-finite number", t.format(v)))
    cases += [
        ("fixed with 2 angles", "fixed:xyz:1,2"),
        ("fixed with 4 angles", "fixed:xyz:1,2,3,4"),
        ("euler with 2 angles", "euler:zyx:1,2"),
        ("fixed without order", "fixed:1,2,3"),
        ("fixed without angles", "fixed:xyz"),
        ("fixed with empty angle", "fixed:xyz:1,,3"),
        ("fixed with trailing comma", "fixed:xyz:1,2,3,"),
        ("quat with 3", "quat:1,0,0"),
        ("quat with 5", "quat:1,0,0,0,0"),
        ("matrix with 8", "matrix:1,0,0,0,1,0,0,0"),
        ("matrix with 10", "matrix:1,0,0,0,1,0,0,0,1,0"),
        ("axis without angle", "axis:0,1,0"),
        ("axis without angle, trailing colon", "axis:0,1,0:"),
        ("axis with 2 components", "axis:0,1:30"),
        ("axis with 4 components", "axis:0,1,0,1:30"),
        ("exp with 2", "exp:1,2"),
        ("exp with 4", "exp:1,2,3,4"),
        ("look with 2", "look:1,2"),
        ("look up hint with 2", "look:0,0,1:0,1"),
        ("look with two up hints", "look:0,0,1:0,1,0:1,0,0"),
        ("kind only", "fixed"),
        ("kind only, colon", "quat:"),
        ("unknown order xxy", "fixed:xxy:1,2,3"),
        ("unknown order xyzz", "fixed:xyzz:1,2,3"),
        ("unknown order abc", "fixed:abc:1,2,3"),
        ("unknown order xxy (euler)", "euler:xxy:1,2,3"),
        ("unknown order xyzz (euler)", "euler:xyzz:1,2,3"),
        ("unknown order abc (euler)", "euler:abc:1,2,3"),
        ("unknown order xy", "fixed:xy:1,2,3"),
        ("unknown kind", "foo:1,2,3"),
        ("unknown kind, no colon", "foo"),
        ("unknown kind, empty", ":1,2,3"),
        ("zero quaternion", "quat:0,0,0,0"),
        ("zero quaternion, negative zeros", "quat:-0,0,-0,0"),
        ("zero axis", "axis:0,0,0:30"),
        ("zero axis, zero angle", "axis:0,0,0:0"),
        ("non-orthonormal matrix (scaled row)", "matrix:1,0,0,0,2,0,0,0,1"),
        ("non-orthonormal matrix (shear)", "matrix:1,0.01,0,0,1,0,0,0,1"),
        ("non-orthonormal matrix (zero)", "matrix:0,0,0,0,0,0,0,0,0"),
        ("non-orthonormal matrix (uniform scale)", "matrix:2,0,0,0,2,0,0,0,2"),
        ("reflection matrix", "matrix:1,0,0,0,1,0,0,0,-1"),
        ("reflection matrix (-I)", "matrix:-1,0,0,0,-1,0,0,0,-1"),
        ("reflection matrix (swap)", "matrix:0,1,0,1,0,0,0,0,1"),
        ("look with zero direction", "look:0,0,0"),
        ("look with zero direction and hint", "look:0,0,0:0,0,1"),
        ("look along the default up", "look:0,1,0"),
        ("look against the default up", "look:0,-2,0"),
        ("look parallel to the hint", "look:1,0,0:2,0,0"),
        ("look antiparallel to the hint", "look:1,2,3:-2,-4,-6"),
        ("look with zero up hint", "look:0,0,1:0,0,0"),
        ("trailing garbage", "fixed:xyz:1,2,3x"),
        ("trailing garbage (quat)", "quat:1,0,0,0x"),
        ("trailing garbage (axis angle)", "axis:0,1,0:90deg"),
        ("trailing garbage (exp)", "exp:0,0,1rad"),
        ("trailing colon", "fixed:xyz:1,2,3:"),
        ("leading garbage", "xfixed:xyz:1,2,3"),
        ("words for numbers", "fixed:xyz:a,b,c"),
        ("hex number", "quat:0x1,0,0,0"),
    ]
    return cases


def pipeline_opts(**over):
    """A valid pipeline command line with some options replaced (None removes one)."""
    opts = {"--eye": "0,0,-10", "--coi": "0,0,0", "--fov": "90", "--near": "1",
            "--far": "100", "--size": "200x100"}
    for k, v in over.items():
        opts["--" + k.replace("_", "-")] = v
    args = ["pipeline"]
    for k, v in opts.items():
        if v is not None:
            args += opt(k, v)
    return args


def bad_vectors():
    vs = ["", "1,2", "1,2,3,4", "1,2,3x", "a,b,c", "1,,3", "1,2,3,", "1;2;3"]
    for v in NONFINITE:
        vs += ["%s,0,0" % v, "0,0,%s" % v]
    return vs


class BadInput(CliTestCase):
    """Section 1 of the brief: bad input exits 2 with one named error and no output."""

    def test_interp_bad_from(self):
        for label, spec in bad_specs():
            with self.subTest(label=label, spec=spec):
                self.assert_bad_input(["interp", "--from", spec, "--to", GOOD_KEY], "--from")

    def test_interp_bad_to(self):
        for label, spec in bad_specs():
            with self.subTest(label=label, spec=spec):
                self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to", spec], "--to")

    def test_interp_bad_to_with_json(self):
        # --json must not change the error path (nothing on stdout).
        for spec in ["", "quat:0,0,0,0", "fixed:xyz:nan,0,0", "matrix:1,0,0,0,1,0,0,0,-1"]:
            with self.subTest(spec=spec):
                self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to", spec, "--json"], "--to")

    def test_interp_bad_t(self):
        for t in ["2", "-0.1", "1.0000001", "-1e-300", "abc", "", "0.5,", ",0.5", "0.5,,1",
                  "0.5x", "nan", "NaN", "inf", "-inf", "1e999", "0,nan", "0,1,2", "0.5;1"]:
            with self.subTest(t=t):
                self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to", "axis:0,1,0:90"]
                                      + opt("--t", t), "--t")

    def test_interp_bad_order(self):
        for order in ["xxy", "xyzz", "abc", "xy", "", "x", "xyx,", "nan"]:
            with self.subTest(order=order):
                self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to", "axis:0,1,0:90"]
                                      + opt("--order", order), "--order")

    def test_interp_bad_method(self):
        for m in [["foo"], ["slerp,foo"], ["axis_angle"], ["slerp", "bogus"], ["Slerp!"], ["nan"]]:
            with self.subTest(method=m):
                args = ["interp", "--from", GOOD_KEY, "--to", "axis:0,1,0:90"]
                for x in m:
                    args += opt("--method", x)
                self.assert_bad_input(args, "--method")

    def test_interp_missing_required(self):
        self.assert_bad_input(["interp"], ["--from", "--to", "--key"])
        self.assert_bad_input(["interp", "--to", GOOD_KEY], "--from")
        self.assert_bad_input(["interp", "--from", GOOD_KEY], "--to")
        self.assert_bad_input(["interp", "--from", GOOD_KEY, "--json"], "--to")
        self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to"], "--to")
        self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to", GOOD_KEY, "--t"], "--t")
        self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to", GOOD_KEY, "--method"], "--method")

    def test_sequence_bad_keys(self):
        """SPEC section 6: equal or decreasing times are refused, naming the key."""
        k0, k1 = "0:axis:0,0,1:0", "1:axis:0,0,1:90"
        self.assert_bad_input(["interp", "--key", k0], ["--key '0:axis:0,0,1:0'"])
        r = self.assert_bad_input(["interp", "--key", k0, "--key", "0:axis:0,1,0:10"],
                                  ["--key '0:axis:0,1,0:10'"])
        self.check("not after" in r.err, r, "the message should say the time is not after the last")
        self.assert_bad_input(["interp", "--key", k0, "--key", k1, "--key", "0.5:quat:1,0,0,0"],
                              ["--key '0.5:quat:1,0,0,0'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", "nan:quat:1,0,0,0"], ["--key 'nan:quat:1,0,0,0'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", "2"], ["--key '2'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", "2:quat:0,0,0,0"], ["--key '2:quat:0,0,0,0'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", "x:quat:1,0,0,0"], ["--key 'x:quat:1,0,0,0'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", k1, "--at", "1.5"], ["--at '1.5'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", k1, "--at", "0,nan"], ["--at '0,nan'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", k1, "--t", "0.5"], ["--t '0.5'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", k1, "--from", GOOD_KEY], ["--from"])
        self.assert_bad_input(["interp", "--key", k0, "--key", k1, "--method", "squid"], ["--method 'squid'"])
        self.assert_bad_input(["interp", "--key", k0, "--key", k1, "--method", "gltf-cubicspline"],
                              ["--method 'gltf-cubicspline'"])
        self.assert_bad_input(["interp", "--from", GOOD_KEY, "--to", GOOD_KEY, "--at", "0.5"], ["--at '0.5'"])

    def test_interp_unknown_options(self):
        base = ["interp", "--from", GOOD_KEY, "--to", GOOD_KEY]
        self.assert_bad_input(base + ["--bogus"], "--bogus")
        self.assert_bad_input(base + ["--frobnicate=1"], "--frobnicate")
        self.assert_bad_input(base + ["--long-way=maybe"], "--long-way")
        self.assert_bad_input(base + ["stray"], "stray")

    def test_pipeline_bad_vectors(self):
        for name in ["eye", "coi", "up", "point"]:
            for v in bad_vectors():
                with self.subTest(option=name, value=v):
                    if name == "eye":
                        args = pipeline_opts(eye=v)
                    elif name == "coi":
                        args = pipeline_opts(coi=v)
                    else:
                        args = pipeline_opts() + opt("--" + name, v)
                    self.assert_bad_input(args, "--" + name)

    def test_pipeline_bad_second_point(self):
        self.assert_bad_input(pipeline_opts() + ["--point", "0,0,0", "--point", "1,2"], "--point")

    def test_pipeline_eye_equals_coi(self):
        self.assert_bad_input(pipeline_opts(eye="1,2,3", coi="1,2,3"), ["--eye", "--coi"])
        self.assert_bad_input(pipeline_opts(eye="0,0,0", coi="-0,0,0"), ["--eye", "--coi"])

    def test_pipeline_bad_fov(self):
        for fov in ["0", "180", "-5", "200", "-0", "180.0000001", "abc", "", "90deg",
                    "nan", "inf", "-inf", "1e999"]:
            with self.subTest(fov=fov):
                self.assert_bad_input(pipeline_opts(fov=fov), "--fov")
        self.assert_bad_input(pipeline_opts(fov="0", fov_axis="horizontal"), "--fov")
        self.assert_bad_input(pipeline_opts(fov="180", fov_axis="horizontal"), "--fov")

    def test_pipeline_bad_fov_axis(self):
        for axis in ["diagonal", "", "Vertical ", "x"]:
            with self.subTest(fov_axis=axis):
                self.assert_bad_input(pipeline_opts(fov_axis=axis), "--fov-axis")

    def test_pipeline_bad_near(self):
        for near in ["0", "-1", "-0", "-1e-300", "abc", "", "nan", "inf", "1e999"]:
            with self.subTest(near=near):
                self.assert_bad_input(pipeline_opts(near=near), "--near")

    def test_pipeline_bad_far(self):
        for near, far in [("1", "1"), ("1", "0.5"), ("1", "-100"), ("5", "2"),
                          ("1", "abc"), ("1", ""), ("1", "nan"), ("1", "inf"), ("1", "1e999")]:
            with self.subTest(near=near, far=far):
                self.assert_bad_input(pipeline_opts(near=near, far=far), "--far")

    def test_pipeline_bad_size(self):
        for size in ["0x10", "10x0", "10x", "x10", "abc", "", "10", "10x10x10", "1.5x10",
                     "-10x10", "10x-10", "65537x10", "10x65537", "99999999999x1", "nanxnan",
                     "infx10", "10 x 10", "0x0"]:
            with self.subTest(size=size):
                self.assert_bad_input(pipeline_opts(size=size), "--size")

    def test_pipeline_bad_up_and_tilt(self):
        self.assert_bad_input(pipeline_opts() + ["--up", "0,0,0"], "--up")
        self.assert_bad_input(pipeline_opts() + opt("--up", "-0,0,-0"), "--up")
        self.assert_bad_input(pipeline_opts() + ["--up", "0,1,0", "--tilt", "10"], ["--up", "--tilt"])
        self.assert_bad_input(pipeline_opts() + ["--tilt", "0", "--up", "1,0,0"], ["--up", "--tilt"])
        for tilt in ["abc", "", "nan", "inf", "-inf", "1e999", "10deg"]:
            with self.subTest(tilt=tilt):
                self.assert_bad_input(pipeline_opts() + opt("--tilt", tilt), "--tilt")

    def test_pipeline_missing_required(self):
        for name in ["eye", "coi", "fov", "near", "far", "size"]:
            with self.subTest(missing=name):
                self.assert_bad_input(pipeline_opts(**{name: None}), "--" + name)
        self.assert_bad_input(["pipeline"], ["--eye", "--coi", "--fov", "--near", "--far", "--size"])
        self.assert_bad_input(pipeline_opts() + ["--point"], "--point")

    def test_pipeline_unknown_options(self):
        self.assert_bad_input(pipeline_opts() + ["--bogus"], "--bogus")
        self.assert_bad_input(pipeline_opts() + ["--frobnicate=1"], "--frobnicate")
        self.assert_bad_input(pipeline_opts() + ["--from", GOOD_KEY], "--from")
        self.assert_bad_input(pipeline_opts() + ["stray"], "stray")

    def test_no_subcommand(self):
        r = self.assert_bad_input([], ["subcommand", "interp", "pipeline"])
        self.check("subcommand" in r.err, r, "the message should say a subcommand is needed")

    def test_unknown_subcommand(self):
        self.assert_bad_input(["frobnicate"], "frobnicate")
        self.assert_bad_input(["frobnicate", "--from", GOOD_KEY], "frobnicate")

    def test_unknown_top_level_option(self):
        self.assert_bad_input(["--bogus"], "--bogus")
        self.assert_bad_input(["--bogus", "interp", "--from", GOOD_KEY, "--to", GOOD_KEY], "--bogus")


class Robustness(CliTestCase):
    """Extreme but finite inputs: any answer is fine except a crash, a hang or
    NaN/inf in the output. Accepted input must give exit 0; rejected input 2."""

    def assert_sane(self, args, names):
        r = run(*args)
        self.assert_no_crash(r)
        self.check(r.rc in (0, 2), r, "expected exit status 0 or 2")
        if r.rc == 0:
            self.assert_no_nonfinite(r, allow_echo=False)
            if "--json" in args:
                try:
                    j = json.loads(r.out, parse_constant=_reject_constant)
                except ValueError as e:
                    self.fail_run(r, "stdout is not strict JSON: %s" % e)
                self.assert_no_unexpected_null(r, j)
        else:
            self.check(r.out == "", r, "expected nothing on stdout with exit status 2")
            self.check(r.err.startswith("attitude: error: "), r,
                       "stderr must start with 'attitude: error: '")
            self.check(any(n in r.err for n in names), r,
                       "the error message must name %s" % " or ".join(names))
            self.assert_no_nonfinite(r)

    def test_extreme_specs(self):
        specs = ["fixed:xyz:1e300,0,0", "fixed:xyz:1e9,-1e9,1e8", "euler:zyz:1e-300,5e-324,0",
                 "axis:1e-300,0,0:90", "axis:1e300,1e300,1e300:90", "axis:5e-324,0,0:1e300",
                 "axis:0,1,0:1e20", "quat:1e-300,0,0,0", "quat:1e300,1e300,1e300,1e300",
                 "quat:5e-324,5e-324,0,0", "quat:1.7e308,1.7e308,-1.7e308,1.7e308",
                 "exp:1e300,0,0", "exp:1e-300,0,0", "exp:1e8,1e8,1e8", "exp:3.141592653589793,0,0",
                 "look:1e-300,0,1e-300", "look:1e300,1e300,1e300", "look:5e-324,0,0",
                 "look:1,1e-300,0:1e300,1,0", "look:0,1,1e-15",
                 "matrix:1,0,0,0,1,0,0,0,1.0000001", "matrix:1,1e-7,0,-1e-7,1,0,0,0,1"]
        for spec in specs:
            for method in ["all"]:
                with self.subTest(spec=spec):
                    self.assert_sane(["interp", "--from", spec, "--to", "quat:0,0,1,0",
                                      "--method", method, "--json"], ["--from"])
                    self.assert_sane(["interp", "--from", "axis:1,1,1:179.9999999", "--to", spec,
                                      "--method", method, "--long-way"], ["--to"])

    def test_extreme_pipeline(self):
        cases = [pipeline_opts(eye="1e300,0,0", coi="-1e300,0,0"),
                 pipeline_opts(eye="1e-300,0,0", coi="0,0,0"),
                 pipeline_opts(near="1e-300", far="1e300"),
                 pipeline_opts(near="1", far="1.0000000000000002"),
                 pipeline_opts(fov="1e-300"),
                 pipeline_opts(fov="179.99999999999997"),
                 pipeline_opts(size="65536x1"),
                 pipeline_opts() + ["--tilt", "1e300"],
                 pipeline_opts() + ["--up", "1e-300,1e300,0"],
                 pipeline_opts() + ["--up", "0,0,1e-300"],
                 pipeline_opts() + ["--point", "1e300,1e300,1e300", "--point", "0,0,-10",
                                    "--point", "5e-324,0,-10", "--point=-1e308,1e308,1e308"]]
        for args in cases:
            with self.subTest(args=args):
                self.assert_sane(args + ["--json"], ["--"])
                self.assert_sane(args, ["--"])


# ---------------------------------------------------------------------------
# 2. success paths
# ---------------------------------------------------------------------------

SAMPLE_FIELDS = ["method", "t", "matrix", "det", "orthonormality_error", "quat",
                 "angle_from_slerp_deg", "fixed_deg", "axis", "angle_deg", "exp"]


class HelpAndVersion(CliTestCase):
    def test_program_help(self):
        r = self.run_ok("--help")
        for word in ["interp", "pipeline", "--version"]:
            self.check(word in r.out, r, "--help should mention %r" % word)

    def test_interp_help(self):
        r = self.run_ok("interp", "--help")
        for word in ["--from", "--to", "--method", "--t", "--order", "--long-way", "--json"]:
            self.check(word in r.out, r, "interp --help should mention %r" % word)

    def test_pipeline_help(self):
        r = self.run_ok("pipeline", "--help")
        for word in ["--eye", "--coi", "--up", "--tilt", "--fov", "--fov-axis", "--near",
                     "--far", "--size", "--point", "--json"]:
            self.check(word in r.out, r, "pipeline --help should mention %r" % word)

    def test_help_wins_over_missing_options(self):
        self.run_ok("interp", "--from", GOOD_KEY, "--help")
        self.run_ok("pipeline", "--eye", "0,0,0", "--help")

    def test_version(self):
        r = self.run_ok("--version")
        self.check(re.fullmatch(r"attitude \d+\.\d+\.\d+\s*", r.out) is not None, r,
                   "--version should print 'attitude X.Y.Z'")
        self.check(r.err == "", r, "--version should print nothing on stderr")

    def test_data_folder(self):
        # The build tree's program reads the checkout's assets/; the variable
        # overrides it (installed copies: tests/package).
        r = self.run_ok("--data-folder")
        folder = r.out.rstrip("\n")
        self.check(os.path.isfile(os.path.join(folder, "aircraft.glb")), r,
                   "--data-folder should print a folder holding aircraft.glb")
        self.check(os.path.isdir(os.path.join(folder, "scenarios")), r, "... and scenarios/")
        env = dict(os.environ, ATTITUDE_DATA_DIR="/somewhere/else")
        p = subprocess.run([ATTITUDE, "--data-folder"], capture_output=True, text=True, env=env, timeout=TIMEOUT_S)
        self.assertEqual(p.stdout, "/somewhere/else\n")
        self.assert_bad_input(["--data-folder", "extra"], "--data-folder")


class InterpSuccess(CliTestCase):
    def test_sequence_json(self):
        """A sequence's samples carry time, segment and angular velocity (SPEC section 6);
        piecewise slerp turns at a constant rate, here 90 degrees about z in 2 s and then
        90 degrees in 1 s about Rz(90) x = y (fixed xyz (90, 0, 90) is Rz(90) Rx(90): the
        world-frame turn from Rz(90) is Rz(90) Rx(90) Rz(-90)), and each curve passes
        through the keys."""
        keys = ["10:axis:0,0,1:0", "12:axis:0,0,1:90", "13:fixed:xyz:90,0,90"]
        args = ["interp"]
        for k in keys:
            args += ["--key", k]
        r, j = self.run_json(*(args + ["--method", "slerp,squad,rotation-spline,gltf-step",
                                       "--at", "10,11,12,12.5,13", "--json"]))
        self.check([k["time"] for k in j["keys"]] == [10, 12, 13], r, "keys[*].time")
        self.check(len(j["samples"]) == 20, r, "one sample per (method, time)")
        for s in j["samples"]:
            for f in ("method", "time", "segment", "u", "quat", "matrix", "angular_velocity",
                      "angular_acceleration", "derivative"):
                self.check(f in s, r, "a sample lacks %r" % f)
        slerp = [s for s in j["samples"] if s["method"] == "slerp"]
        self.assertEqual([s["segment"] for s in slerp], [0, 0, 1, 1, 1])
        q = math.pi / 4
        self.assert_close(r, slerp[1]["angular_velocity"], [0, 0, q], 1e-12, "slerp at 11")
        self.assert_close(r, slerp[3]["angular_velocity"], [0, 2 * q, 0], 1e-12, "slerp at 12.5")
        self.check(all(s["derivative"] == "analytic" for s in slerp), r, "slerp's rate is analytic")
        half = math.sqrt(0.5)
        for m in ("squad", "rotation-spline"):
            at12 = [s for s in j["samples"] if s["method"] == m][2]
            self.assert_close(r, [abs(c) for c in at12["quat"]], [half, 0, 0, half], 1e-12, m + " at key 1")
        step = [s for s in j["samples"] if s["method"] == "gltf-step"]
        self.assert_close(r, step[1]["quat"], [1, 0, 0, 0], 1e-15, "gltf-step holds key 0 until 12")
        self.assert_close(r, step[1]["angular_velocity"], [0, 0, 0], 0, "gltf-step does not turn")
        # The table names every curve and each key.
        t = self.run_ok(*args)
        for m in ("slerp", "bezier-slerp", "squad", "rotation-spline", "fixed-catmull-rom"):
            self.check("[%s]" % m in t.out, t, "the table should list %r" % m)

    def test_scenario_file(self):
        """interp --scenario takes a file's keys, methods and curves, order, long way and t: the
        same samples as the arguments they stand for; a sequence's t are times over its keys."""
        here = os.path.dirname(os.path.abspath(__file__))
        presets = os.path.join(here, "..", "..", "assets", "scenarios")
        loop = os.path.join(presets, "sequence-loop.json")
        r, j = self.run_json("interp", "--scenario", loop, "--json")
        self.assertEqual(sorted({s["method"] for s in j["samples"]}),
                         sorted(["slerp", "bezier-slerp", "squad", "rotation-spline"]))
        self.assertEqual({s["time"] for s in j["samples"]}, {1.5}, "t = 0.5 of keys at 0 to 3")
        keys = ["--key", "0:fixed:xyz:0,0,0", "--key", "1:fixed:xyz:0,90,0", "--key", "2:fixed:xyz:-90,0,0",
                "--key", "3:fixed:xyz:0,0,0"]
        r2, j2 = self.run_json("interp", *keys, "--method", "slerp,bezier-slerp,squad,rotation-spline",
                               "--at", "1.5", "--json")
        self.assertEqual(j["samples"], j2["samples"])
        # --at and --method given as well replace the file's.
        r, j = self.run_json("interp", "--scenario", loop, "--at", "0,3", "--method", "squad", "--json")
        self.assertEqual([(s["method"], s["time"]) for s in j["samples"]], [("squad", 0), ("squad", 3)])
        # A two-key file: its t values and methods.
        r, j = self.run_json("interp", "--scenario", os.path.join(presets, "matrix-nonsense.json"), "--json")
        self.assertEqual({s["t"] for s in j["samples"]}, {0.5})
        self.assertEqual(len(j["samples"]), 5)
        # A file's animation channel: the same as --model and --animation, the file's own
        # CUBICSPLINE sampler (with its tangents) shown after the scenario's curves.
        import tempfile
        fixture = os.path.join(here, "..", "model", "fixtures", "animated.gltf")
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "anim.json")
            with open(path, "w") as f:
                json.dump({"model": {"path": os.path.abspath(fixture)}, "keys": {"animation": "2:wing"},
                           "methods": ["slerp"], "curves": ["squad"], "t": [0, 0.25, 1]}, f)
            r, j = self.run_json("interp", "--scenario", path, "--json")
            r2, j2 = self.run_json("interp", "--model", os.path.abspath(fixture), "--animation", "2:wing",
                                   "--method", "slerp,squad,gltf-cubicspline", "--at", "0,0.25,1", "--json")
            self.assertEqual(j["samples"], j2["samples"])
            self.assertEqual(j["animation"]["interpolation"], "CUBICSPLINE")
            with open(path, "w") as f:
                json.dump({"model": {"path": os.path.abspath(fixture)}, "keys": {"animation": "9"}}, f)
            self.assert_bad_input(["interp", "--scenario", path], ["keys.animation '9'"])
            self.assert_bad_input(["shot", path, "-o", os.path.join(tmp, "out.png")], ["keys.animation '9'"])
            self.check(not os.path.exists(os.path.join(tmp, "out.png")), r, "a refused shot writes nothing")
        self.assert_bad_input(["interp", "--scenario", loop, "--from", GOOD_KEY], ["--from", "--scenario"])
        self.assert_bad_input(["interp", "--scenario", os.path.join(presets, "round-off.json")],
                              ["--scenario", "round-off.json", "no keys"])
        self.assert_bad_input(["interp", "--scenario", os.path.join(presets, "no-such.json")],
                              ["--scenario", "no-such.json"])

    def test_default_table(self):
        r = self.run_ok("interp", "--from", "fixed:xyz:0,90,0", "--to", "fixed:xyz:90,45,90")
        for m in FIVE:
            self.check(m in r.out, r, "the table should contain method id %r" % m)
        self.check(r.err == "", r, "expected nothing on stderr")
        r = self.run_ok("interp", "--from", "axis:0,1,0:90", "--to", "axis:0,1,0:-90",
                        "--method", "all")
        for m in ALL_EIGHT:
            self.check(m in r.out, r, "the table should contain method id %r" % m)

    def test_default_json(self):
        r, j = self.run_json("interp", "--from", "fixed:xyz:0,90,0", "--to", "axis:1,2,3:200",
                             "--json")
        for k in ["from", "to", "samples", "order", "long_way"]:
            self.check(k in j, r, "the JSON object lacks %r" % k)
        self.check(j["order"] == "xyz", r, "default order should be xyz")
        self.check(j["long_way"] is False, r, "default long_way should be false")
        for key, spec, rep in [("from", "fixed:xyz:0,90,0", "fixed"), ("to", "axis:1,2,3:200", None)]:
            k = j[key]
            for f in ["spec", "representation", "matrix", "quat"]:
                self.check(f in k, r, "%s lacks %r" % (key, f))
            self.check(k["spec"] == spec, r, "%s.spec should be the spec as given" % key)
            if rep:
                self.check(k["representation"] == rep, r, "%s.representation should be %r" % (key, rep))
            self.assert_matrix3(r, k["matrix"], key + ".matrix")
            q = k["quat"]
            self.check(len(q) == 4 and q[0] >= 0, r, "%s.quat should be canonical (w >= 0)" % key)
            self.assert_close(r, sum(x * x for x in q), 1.0, 1e-12, key + ".quat squared norm")
        samples = j["samples"]
        got = [(s.get("method"), s.get("t")) for s in samples]
        want = [(m, t) for m in FIVE for t in DEFAULT_T]
        self.check(got == want, r, "samples should be the five methods x t = 0,0.25,0.5,0.75,1 "
                   "in the documented order; got %r" % got)
        for s in samples:
            for f in SAMPLE_FIELDS:
                self.check(f in s, r, "sample %s t=%s lacks %r" % (s["method"], s["t"], f))
            self.check(("nearest_rotation_unique" in s) == (s["method"] == "matrix"), r,
                       "nearest_rotation_unique must appear for matrix lerp only (sample %s)" % s["method"])
            self.assert_matrix3(r, s["matrix"], "sample matrix")
            self.check(len(s["quat"]) == 4 and len(s["fixed_deg"]) == 3 and len(s["axis"]) == 3
                       and len(s["exp"]) == 3, r, "sample vectors have the wrong lengths")
            self.assert_close(r, s["det"], det3(s["matrix"]), 1e-9, "det of %s" % s["method"])
            self.assert_close(r, sum(x * x for x in s["quat"]), 1.0, 1e-12, "|quat|^2 of %s" % s["method"])
            if s["method"] == "slerp":
                self.assert_close(r, s["angle_from_slerp_deg"], 0.0, 1e-9, "slerp angle_from_slerp_deg")

    def test_method_all(self):
        r, j = self.run_json("interp", "--from", "quat:1,0,0,0", "--to", "exp:0,1,0",
                             "--method", "all", "--json")
        methods = [s["method"] for s in j["samples"]]
        self.check(len(methods) == 40 and sorted(set(methods)) == sorted(ALL_EIGHT), r,
                   "--method all should give the eight methods x five t values; got %r" % methods)
        for m in ALL_EIGHT:
            ts = [s["t"] for s in j["samples"] if s["method"] == m]
            self.check(ts == DEFAULT_T, r, "method %s should have t = 0,0.25,0.5,0.75,1; got %r" % (m, ts))
        # Each method's samples are contiguous.
        blocks = [m for k, m in enumerate(methods) if k == 0 or methods[k - 1] != m]
        self.check(len(blocks) == 8, r, "each method's samples should be together; got %r" % blocks)

    def test_method_list_and_repeat(self):
        want = [("slerp", 0.0), ("slerp", 0.5), ("fixed", 0.0), ("fixed", 0.5)]
        for args in (["--method", "slerp,fixed"], ["--method", "slerp", "--method", "fixed"],
                     ["--method=slerp,fixed"]):
            r, j = self.run_json("interp", "--from", GOOD_KEY, "--to", "axis:0,1,0:90", "--t", "0,0.5",
                                 "--json", *args)
            got = [(s["method"], s["t"]) for s in j["samples"]]
            self.check(got == want, r, "expected samples %r, got %r" % (want, got))
        r, j = self.run_json("interp", "--from", GOOD_KEY, "--to", "axis:0,1,0:90", "--t", "1,0",
                             "--method", "expmap,nlerp", "--method", "matrix", "--json")
        got = [(s["method"], s["t"]) for s in j["samples"]]
        want = [("expmap", 1.0), ("expmap", 0.0), ("nlerp", 1.0), ("nlerp", 0.0),
                ("matrix", 1.0), ("matrix", 0.0)]
        self.check(got == want, r, "methods and t values in the order given: expected %r, got %r"
                   % (want, got))

    def test_every_order_accepted(self):
        for order in ORDERS:
            with self.subTest(order=order):
                r, j = self.run_json("interp", "--from", "fixed:%s:10,20,30" % order,
                                     "--to", "euler:%s:-40,50,60" % order, "--order", order,
                                     "--t", "0.5", "--method", "fixed,euler", "--json")
                self.check(j["order"] == order, r, "order should be echoed")

    KEY_PAIRS = [
        ("fixed:xyz:0,90,0", "fixed:xyz:90,45,90"),
        ("euler:zxz:10,20,30", "exp:0.3,-2,1"),
        ("axis:1,2,3:200", "quat:0.5,0.5,-0.5,0.5"),
        ("axis:0,0,1:30", "axis:0,0,-1:50"),
        ("quat:-1,0,0,0.2", "exp:0,0,4"),
        ("matrix:0,-1,0,1,0,0,0,0,1", "look:3,-4,5"),
        ("look:1,0,0:0,0,1", "fixed:zyz:30,100,-40"),
        ("fixed:xyz:0,90,0", "fixed:xyz:0,90,0"),
        ("quat:1,0,0,0", "quat:0,1,0,0"),
        ("axis:0,1,0:90", "axis:0,1,0:-90"),
        ("euler:xyz:0,90,0", "axis:1,0,0:0"),
    ]

    def test_endpoints_equal_keys(self):
        for k0, k1 in self.KEY_PAIRS:
            for extra in ([], ["--long-way"], ["--order", "yzy"]):
                with self.subTest(from_=k0, to=k1, extra=extra):
                    r, j = self.run_json("interp", "--from", k0, "--to", k1, "--method", "all",
                                         "--t", "0,1", "--json", *extra)
                    m0, m1 = j["from"]["matrix"], j["to"]["matrix"]
                    for key, m in (("from", m0), ("to", m1)):
                        self.assert_close(r, det3(m), 1.0, 1e-12, "%s.matrix determinant" % key)
                        mtm = matmul([list(x) for x in zip(*m)], m)
                        self.assert_close(r, mtm, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], 1e-12,
                                          "%s.matrix^T %s.matrix" % (key, key))
                    self.check(len(j["samples"]) == 16, r, "expected 8 methods x 2 t values")
                    for s in j["samples"]:
                        want = m0 if s["t"] == 0 else m1
                        self.assert_close(r, s["matrix"], want, TOL,
                                          "%s at t=%s should equal the key" % (s["method"], s["t"]))
                        self.assert_close(r, s["angle_from_slerp_deg"], 0.0, 1e-9,
                                          "%s at t=%s angle_from_slerp_deg" % (s["method"], s["t"]))

    def test_key_matrices_follow_conventions(self):
        cases = [
            ("fixed:xyz:10,20,30", fixed_matrix("xyz", 10, 20, 30)),
            ("fixed:zyz:30,100,-40", fixed_matrix("zyz", 30, 100, -40)),
            ("fixed:yxz:-170,89,45", fixed_matrix("yxz", -170, 89, 45)),
            ("euler:xyz:10,20,30", euler_matrix("xyz", 10, 20, 30)),
            ("euler:xyz:10,20,30", fixed_matrix("zyx", 30, 20, 10)),  # Eq 2.23
            ("euler:zxz:10,20,30", euler_matrix("zxz", 10, 20, 30)),
            ("axis:1,2,3:200", axis_angle_matrix([1, 2, 3], 200)),
            ("axis:0,0,-2:30", axis_angle_matrix([0, 0, -1], 30)),
            ("quat:0.5,0.5,-0.5,0.5", quat_matrix([0.5, 0.5, -0.5, 0.5])),
            ("quat:-2,0,0,0.4", quat_matrix([-2, 0, 0, 0.4])),
            ("exp:0.3,-2,1", axis_angle_matrix([0.3, -2, 1],
                                               math.degrees(math.sqrt(0.09 + 4 + 1)))),
            ("matrix:0,-1,0,1,0,0,0,0,1", [[0, -1, 0], [1, 0, 0], [0, 0, 1]]),
            ("fixed:xyz:0,0,90", [[0, -1, 0], [1, 0, 0], [0, 0, 1]]),  # +x -> +y, counter-clockwise
        ]
        for spec, want in cases:
            with self.subTest(spec=spec):
                r, j = self.run_json("interp", "--from", spec, "--to", spec, "--t", "0",
                                     "--method", "slerp", "--json")
                self.assert_close(r, j["from"]["matrix"], want, 1e-12, "matrix of " + spec)

    def test_long_way(self):
        for k0, k1 in [("fixed:xyz:10,20,30", "axis:1,1,0:100"),
                       ("fixed:xyz:0,90,0", "fixed:xyz:90,45,90"),
                       ("quat:1,0,0,0", "axis:0,0,1:170"),
                       ("quat:0.5,0.5,0.5,0.5", "quat:-0.6,0.5,0.5,-0.4"),
                       ("look:1,0,0", "euler:zxz:170,-20,5")]:
            with self.subTest(from_=k0, to=k1):
                base = ["interp", "--from", k0, "--to", k1, "--method", "slerp", "--t", "0.5", "--json"]
                r1, short = self.run_json(*base)
                r2, long_ = self.run_json(*(base + ["--long-way"]))
                self.check(long_["long_way"] is True, r2, "long_way should be true")
                q0, q1 = short["from"]["quat"], short["to"]["quat"]
                total = rotation_angle_deg(q0, q1)
                hs, hl = short["samples"][0]["quat"], long_["samples"][0]["quat"]
                between = rotation_angle_deg(hs, hl)
                self.check(between > 1e-6, r2, "--long-way did not change slerp's halfway "
                           "(shortest %r, long %r)" % (hs, hl))
                # The two halfways are on the same great circle, half a turn apart.
                self.assert_close(r2, between, 180.0, 1e-9,
                                  "rotation between the shortest and long halfways (deg)")
                self.assert_close(r1, rotation_angle_deg(q0, hs), total / 2, TOL_DEG,
                                  "shortest halfway's angle from K0 (deg)")
                self.assert_close(r2, rotation_angle_deg(q0, hl), (360 - total) / 2, TOL_DEG,
                                  "long-way halfway's angle from K0 (deg)")
                self.assert_close(r2, rotation_angle_deg(q1, hl), (360 - total) / 2, TOL_DEG,
                                  "long-way halfway's angle from K1 (deg)")


    def test_long_way_tie(self):
        # q0 . q1 == 0 exactly: both paths are 180 degrees; q1 is kept either way.
        base = ["interp", "--from", "quat:0.5,0.5,0.5,0.5", "--to", "quat:-0.5,0.5,0.5,-0.5",
                "--method", "slerp", "--t", "0.5", "--json"]
        r1, short = self.run_json(*base)
        r2, long_ = self.run_json(*(base + ["--long-way"]))
        self.assert_close(r2, long_["samples"][0]["quat"], short["samples"][0]["quat"], 1e-12,
                          "slerp halfway with a tie, --long-way vs default")
        self.assert_close(r1, rotation_angle_deg(short["from"]["quat"], short["samples"][0]["quat"]),
                          90.0, TOL_DEG, "halfway's angle from K0 with a 180-degree tie")


class PipelineSuccess(CliTestCase):
    FIELDS = ["eye", "coi", "up", "tilt_deg", "fov_deg", "fov_axis", "near", "far", "size",
              "aspect", "u", "v", "w", "degenerate_up", "world_to_eye", "perspective",
              "image_to_screen", "points"]
    POINT_FIELDS = ["world", "eye", "clip", "ndc", "screen", "inside"]

    def test_json_fields(self):
        r, j = self.run_json(*(pipeline_opts() + ["--point", "0,0,0", "--point", "1,2,3", "--json"]))
        for f in self.FIELDS:
            self.check(f in j, r, "pipeline JSON lacks %r" % f)
        self.check(j["tilt_deg"] is None, r, "tilt_deg should be null without --tilt")
        self.check(j["fov_axis"] == "vertical", r, "default fov_axis should be vertical")
        self.check(j["size"] == [200, 100], r, "size should be [200, 100]")
        self.assert_close(r, j["aspect"], 2.0, TOL, "aspect")
        self.assert_close(r, [j["fov_deg"], j["near"], j["far"]], [90, 1, 100], TOL, "fov, near, far")
        self.assert_close(r, j["up"], [0, 1, 0], TOL, "default up")
        self.check(j["degenerate_up"] is False, r, "degenerate_up should be false")
        for f in ["world_to_eye", "perspective", "image_to_screen"]:
            self.assert_matrix4(r, j[f], f)
        self.check(len(j["points"]) == 2, r, "expected two points")
        for p in j["points"]:
            for f in self.POINT_FIELDS:
                self.check(f in p, r, "point lacks %r" % f)
            self.check(len(p["clip"]) == 4 and len(p["eye"]) == 3 and len(p["ndc"]) == 3
                       and len(p["screen"]) == 3, r, "point vectors have the wrong lengths")
        self.assert_close(r, j["points"][1]["world"], [1, 2, 3], TOL, "second point's world")
        r = self.run_ok(*(pipeline_opts() + ["--point", "0,0,0", "--point", "0,0,-20"]))
        self.check(r.out.strip() != "", r, "the table output is empty")

    def test_point_behind_observer(self):
        r, j = self.run_json(*(pipeline_opts() + ["--point", "0,0,-20", "--point", "0,0,-10",
                                                  "--point", "3,-4,-10", "--point", "0,0,0", "--json"]))
        for p in j["points"][:3]:
            self.check(p["clip"][3] <= 0, r, "clip w of %r should be <= 0" % p["world"])
            self.check(p["ndc"] is None and p["screen"] is None, r,
                       "ndc and screen of %r (at or behind the observer) should be null" % p["world"])
            self.check(p["inside"] is False, r, "%r should not be inside" % p["world"])
        self.check(j["points"][3]["inside"] is True, r, "the COI should be inside")

    def test_point_with_equals(self):
        r, j = self.run_json(*(pipeline_opts() + ["--point=-1,0,2", "--point=-3,-2,-1", "--json"]))
        self.assert_close(r, j["points"][0]["world"], [-1, 0, 2], TOL, "--point=-1,0,2 world")
        self.assert_close(r, j["points"][1]["world"], [-3, -2, -1], TOL, "--point=-3,-2,-1 world")

    def test_horizontal_fov(self):
        # Horizontal fov 90: half-width at distance 1 is 1, half-height 1/aspect = 0.5.
        # Eye x = -world x here (u = (-1, 0, 0)); the point on the right edge of the near
        # plane has eye (1, 0, 1), world (-1, 0, -9).
        r, j = self.run_json(*(pipeline_opts(fov_axis="horizontal") + [
            "--point=-1,0,-9", "--point", "0,0.5,-9", "--json"]))
        self.check(j["fov_axis"] == "horizontal", r, "fov_axis should be horizontal")
        T = math.tan(math.radians(45))
        f, n, a = 100.0, 1.0, 2.0
        want = [[1, 0, 0, 0], [0, a, 0, 0], [0, 0, T * f / (f - n), -T * f * n / (f - n)], [0, 0, T, 0]]
        self.assert_close(r, j["perspective"], want, 1e-12, "horizontal perspective matrix")
        self.assert_close(r, j["points"][0]["ndc"], [1, 0, 0], 1e-12, "right edge of near plane, ndc")
        self.assert_close(r, j["points"][0]["screen"], [200, 50, 0], 1e-9, "right edge, screen")
        self.assert_close(r, j["points"][1]["ndc"], [0, 1, 0], 1e-12, "top edge of near plane, ndc")
        self.assert_close(r, j["points"][1]["screen"], [100, 0, 0], 1e-9, "top edge, screen")

    def test_degenerate_up(self):
        # Looking straight down with UP = y: the fallback is world z (conventions.md),
        # so the top of the image points toward world +z.
        r, j = self.run_json(*(pipeline_opts(eye="0,10,0", coi="0,0,0") + ["--point", "0,0,0", "--json"]))
        self.check(j["degenerate_up"] is True, r, "degenerate_up should be true")
        self.assert_close(r, j["w"], [0, -1, 0], TOL, "w")
        self.assert_close(r, j["v"], [0, 0, 1], TOL, "v (image top toward +z)")
        self.assert_close(r, j["u"], [-1, 0, 0], TOL, "u")
        self.assert_close(r, j["points"][0]["screen"], [100, 50, (10 - 1) * 100 / (99 * 10)], 1e-9,
                          "COI on screen")

    def test_up_hint_scale_does_not_matter(self):
        # u = w x UP, v = u x w, each normalised: only UP's direction matters.
        for up in ["0,1e-200,0", "0,1e200,0", "0,1e300,0", "1e-300,1e300,0", "0,5e-324,0",
                   "0,1.7e308,0"]:
            with self.subTest(up=up):
                r, j = self.run_json(*(pipeline_opts() + ["--up", up, "--point", "1,2,3", "--json"]))
                self.assert_close(r, j["u"], [-1, 0, 0], 1e-12, "u with --up " + up)
                self.assert_close(r, j["v"], [0, 1, 0], 1e-12, "v with --up " + up)
                self.assert_close(r, j["points"][0]["eye"], [-1, 2, 13], 1e-12, "eye of (1,2,3)")

    def test_tilt(self):
        r, j = self.run_json(*(pipeline_opts() + ["--tilt", "90", "--json"]))
        self.assert_close(r, j["tilt_deg"], 90, TOL, "tilt_deg")
        self.assert_close(r, j["up"], [0, 1, 0], TOL, "up with --tilt is world y")
        # u = (-1,0,0), v = (0,1,0): v' = cos v - sin u, u' = cos u + sin v.
        self.assert_close(r, j["v"], [1, 0, 0], 1e-12, "v after a 90 degree tilt")
        self.assert_close(r, j["u"], [0, 1, 0], 1e-12, "u after a 90 degree tilt")
        r, j = self.run_json(*(pipeline_opts() + ["--tilt=-30", "--json"]))
        self.assert_close(r, j["tilt_deg"], -30, TOL, "tilt_deg")


# ---------------------------------------------------------------------------
# 3. the chapter's worked numbers
# ---------------------------------------------------------------------------

class ChapterNumbers(CliTestCase):
    def sample(self, r, j, method, t):
        for s in j["samples"]:
            if s["method"] == method and s["t"] == t:
                return s
        self.fail_run(r, "no sample for method %s at t=%s" % (method, t))

    def test_fixed_vs_slerp_halfway(self):
        r, j = self.run_json("interp", "--from", "fixed:xyz:0,90,0", "--to", "fixed:xyz:90,45,90",
                             "--t", "0.5", "--json")
        fx = self.sample(r, j, "fixed", 0.5)
        self.assert_close(r, fx["fixed_deg"], [45, 67.5, 45], TOL_DEG, "fixed halfway fixed_deg")
        self.assert_close(r, fx["matrix"], fixed_matrix("xyz", 45, 67.5, 45), 1e-12, "fixed halfway matrix")
        sl = self.sample(r, j, "slerp", 0.5)
        # The chapter prints (90, 22.5, 90); the mathematics gives (90, 67.5, 90).
        self.assert_close(r, sl["fixed_deg"], [90, 67.5, 90], TOL_DEG, "slerp halfway fixed_deg")
        self.assert_close(r, sl["matrix"], fixed_matrix("xyz", 90, 67.5, 90), 1e-12, "slerp halfway matrix")
        q0 = quat_axis_angle([0, 1, 0], 90)
        q1 = quat_mul(quat_axis_angle([0, 0, 1], 90),
                      quat_mul(quat_axis_angle([0, 1, 0], 45), quat_axis_angle([1, 0, 0], 90)))
        self.assert_close(r, rotation_angle_deg(q0, q1), 45.0, 1e-12, "(self-check) angle between keys")
        self.assert_close(r, rotation_angle_deg(sl["quat"], q0), 22.5, TOL_DEG,
                          "slerp halfway's rotation from K0 (deg)")
        self.assert_close(r, rotation_angle_deg(sl["quat"], q1), 22.5, TOL_DEG,
                          "slerp halfway's rotation from K1 (deg)")
        self.assert_close(r, rotation_angle_deg(sl["quat"], j["from"]["quat"]), 22.5, TOL_DEG,
                          "slerp halfway's rotation from the reported K0 quat (deg)")
        self.assert_close(r, rotation_angle_deg(sl["quat"], j["to"]["quat"]), 22.5, TOL_DEG,
                          "slerp halfway's rotation from the reported K1 quat (deg)")
        # The fixed halfway is a different orientation from slerp's.
        self.check(fx["angle_from_slerp_deg"] > 1.0, r, "fixed and slerp halfways should differ")
        self.assert_close(r, fx["angle_from_slerp_deg"],
                          rotation_angle_deg(fx["quat"], sl["quat"]), 1e-9,
                          "fixed's angle_from_slerp_deg")

    def test_matrix_lerp_collapses(self):
        r, j = self.run_json("interp", "--from", "axis:0,1,0:90", "--to", "axis:0,1,0:-90",
                             "--method", "matrix", "--t", "0.5", "--json")
        self.check(len(j["samples"]) == 1, r, "expected one sample")
        s = j["samples"][0]
        self.assert_close(r, s["matrix"], [[0, 0, 0], [0, 1, 0], [0, 0, 0]], TOL, "matrix lerp halfway")
        self.assert_close(r, s["det"], 0.0, TOL, "det")
        self.check(s.get("nearest_rotation_unique") is False, r,
                   "nearest_rotation_unique should be false")
        q = s["quat"]
        self.assert_close(r, q, [1, 0, 0, 0], TOL, "quat (the identity)")
        self.assert_close(r, s["orthonormality_error"], math.sqrt(2), 1e-12,
                          "orthonormality_error ||M^T M - I||_F")

    def test_look_matrix(self):
        r, j = self.run_json("interp", "--from", "look:3,-4,5", "--to", "look:3,-4,5", "--t", "0",
                             "--json")
        m = j["from"]["matrix"]
        s34, s1700, s50 = math.sqrt(34), math.sqrt(1700), math.sqrt(50)
        self.assert_close(r, column(m, 0), [5 / s34, 0, -3 / s34], 1e-12, "look:3,-4,5 column u")
        self.assert_close(r, column(m, 1), [12 / s1700, 34 / s1700, 20 / s1700], 1e-12,
                          "look:3,-4,5 column v")
        self.assert_close(r, column(m, 2), [3 / s50, -4 / s50, 5 / s50], 1e-12, "look:3,-4,5 column w")
        self.check(j["from"]["representation"] not in ("", None), r, "representation should be named")
        # An explicit hint: nose along +x, up hint +z, so the up (+y) column is world +z.
        r, j = self.run_json("interp", "--from", "look:2,0,0:0,0,5", "--to", GOOD_KEY, "--t", "0",
                             "--json")
        self.assert_close(r, j["from"]["matrix"], [[0, 0, 1], [1, 0, 0], [0, 1, 0]], 1e-12,
                          "look:2,0,0:0,0,5 matrix (columns u = hint x d = +y, v = d x u = +z, w = +x)")

    def test_pipeline_worked(self):
        args = pipeline_opts() + ["--point", "0,0,-9", "--point", "0,0,90", "--point", "0,0,0",
                                  "--point", "2,1,-9", "--point", "-2,-1,-9", "--json"]
        r, j = self.run_json(*args)
        self.assert_close(r, j["u"], [-1, 0, 0], 1e-12, "u (eye x is world -x looking along +z)")
        self.assert_close(r, j["v"], [0, 1, 0], 1e-12, "v")
        self.assert_close(r, j["w"], [0, 0, 1], 1e-12, "w")
        we = j["world_to_eye"]
        self.assert_close(r, det3([row[:3] for row in we[:3]]), -1.0, 1e-12,
                          "determinant of world_to_eye's 3x3 part")
        self.assert_close(r, we, [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 10], [0, 0, 0, 1]], 1e-12,
                          "world_to_eye")
        T = math.tan(math.radians(45))
        f, n, a = 100.0, 1.0, 2.0
        self.assert_close(r, j["perspective"],
                          [[1 / a, 0, 0, 0], [0, 1, 0, 0], [0, 0, T * f / (f - n), -T * f * n / (f - n)],
                           [0, 0, T, 0]], 1e-12, "perspective (the chapter's form)")
        self.assert_close(r, j["image_to_screen"],
                          [[100, 0, 0, 100], [0, -50, 0, 50], [0, 0, 1, 0], [0, 0, 0, 1]], 1e-12,
                          "image_to_screen")
        near_pt, far_pt, coi, top_left, bottom_right = j["points"]
        self.assert_close(r, near_pt["screen"], [100, 50, 0], 1e-12, "view axis at near: screen, depth 0")
        self.assert_close(r, far_pt["screen"], [100, 50, 1], 1e-12, "view axis at far: screen, depth 1")
        self.assert_close(r, coi["screen"][:2], [100, 50], 1e-12, "COI on screen")
        self.assert_close(r, coi["screen"][2], (10 - 1) * 100 / (99 * 10), 1e-12, "COI depth")
        self.assert_close(r, coi["clip"][3], 10 * T, 1e-12, "COI clip w = z_e tan(phi)")
        self.assert_close(r, coi["eye"], [0, 0, 10], 1e-12, "COI in eye space")
        self.assert_close(r, top_left["eye"], [-2, 1, 1], 1e-12, "top-left near corner in eye space")
        self.assert_close(r, top_left["ndc"], [-1, 1, 0], 1e-12, "top-left near corner, ndc")
        self.assert_close(r, top_left["screen"], [0, 0, 0], 1e-9, "top-left near corner, screen")
        self.assert_close(r, bottom_right["screen"], [200, 100, 0], 1e-9, "bottom-right near corner, screen")
        for p in (near_pt, coi):
            self.check(p["inside"] is True, r, "%r should be inside" % p["world"])


# ---------------------------------------------------------------------------

def _take_attitude_arg():
    global ATTITUDE
    argv = sys.argv[:1]
    rest = sys.argv[1:]
    k = 0
    while k < len(rest):
        a = rest[k]
        if a == "--attitude":
            if k + 1 >= len(rest):
                sys.exit("test_cli.py: --attitude needs a path")
            ATTITUDE = rest[k + 1]
            k += 2
            continue
        if a.startswith("--attitude="):
            ATTITUDE = a.split("=", 1)[1]
        else:
            argv.append(a)
        k += 1
    if ATTITUDE is None:
        ATTITUDE = os.environ.get("ATTITUDE")
    if ATTITUDE is None:
        here = os.path.dirname(os.path.abspath(__file__))
        ATTITUDE = os.path.join(here, "..", "..", "build", "attitude")
    ATTITUDE = os.path.abspath(ATTITUDE)
    if not (os.path.isfile(ATTITUDE) and os.access(ATTITUDE, os.X_OK)):
        sys.exit("test_cli.py: no executable attitude at %s (give --attitude PATH)" % ATTITUDE)
    sys.argv = argv


if __name__ == "__main__":
    _take_attitude_arg()
    unittest.main()
