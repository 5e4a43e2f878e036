"""Independent reference for keyframe sequences (SPEC section 9), beside spec_reference.py.

Pure Python 3 standard library.  Written from SPEC.md section 9, the glTF 2.0
specification's Appendix C (its samplers) and docs/cli.md (the JSON shape); not from
the C++ sources.  It reuses spec_reference.py for the keys and the two-key methods.

It takes different routes from the C++ code on purpose:
  - angular velocity and acceleration of every curve come from 7-point central
    differences of the rotation matrix R(tau) in the world frame (w = vee(R' R^T),
    alpha = vee(skew(R'' R^T))), with the segment's formula extended past its ends;
  - the rotation spline is solved for its cubic coefficients directly, by Newton's
    method on the continuity of the world-frame rate and acceleration measured with
    those differences, without the J_r algebra the C++ code uses.

Map of this file
  1. quaternion helpers (Double, Bisect, log, exp)
  2. curves: each returns R(segment, u) as a rotation matrix and the reported quaternion
  3. derivatives by differences
  4. the rotation spline's solve
  5. `sequence_json`, the object `attitude interp --key ... --json` prints
"""

import math

import spec_reference as R

CURVES = ["bezier-slerp", "squad", "rotation-spline", "fixed-catmull-rom", "gltf-step",
          "gltf-linear"]
SMOOTH = ["bezier-slerp", "squad", "rotation-spline", "fixed-catmull-rom"]
ANALYTIC = ("slerp", "gltf-linear", "gltf-step", "rotation-spline")


# ---------------------------------------------------------------------------
# 1. Quaternion helpers
# ---------------------------------------------------------------------------

def qadd(a, b):
    return [x + y for x, y in zip(a, b)]


def qscale(s, a):
    return [s * x for x in a]


def qdot(a, b):
    return sum(x * y for x, y in zip(a, b))


def qdouble(p, q):
    """Double(p, q) = 2 (p . q) q - p."""
    return [2.0 * qdot(p, q) * b - a for a, b in zip(p, q)]


def qbisect(p, q, fallback):
    s = qadd(p, q)
    n = math.sqrt(qdot(s, s))
    return list(fallback) if n < 1e-12 else qscale(1.0 / n, s)


def qlog(q):
    """Half the rotation angle times the axis, as a 3-vector."""
    v = q[1:]
    s = R.norm(v)
    if s == 0.0:
        return [0.0, 0.0, 0.0]
    return R.vscale(math.atan2(s, q[0]) / s, v)


def qexp(v):
    a = R.norm(v)
    if a == 0.0:
        return [1.0, 0.0, 0.0, 0.0]
    k = math.sin(a) / a
    return [math.cos(a), k * v[0], k * v[1], k * v[2]]


def slerp_given(q0, q1, t):
    """Slerp along the arc the signs give (no path choice), per Shoemake."""
    d = max(-1.0, min(1.0, qdot(q0, q1)))
    omega = 2.0 * math.atan2(R.norm([b - a for a, b in zip(q0, q1)]),
                             R.norm([b + a for a, b in zip(q0, q1)]))
    so = math.sin(omega)
    if so < 1e-9:
        if d > 0:
            q = [(1 - t) * a + t * b for a, b in zip(q0, q1)]
            return qscale(1.0 / math.sqrt(qdot(q, q)), q)
        p = R.quat_mul(q0, [0.0, 1.0, 0.0, 0.0])
        c, s = math.cos(math.pi * t), math.sin(math.pi * t)
        return [c * a + s * b for a, b in zip(q0, p)]
    w0, w1 = math.sin((1.0 - t) * omega) / so, math.sin(t * omega) / so
    return [w0 * a + w1 * b for a, b in zip(q0, q1)]


def gltf_slerp(a, b, t):
    """glTF 2.0 Appendix C: the shorter arc (|dot| and the sign of dot)."""
    d = qdot(a, b)
    s = 1.0 if d >= 0 else -1.0
    ang = math.acos(min(1.0, abs(d)))
    if ang < 1e-9:
        q = [(1 - t) * x + t * s * y for x, y in zip(a, b)]
        return qscale(1.0 / math.sqrt(qdot(q, q)), q)
    return [math.sin(ang * (1 - t)) / math.sin(ang) * x + s * math.sin(ang * t) / math.sin(ang) * y
            for x, y in zip(a, b)]


def rotvec_to_matrix(v):
    return R.exp_to_matrix(v)


# ---------------------------------------------------------------------------
# 2. The sequence and its curves
# ---------------------------------------------------------------------------

class Sequence:
    def __init__(self, keys, order="xyz", long_way=False):
        """keys: [(time, spec)] with strictly increasing times."""
        self.times = [float(t) for t, _ in keys]
        self.keys = [R.parse_spec(s) for _, s in keys]
        self.order = order
        self.long_way = long_way
        self.n = len(keys)
        # Signs: q_{i+1} . q_i >= 0 (or <= 0 the long way).
        self.q = []
        for k in self.keys:
            q = R.key_quat(k)
            if self.q:
                d = qdot(self.q[-1], q)
                if (not long_way and d < 0) or (long_way and d > 0):
                    q = qscale(-1.0, q)
            self.q.append(q)
        self._bezier()
        self._squad()
        self._fixed()
        self.spline = None

    def h(self, i):
        return self.times[i + 1] - self.times[i]

    def segment_at(self, tau):
        for i in range(self.n - 1):
            if tau < self.times[i + 1]:
                return i
        return self.n - 2

    # -- control points ------------------------------------------------------
    def _bezier(self):
        q, n = self.q, self.n
        self.a = [None] * n
        self.b = [None] * n
        for i in range(1, n - 1):
            ap = qbisect(qdouble(q[i - 1], q[i]), q[i + 1], q[i])
            self.a[i] = slerp_given(q[i], ap, 1.0 / 3.0)
            self.b[i] = qdouble(self.a[i], q[i])
        self.a[0] = slerp_given(q[0], q[1], 1.0 / 3.0)
        self.b[n - 1] = slerp_given(q[n - 1], q[n - 2], 1.0 / 3.0)

    def _squad(self):
        q, n = self.q, self.n
        self.s = [list(x) for x in q]
        for i in range(1, n - 1):
            inv = R.quat_conj(q[i])
            la = qlog(R.quat_mul(inv, q[i + 1]))
            lb = qlog(R.quat_mul(inv, q[i - 1]))
            self.s[i] = R.quat_mul(q[i], qexp([-(x + y) / 4.0 for x, y in zip(la, lb)]))

    def _fixed(self):
        self.ang = []
        for k in self.keys:
            a = [math.radians(x) for x in R.key_fixed(k, self.order)]
            if self.ang:
                prev = self.ang[-1]
                a = [x + 2 * math.pi * round((p - x) / (2 * math.pi)) for x, p in zip(a, prev)]
            self.ang.append(a)
        n = self.n
        self.m = []
        for i in range(n):
            lo, hi = max(0, i - 1), min(n - 1, i + 1)
            self.m.append([(self.ang[hi][c] - self.ang[lo][c]) / (self.times[hi] - self.times[lo])
                           for c in range(3)])

    # -- values ---------------------------------------------------------------
    def value(self, method, i, u):
        """(raw matrix, reported quaternion, rotation matrix, extra) on segment i at u,
        the formula extended past [0, 1]."""
        q = self.q
        if method in R.METHODS_ALL:
            r = R.interpolate(method, self.keys[i], self.keys[i + 1], u, self.order, self.long_way)
            return r["matrix"], r["quat"], r["rotation"], r
        if method == "bezier-slerp":
            p01 = slerp_given(q[i], self.a[i], u)
            p12 = slerp_given(self.a[i], self.b[i + 1], u)
            p23 = slerp_given(self.b[i + 1], q[i + 1], u)
            out = slerp_given(slerp_given(p01, p12, u), slerp_given(p12, p23, u), u)
        elif method == "squad":
            out = slerp_given(slerp_given(q[i], q[i + 1], u), slerp_given(self.s[i], self.s[i + 1], u),
                              2.0 * u * (1.0 - u))
        elif method == "rotation-spline":
            m = self.spline_matrix(i, u)
            return m, self.spline_quat(i, u), m, None
        elif method == "fixed-catmull-rom":
            hh = self.h(i)
            u2, u3 = u * u, u * u * u
            h00, h10, h01, h11 = 2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u, -2 * u3 + 3 * u2, u3 - u2
            a = [h00 * self.ang[i][c] + h10 * hh * self.m[i][c] + h01 * self.ang[i + 1][c]
                 + h11 * hh * self.m[i + 1][c] for c in range(3)]
            m = R.fixed_to_matrix(self.order, [math.degrees(x) for x in a])
            return m, R.quat_from_matrix(m), m, None
        elif method == "gltf-step":
            k = i + 1 if (u >= 1.0 and i == self.n - 2) else i
            out = R.key_quat(self.keys[k])
        elif method == "gltf-linear":
            out = gltf_slerp(R.key_quat(self.keys[i]), R.key_quat(self.keys[i + 1]), u)
        else:
            raise ValueError("unknown method %r" % method)
        m = R.quat_to_matrix(out)
        return m, out, m, None

    # -- rotation spline -----------------------------------------------------
    def spline_vector(self, i, u, coeffs=None):
        c = coeffs if coeffs is not None else self.spline
        b, cc = c[i]
        hh = self.h(i)
        s = u * hh
        theta = self.theta[i]
        a = [(theta[k] - cc[k] * hh - b[k] * hh * hh) / hh ** 3 for k in range(3)]
        return [cc[k] * s + b[k] * s * s + a[k] * s ** 3 for k in range(3)]

    def spline_quat(self, i, u):
        """q_i exp(theta / 2): the quaternion of the curve, its sign continuing q_i's."""
        return R.quat_mul(self.q[i], qexp(R.vscale(0.5, self.spline_vector(i, u))))

    def spline_matrix(self, i, u, coeffs=None):
        """R_i exp([theta(s)]x), theta(s) = c s + b s^2 + a s^3 with theta(h) = Theta fixing a."""
        return R.matmul(R.quat_to_matrix(self.q[i]), rotvec_to_matrix(self.spline_vector(i, u, coeffs)))


# ---------------------------------------------------------------------------
# 3. Derivatives by differences (7-point stencils, steps 5e-3 and 7e-3 in u)
# ---------------------------------------------------------------------------

D1 = [(-3, -1.0), (-2, 9.0), (-1, -45.0), (1, 45.0), (2, -9.0), (3, 1.0)]          # / 60h
D2 = [(-3, 2.0), (-2, -27.0), (-1, 270.0), (0, -490.0), (1, 270.0), (2, -27.0), (3, 2.0)]  # / 180h^2
STEP = 5e-3        # velocity; the acceleration's is 1.4 times this


def vee(a):
    """The vector of the antisymmetric part of a 3x3 matrix."""
    return [0.5 * (a[2][1] - a[1][2]), 0.5 * (a[0][2] - a[2][0]), 0.5 * (a[1][0] - a[0][1])]


def derivatives(rot_at, u, duration):
    """World angular velocity and acceleration of R(u) = rot_at(u), u in segment units."""
    r = rot_at(u)
    # The step shrinks with the speed (radians per unit u), so that the neglected
    # terms, which grow as the speed's 7th and 8th powers, stay below 1e-11.
    e = 1e-6
    rp, rm = rot_at(u + e), rot_at(u - e)
    speed = R.norm(vee(R.matmul([[(a - b) / (2 * e) for a, b in zip(x, y)] for x, y in zip(rp, rm)],
                                R.transpose(r))))
    step = STEP / max(1.0, speed)
    zero = [[0.0] * 3 for _ in range(3)]
    d1 = [row[:] for row in zero]
    d2 = [row[:] for row in zero]
    for k, w in D1:
        m = rot_at(u + k * step)
        for a in range(3):
            for b in range(3):
                d1[a][b] += w * m[a][b]
    for k, w in D2:
        m = r if k == 0 else rot_at(u + k * 1.4 * step)
        for a in range(3):
            for b in range(3):
                d2[a][b] += w * m[a][b]
    d1 = [[x / (60.0 * step * duration) for x in row] for row in d1]
    d2 = [[x / (180.0 * (1.4 * step) ** 2 * duration * duration) for x in row] for row in d2]
    rt = R.transpose(r)
    return vee(R.matmul(d1, rt)), vee(R.matmul(d2, rt))


# ---------------------------------------------------------------------------
# 4. The rotation spline, solved for its coefficients
# ---------------------------------------------------------------------------
# Segment i: R_i exp([theta_i(s)]x), theta_i(s) = c_i s + b_i s^2 + a_i s^3, theta_i(0) = 0,
# theta_i(h_i) = Theta_i = log(R_i^-1 R_{i+1}).  Unknowns (b_i, c_i) per segment.  Equations:
# the world rate at the first key is R_0 Theta_0 / h_0, at the last key R_{n-1} Theta_{n-2} /
# h_{n-2} (SPEC: the end segments' rotation vectors over their durations); at each interior
# key the world rate and the world acceleration of the two segments agree.

def solve_linear(a, b):
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c and m[r][c] != 0.0:
                f = m[r][c] / m[c][c]
                for k in range(c, n + 1):
                    m[r][k] -= f * m[c][k]
    return [m[i][n] / m[i][i] for i in range(n)]


def prepare_spline(seq):
    n = seq.n
    # log(R_i^-1 R_{i+1}) of rotation matrices: the principal one, angle <= pi, even the
    # long way (a matrix has no long way).
    seq.theta = [R.exp_from_matrix(R.matmul(R.transpose(R.quat_to_matrix(seq.q[i])),
                                            R.quat_to_matrix(seq.q[i + 1])))
                 for i in range(n - 1)]
    # start from slerp: c_i = Theta_i / h_i, b_i = 0
    x = []
    for i in range(n - 1):
        x += [0.0, 0.0, 0.0] + [t / seq.h(i) for t in seq.theta[i]]

    def unpack(x):
        return [(x[6 * i:6 * i + 3], x[6 * i + 3:6 * i + 6]) for i in range(n - 1)]

    def residual(x):
        c = unpack(x)
        out = []
        rq0 = R.quat_to_matrix(seq.q[0])
        w0, _ = derivatives(lambda u: seq.spline_matrix(0, u, c), 0.0, seq.h(0))
        out += [a - b for a, b in zip(w0, R.matvec(rq0, R.vscale(1.0 / seq.h(0), seq.theta[0])))]
        last = n - 2
        rql = R.quat_to_matrix(seq.q[n - 1])
        wl, _ = derivatives(lambda u: seq.spline_matrix(last, u, c), 1.0, seq.h(last))
        out += [a - b for a, b in zip(wl, R.matvec(rql, R.vscale(1.0 / seq.h(last), seq.theta[last])))]
        for k in range(1, n - 1):
            wl_, al_ = derivatives(lambda u: seq.spline_matrix(k - 1, u, c), 1.0, seq.h(k - 1))
            wr_, ar_ = derivatives(lambda u: seq.spline_matrix(k, u, c), 0.0, seq.h(k))
            out += [a - b for a, b in zip(wl_, wr_)] + [a - b for a, b in zip(al_, ar_)]
        return out

    for _ in range(30):
        r = residual(x)
        if max(abs(v) for v in r) < 1e-12:
            break
        jac = [[0.0] * len(x) for _ in r]
        for j in range(len(x)):
            e = 1e-6 * max(1.0, abs(x[j]))
            xp = list(x)
            xp[j] += e
            rp = residual(xp)
            for i in range(len(r)):
                jac[i][j] = (rp[i] - r[i]) / e
        step = solve_linear(jac, [-v for v in r])
        x = [a + b for a, b in zip(x, step)]
    seq.spline = unpack(x)


# ---------------------------------------------------------------------------
# 5. The JSON of `attitude interp --key ... --json`
# ---------------------------------------------------------------------------

def expand_methods(methods):
    if methods is None:
        return list(R.METHODS_DEFAULT) + SMOOTH
    out = []
    for m in methods:
        for part in m.split(","):
            if part == "all":
                out.extend(R.METHODS_ALL + CURVES)
            elif part == "curves":
                out.extend(SMOOTH)
            else:
                out.append(part)
    return out


def sample(seq, method, tau):
    i = seq.segment_at(tau)
    u = 1.0 if tau == seq.times[-1] else (tau - seq.times[i]) / seq.h(i)
    raw, quat, rot, extra = seq.value(method, i, u)
    if method == "gltf-step":
        w, a = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    else:
        w, a = derivatives(lambda x: seq.value(method, i, x)[2], u, seq.h(i))
    return i, u, raw, quat, rot, extra, w, a


def sequence_json(keys, methods=None, times=None, order="xyz", long_way=False):
    R.check_order(order)
    seq = Sequence(keys, order, long_way)
    methods = expand_methods(methods)
    if "rotation-spline" in methods:
        prepare_spline(seq)
    if times is None:
        times = []
        for i, t in enumerate(seq.times):
            times.append(t)
            if i + 1 < seq.n:
                times.append(0.5 * (t + seq.times[i + 1]))
    out_keys = []
    for (t, spec), k in zip(keys, seq.keys):
        kj = R.key_json(k)
        out_keys.append({"time": float(t), "spec": kj["spec"], "representation": kj["representation"],
                         "matrix": kj["matrix"], "quat": kj["quat"]})
    samples = []
    for method in methods:
        for tau in times:
            i, u, raw, quat, rot, extra, w, a = sample(seq, method, tau)
            ref = seq.value("slerp", i, u)[1]
            s = {"method": method, "time": float(tau), "segment": i, "u": u,
                 "matrix": [list(r) for r in raw], "det": R.det3(raw),
                 "orthonormality_error": R.orthonormality_error(raw), "quat": list(quat)}
            if method == "matrix":
                s["nearest_rotation_unique"] = extra["nearest_rotation_unique"]
            s["angle_from_slerp_deg"] = math.degrees(R.angle_from_slerp(quat, ref))
            canon = R.quat_canonical_sign(R.quat_normalized(quat))
            axis, th = R.axis_angle_from_quat(canon)
            s["fixed_deg"] = R.matrix_to_fixed(order, rot, watch=False)
            s["axis"] = axis
            s["angle_deg"] = math.degrees(th)
            s["exp"] = R.vscale(th, axis)
            s["angular_velocity"] = w
            s["angular_acceleration"] = a
            s["derivative"] = "analytic" if method in ANALYTIC else "central-difference"
            samples.append(s)
    return {"keys": out_keys, "order": order, "long_way": bool(long_way), "samples": samples}
