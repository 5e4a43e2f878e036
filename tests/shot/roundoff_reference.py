"""An independent re-run of the chapter's moon-orbit experiment (section 2.1.8,
Figures 2.11 to 2.13), for checking the numbers `attitude shot` reports for a
round-off scenario against something that is not the C++ code.

Float runs are emulated in Python's doubles, rounding every +, - and * to
float32: double has more than twice float's precision plus two bits, so that
rounding twice gives the correctly rounded float result (Figueroa, "When is
double rounding innocuous?"). cosf and sinf come from the C library, as the
C++ code's std::cos(float) does. The exact orbit is computed in Decimal to 40
digits.

It follows docs/scenarios.md and math/roundoff.hpp's definitions: the moon's
ring of `moon_points` points of radius 1 in its own xz plane, starting at
(10, 0, 0); delta = 2 pi / frames_per_orbit about z; drift is the largest
distance of a ring point from its exact place, coplanarity the largest distance
from the plane of the first three (in double), orthonormality ||M^T M - I||_F
of the matrix in use (in the run's precision).
"""
import ctypes
import ctypes.util
import decimal
import math
import struct

_libm = ctypes.CDLL(ctypes.util.find_library("m"))
for _name in ("cosf", "sinf"):
    getattr(_libm, _name).restype = ctypes.c_float
    getattr(_libm, _name).argtypes = [ctypes.c_float]


def _f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


class _Arith:
    def __init__(self, precision):
        self.single = precision == "float"
        self.r = _f32 if self.single else (lambda x: x)

    def cos(self, a):
        return _libm.cosf(a) if self.single else math.cos(a)

    def sin(self, a):
        return _libm.sinf(a) if self.single else math.sin(a)

    def dot(self, a, b):  # a.x * b.x + a.y * b.y + a.z * b.z, left to right
        r = self.r
        return r(r(r(a[0] * b[0]) + r(a[1] * b[1])) + r(a[2] * b[2]))

    def mat_vec(self, m, v):
        return [self.dot(m[i], v) for i in range(3)]

    def mat_mat(self, a, b):
        cols = [[b[0][j], b[1][j], b[2][j]] for j in range(3)]
        return [[self.dot(a[i], cols[j]) for j in range(3)] for i in range(3)]

    def add(self, a, b):
        return [self.r(a[i] + b[i]) for i in range(3)]

    def rotation_z(self, angle):
        c, s = self.cos(angle), self.sin(angle)
        return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]

    def orthonormality(self, m):
        r = self.r
        t = [[m[j][i] for j in range(3)] for i in range(3)]
        p = self.mat_mat(t, m)
        total = 0.0
        for i in range(3):
            for j in range(3):
                d = r(p[i][j] + (-1.0 if i == j else 0.0))
                total = r(total + r(d * d))
        return r(math.sqrt(total))


decimal.getcontext().prec = 40
_PI = decimal.Decimal("3.141592653589793238462643383279502884197169399")


def _dcos(x):
    x = x % (2 * _PI)
    total, term, i = decimal.Decimal(1), decimal.Decimal(1), 0
    while True:
        i += 2
        term = -term * x * x / (i * (i - 1))
        if abs(term) < decimal.Decimal("1e-45"):
            return total + term
        total += term


def _dsin(x):
    return _dcos(x - _PI / 2)


def _coplanarity(points):
    # math/roundoff.hpp's detail::coplanarity, in double, the same steps.
    a = points[0]
    sub = lambda p, q: [p[0] - q[0], p[1] - q[1], p[2] - q[2]]
    u, v = sub(points[1], a), sub(points[2], a)
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    inv = 1.0 / math.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
    n = [inv * n[0], inv * n[1], inv * n[2]]
    worst = 0.0
    for q in points:
        d = sub(q, a)
        worst = max(worst, abs(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]))
    return worst


def run(approach, precision, frames, frames_per_orbit, moon_points=16, orbit_radius=10.0, orthonormalize=False):
    """(drift, coplanarity, orthonormality or None) after `frames` frames."""
    if orthonormalize:
        raise NotImplementedError("the reference does not orthonormalise")
    ar = _Arith(precision)
    r = ar.r
    obj = []
    for k in range(moon_points):
        a = 2.0 * math.pi * k / moon_points
        obj.append([r(math.cos(a)), 0.0, r(math.sin(a))])
    offset = [r(orbit_radius), 0.0, 0.0]
    delta = r(2.0 * math.pi / frames_per_orbit)
    step = ar.rotation_z(delta)
    world = [ar.add(p, offset) for p in obj]
    rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    translation = offset
    angle = 0.0
    for _ in range(frames):
        if approach == "transform-points":
            world = [ar.mat_vec(step, p) for p in world]
        elif approach == "update-matrix":
            rotation = ar.mat_mat(step, rotation)
            translation = ar.mat_vec(step, translation)
        else:
            angle = r(angle + delta)
            rotation = ar.rotation_z(angle)
            translation = ar.mat_vec(rotation, offset)
    if approach != "transform-points":
        world = [ar.add(ar.mat_vec(rotation, p), translation) for p in obj]

    D = decimal.Decimal
    exact_angle = 2 * _PI * (frames % frames_per_orbit) / frames_per_orbit
    c, s = _dcos(exact_angle), _dsin(exact_angle)
    drift = D(0)
    for k in range(moon_points):
        a = 2 * _PI * k / moon_points
        ox, oz = _dcos(a) + D(orbit_radius), _dsin(a)
        e = (c * ox, s * ox, oz)
        d2 = sum((D(world[k][i]) - e[i]) ** 2 for i in range(3))
        drift = max(drift, d2.sqrt())
    ortho = None if approach == "transform-points" else ar.orthonormality(rotation)
    return float(drift), _coplanarity(world), ortho
