"""Independent reference for attitude's orientation and display-pipeline mathematics.

Pure Python 3 standard library (no numpy).  Written only from SPEC.md (sections 1-6),
docs/conventions.md (the contract for every stated choice) and docs/cli.md (the JSON
schemas); not from the C++ sources.  Equation numbers are the chapter's.

Map of this file
  1. watch list      near-threshold events that make a comparison meaningless
  2. vectors, 3x3 matrices, 4x4 matrices
  3. Rx, Ry, Rz (Eqs 2.13-2.15); fixed and Euler angles (Eq 2.23)
  4. angles from a matrix (atan2 only, gimbal rule)
  5. quaternions: product (2.24), inverse (2.27), from axis-angle (2.29),
     rotation and concatenation (2.31, 2.32), Shepperd with the canonical sign
  6. axis-angle and exponential map
  7. nearest rotation (Horn / Bar-Itzhack 4x4 + Jacobi)
  8. orientation specs (fixed:, euler:, axis:, quat:, exp:, matrix:, look:)
  9. the eight interpolation methods and `interp_json`
 10. the display pipeline (Eqs 2.1, 2.2) and `pipeline_json`

Conventions: points are column vectors, P' = M P; matrices are lists of rows; angles
are radians inside, degrees at the interface (`*_deg`); quaternions are (w, x, y, z).
"""

import math

# ---------------------------------------------------------------------------
# 1. Watch list
# ---------------------------------------------------------------------------
# Some answers are legitimately discontinuous (a documented threshold or tie) or
# ill-conditioned next to one.  When a computation lands in such a band it records a
# reason here; compare_cli.py clears the list before each case and skips the case when
# it is not empty.  Exact hits (e.g. exactly at gimbal lock, exactly antiparallel) are
# NOT recorded: there the documented rule decides and both sides must agree.

SENSITIVE = []


def note_sensitive(reason):
    if reason not in SENSITIVE:
        SENSITIVE.append(reason)


def _in_band(x, lo, hi):
    return lo < x < hi


# ---------------------------------------------------------------------------
# 2. Small linear algebra
# ---------------------------------------------------------------------------

def vadd(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def vsub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def vscale(s, a):
    return [s * a[0], s * a[1], s * a[2]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def normalized(a):
    n = norm(a)
    if n == 0.0:
        raise ValueError("cannot normalise a zero vector")
    return [x / n for x in a]


def identity3():
    return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def matmul(a, b):
    n, m, p = len(a), len(b), len(b[0])
    return [[sum(a[i][k] * b[k][j] for k in range(m)) for j in range(p)] for i in range(n)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(len(v))) for i in range(len(a))]


def transpose(a):
    return [list(r) for r in zip(*a)]


def columns(m):
    return [[m[0][j], m[1][j], m[2][j]] for j in range(3)]


def from_columns(c0, c1, c2):
    return [[c0[i], c1[i], c2[i]] for i in range(3)]


def det3(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def orthonormality_error(m):
    """||M^T M - I||_F (conventions.md, reported quantities)."""
    mtm = matmul(transpose(m), m)
    return math.sqrt(sum((mtm[i][j] - (1.0 if i == j else 0.0)) ** 2
                         for i in range(3) for j in range(3)))


def lerp(a, b, t):
    return (1.0 - t) * a + t * b


def mat_lerp(m0, m1, t):
    """Element-wise (1 - t) M0 + t M1 (method `matrix`)."""
    return [[lerp(m0[i][j], m1[i][j], t) for j in range(3)] for i in range(3)]


# ---------------------------------------------------------------------------
# 3. Rotations, fixed angles and Euler angles
# ---------------------------------------------------------------------------

def Rx(theta):
    """Eq 2.13: rotation about x by theta radians, counter-clockwise from +x."""
    c, s = math.cos(theta), math.sin(theta)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def Ry(theta):
    """Eq 2.14."""
    c, s = math.cos(theta), math.sin(theta)
    return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]


def Rz(theta):
    """Eq 2.15."""
    c, s = math.cos(theta), math.sin(theta)
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


AXIS_INDEX = {"x": 0, "y": 1, "z": 2}
AXIS_ROTATION = {"x": Rx, "y": Ry, "z": Rz}
ORDERS = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
          "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]
METHODS_DEFAULT = ["matrix", "fixed", "axis-angle", "slerp", "expmap"]
METHODS_ALL = METHODS_DEFAULT + ["matrix-ortho", "euler", "nlerp"]


def check_order(order):
    if order not in ORDERS:
        raise ValueError("bad order %r" % (order,))


def fixed_to_matrix(order, angles_deg):
    """Fixed angles: first ORDER[0] by a, then ORDER[1] by b, then ORDER[2] by c about
    the global axes.  Fixed xyz (a, b, c) = Rz(c) Ry(b) Rx(a)."""
    check_order(order)
    m = identity3()
    for axis, ang in zip(order, angles_deg):
        m = matmul(AXIS_ROTATION[axis](math.radians(ang)), m)   # premultiply: global axis
    return m


def euler_to_matrix(order, angles_deg):
    """Euler angles about the rotating local axes: Euler xyz (a, b, c) = Rx(a) Ry(b) Rz(c),
    i.e. fixed zyx (c, b, a) (Eq 2.23)."""
    check_order(order)
    m = identity3()
    for axis, ang in zip(order, angles_deg):
        m = matmul(m, AXIS_ROTATION[axis](math.radians(ang)))   # postmultiply: local axis
    return m


def euler_as_fixed(order, angles):
    """Eq 2.23: Euler ORDER (a, b, c) is fixed reversed(ORDER) (c, b, a)."""
    return order[::-1], [angles[2], angles[1], angles[0]]


# ---------------------------------------------------------------------------
# 4. Angles from a matrix (conventions.md "Angles from matrix")
# ---------------------------------------------------------------------------

GIMBAL_EPS = 1e-10


def _parity(i, j, k):
    """+1 for a cyclic (even) permutation of (0, 1, 2), -1 for an odd one."""
    return 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0


def _wrap_deg(d):
    """Map -180 (atan2 of -0.0) into the principal range (-180, 180]."""
    return 180.0 if d == -180.0 else d


def _atan2_deg(y, x, what, watch):
    """atan2 in degrees for a or c, mapped into (-180, 180].  Next to +-180 the answer
    jumps; that is a real tie unless y is exactly zero (then the angle is exactly 180)."""
    d = _wrap_deg(math.degrees(math.atan2(y, x)))
    if watch and y != 0.0 and 180.0 - abs(d) < 1e-7:
        note_sensitive("angle at the +-180 wrap (%s)" % what)
    return d


def matrix_to_fixed(order, m, watch=True):
    """Canonical fixed angles (degrees) of rotation matrix m in ORDER = i, j, k, so that
    m = R_k(c) R_j(b) R_i(a).  atan2 only.  Three-axis orders: a, c in (-180, 180],
    b in [-90, 90]; repeated-axis orders: b in [0, 180].  Gimbal lock (cos b, or sin b
    for repeated orders, below 1e-10): the whole rotation goes into a, c = 0.

    With s the parity of (i, j, k), three-axis orders read
      b = atan2(-s m[k][i], hypot(m[i][i], m[j][i])), a = atan2(s m[k][j], m[k][k]),
      c = atan2(s m[j][i], m[i][i]);
    repeated-axis orders (i, j, i) with k the remaining axis read
      b = atan2(hypot(m[i][j], m[i][k]), m[i][i]), a = atan2(m[i][j], s m[i][k]),
      c = atan2(m[j][i], -s m[k][i]);
    at gimbal lock m = R_j(b) R_i(a), so a = atan2(-s m[j][k], m[j][j]).
    watch=False for readouts, which compare_cli.py compares modulo 360 at the wrap."""
    check_order(order)
    what = "order " + order
    i, j = AXIS_INDEX[order[0]], AXIS_INDEX[order[1]]
    if order[0] != order[2]:
        k = AXIS_INDEX[order[2]]
        s = _parity(i, j, k)
        lock = math.hypot(m[i][i], m[j][i])             # |cos b|
        b = math.degrees(math.atan2(-s * m[k][i], lock))
    else:
        k = 3 - i - j
        s = _parity(i, j, k)
        lock = math.hypot(m[i][j], m[i][k])             # |sin b|
        b = math.degrees(math.atan2(lock, m[i][i]))
    # Next to gimbal lock a and c are ill-conditioned (error ~ eps / cos b), and at the
    # 1e-10 threshold the rule switches: comparisons there are meaningless.
    if _in_band(lock, 1e-12, 1e-5):
        note_sensitive("near gimbal lock (%s, measure %.3g)" % (what, lock))
    if lock < GIMBAL_EPS:
        return [_atan2_deg(-s * m[j][k], m[j][j], what, watch), b, 0.0]
    if order[0] != order[2]:
        return [_atan2_deg(s * m[k][j], m[k][k], what, watch), b,
                _atan2_deg(s * m[j][i], m[i][i], what, watch)]
    return [_atan2_deg(m[i][j], s * m[i][k], what, watch), b,
            _atan2_deg(m[j][i], -s * m[k][i], what, watch)]


def matrix_to_euler(order, m):
    """Canonical Euler angles: the fixed angles of the reversed order, with a and c
    swapped (Eq 2.23)."""
    f = matrix_to_fixed(order[::-1], m)
    return [f[2], f[1], f[0]]


# ---------------------------------------------------------------------------
# 5. Quaternions [s, (x, y, z)] stored as [w, x, y, z]
# ---------------------------------------------------------------------------

def quat_mul(q1, q2):
    """Eq 2.24: [s1, v1][s2, v2] = [s1 s2 - v1.v2, s1 v2 + s2 v1 + v1 x v2]."""
    s1, v1 = q1[0], q1[1:]
    s2, v2 = q2[0], q2[1:]
    v = vadd(vadd(vscale(s1, v2), vscale(s2, v1)), cross(v1, v2))
    return [s1 * s2 - dot(v1, v2)] + v


def quat_conj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def quat_norm(q):
    return norm(q)


def quat_normalized(q):
    """Eq 2.28."""
    n = norm(q)
    if n == 0.0:
        raise ValueError("zero quaternion")
    return [x / n for x in q]


def quat_inverse(q):
    """Eq 2.27: [s, -v] / ||q||^2."""
    n2 = dot(q, q)
    return [q[0] / n2, -q[1] / n2, -q[2] / n2, -q[3] / n2]


def quat_rotate(q, v):
    """Eq 2.31: Rot_q(v) = q [0, v] q^-1."""
    r = quat_mul(quat_mul(q, [0.0] + list(v)), quat_inverse(q))
    return r[1:]


def quat_concat(p, q):
    """Eq 2.32: rotating by p and then by q is rotating by q p."""
    return quat_mul(q, p)


def quat_from_axis_angle(axis, theta):
    """Eq 2.29: [cos(theta/2), sin(theta/2) A] for the unit axis A."""
    a = normalized(axis)
    s = math.sin(theta / 2.0)
    return [math.cos(theta / 2.0), s * a[0], s * a[1], s * a[2]]


def quat_to_matrix(q):
    """Rotation matrix of a (normalised) quaternion; same as applying Eq 2.31 to the
    basis vectors."""
    w, x, y, z = quat_normalized(q)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def quat_canonical_sign(q, watch=False):
    """w >= 0; when w == 0 the first non-zero of x, y, z is made positive.
    watch: the sign matters to the caller (a slerp key, an axis-angle or exp-map key),
    so record a near-tie (0 < |w| < 1e-7, a rotation of nearly 180 degrees)."""
    if watch and 0.0 < abs(q[0]) < 1e-7:
        note_sensitive("canonical key quaternion with w near 0 (theta near 180)")
    if q[0] < 0.0:
        return [-x for x in q]
    if q[0] == 0.0:
        for c in q[1:]:
            if c != 0.0:
                return list(q) if c > 0.0 else [-x for x in q]
    return list(q)


def quat_from_matrix(m, watch=False):
    """Shepperd's largest-component method, canonical sign (conventions.md).
    The largest of trace, m00, m11, m22 wins; ties go to the first in that list."""
    tr = m[0][0] + m[1][1] + m[2][2]
    cands = [tr, m[0][0], m[1][1], m[2][2]]
    best = 0
    for idx in range(1, 4):
        if cands[idx] > cands[best]:
            best = idx
    if best == 0:
        w = math.sqrt(max(0.0, 1.0 + tr)) / 2.0
        f = 1.0 / (4.0 * w)
        q = [w, (m[2][1] - m[1][2]) * f, (m[0][2] - m[2][0]) * f, (m[1][0] - m[0][1]) * f]
    elif best == 1:
        x = math.sqrt(max(0.0, 1.0 + m[0][0] - m[1][1] - m[2][2])) / 2.0
        f = 1.0 / (4.0 * x)
        q = [(m[2][1] - m[1][2]) * f, x, (m[0][1] + m[1][0]) * f, (m[0][2] + m[2][0]) * f]
    elif best == 2:
        y = math.sqrt(max(0.0, 1.0 - m[0][0] + m[1][1] - m[2][2])) / 2.0
        f = 1.0 / (4.0 * y)
        q = [(m[0][2] - m[2][0]) * f, (m[0][1] + m[1][0]) * f, y, (m[1][2] + m[2][1]) * f]
    else:
        z = math.sqrt(max(0.0, 1.0 - m[0][0] - m[1][1] + m[2][2])) / 2.0
        f = 1.0 / (4.0 * z)
        q = [(m[1][0] - m[0][1]) * f, (m[0][2] + m[2][0]) * f, (m[1][2] + m[2][1]) * f, z]
    return quat_canonical_sign(quat_normalized(q), watch)


def quat_angle_between(a, b):
    """2 atan2(|a - b|, |a + b|) with b's sign chosen so that a . b >= 0 (radians).

    This is the formula conventions.md gives for `angle_from_slerp_deg`.  Note that it
    is the angle between a and b as unit 4-vectors (slerp's Omega), which is HALF the
    rotation angle between the two orientations (`rotation_angle_between`); the
    document calls it "the rotation angle".  We follow the formula as written."""
    if dot(a, b) < 0.0:
        b = [-x for x in b]
    return 2.0 * math.atan2(norm([x - y for x, y in zip(a, b)]),
                            norm([x + y for x, y in zip(a, b)]))


def rotation_angle_between(a, b):
    """The angle of the rotation that takes orientation b to orientation a, in
    [0, pi]: twice the 4-vector angle, 4 atan2(|a - b|, |a + b|)."""
    return 2.0 * quat_angle_between(a, b)


# `angle_from_slerp_deg`: the rotation angle between the result and slerp's,
# 4 atan2(|a - b|, |a + b|) (conventions.md).
def angle_from_slerp(a, b):
    return rotation_angle_between(a, b)


# ---------------------------------------------------------------------------
# 6. Axis-angle and exponential map
# ---------------------------------------------------------------------------

def axis_angle_to_matrix(axis, theta):
    """Rotation by theta (radians) about the unit axis (right-hand rule), Rodrigues:
    R = cos I + sin [A]x + (1 - cos) A A^T."""
    x, y, z = normalized(axis)
    c, s = math.cos(theta), math.sin(theta)
    t = 1.0 - c
    return [[c + t * x * x, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, c + t * z * z]]


def axis_angle_from_quat(q, watch=False):
    """Canonical axis-angle from a canonical quaternion: theta = 2 atan2(|v|, w) in
    [0, pi], A = v / |v|; at theta = 0 the axis is reported as (1, 0, 0)."""
    q = quat_canonical_sign(quat_normalized(q), watch)
    v = q[1:]
    n = norm(v)
    if n == 0.0:
        return [1.0, 0.0, 0.0], 0.0
    if n < 1e-7:
        note_sensitive("rotation angle near 0: axis ill-defined")
    return [c / n for c in v], 2.0 * math.atan2(n, q[0])


def axis_angle_from_matrix(m, watch=False):
    return axis_angle_from_quat(quat_from_matrix(m), watch)


def exp_from_quat(q, watch=False):
    """Canonical exponential map theta A, |v| <= pi."""
    a, th = axis_angle_from_quat(q, watch)
    return vscale(th, a)


def exp_from_matrix(m, watch=False):
    return exp_from_quat(quat_from_matrix(m), watch)


def exp_to_matrix(v):
    th = norm(v)
    if th == 0.0:
        return identity3()
    return axis_angle_to_matrix([c / th for c in v], th)


def exp_to_quat(v):
    th = norm(v)
    if th == 0.0:
        return [1.0, 0.0, 0.0, 0.0]
    return quat_from_axis_angle([c / th for c in v], th)


def exp_reduce(v):
    """An authored exponential map with |v| > pi is reduced by whole turns along its own
    axis until |v| <= pi (the vector may flip direction)."""
    th = norm(v)
    if abs(th - math.pi) < 1e-7:
        note_sensitive("authored exp map with |v| near pi")
    if th <= math.pi:
        return list(v)
    a = [c / th for c in v]
    while th > math.pi:
        th -= 2.0 * math.pi
    return vscale(th, a)


# ---------------------------------------------------------------------------
# 7. Nearest rotation: maximise trace(R^T M) over SO(3)
# ---------------------------------------------------------------------------
# trace(R(q)^T M) = q^T K q for the symmetric 4x4 K below (Horn 1987, Bar-Itzhack 2000),
# so the best unit q is the eigenvector of K's largest eigenvalue.  A repeated largest
# eigenvalue means the nearest rotation is not unique; then we take, in that
# eigenspace, the unit q with the largest |w| (the rotation nearest the identity).

NEAREST_TIE_REL = 1e-9   # our tie tolerance; conventions.md does not state one


def horn_matrix(m):
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = m
    return [[m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01],
            [m21 - m12, m00 - m11 - m22, m01 + m10, m02 + m20],
            [m02 - m20, m01 + m10, -m00 + m11 - m22, m12 + m21],
            [m10 - m01, m02 + m20, m12 + m21, -m00 - m11 + m22]]


def jacobi_eigen(a, sweeps=100):
    """Cyclic Jacobi eigen-decomposition of a small symmetric matrix.
    Returns (eigenvalues, eigenvectors as a list of vectors), unsorted."""
    n = len(a)
    a = [list(r) for r in a]
    v = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    for _ in range(sweeps):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-300:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                if a[p][q] == 0.0:
                    continue
                theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q])
                t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(n):        # A <- A J (columns p, q)
                    akp, akq = a[k][p], a[k][q]
                    a[k][p] = c * akp - s * akq
                    a[k][q] = s * akp + c * akq
                for k in range(n):        # A <- J^T A (rows p, q)
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k] = c * apk - s * aqk
                    a[q][k] = s * apk + c * aqk
                for k in range(n):        # V <- V J
                    vkp, vkq = v[k][p], v[k][q]
                    v[k][p] = c * vkp - s * vkq
                    v[k][q] = s * vkp + c * vkq
    vals = [a[i][i] for i in range(n)]
    vecs = [[v[k][i] for k in range(n)] for i in range(n)]
    return vals, vecs


def nearest_rotation_quat(m):
    """(q, unique): canonical quaternion of the R in SO(3) maximising trace(R^T M)."""
    vals, vecs = jacobi_eigen(horn_matrix(m))
    order = sorted(range(4), key=lambda i: -vals[i])
    l1, l2 = vals[order[0]], vals[order[1]]
    scale = max(abs(x) for x in vals) or 1.0
    gap = (l1 - l2) / scale
    if _in_band(gap, 1e-13, 1e-6):
        note_sensitive("nearest rotation nearly tied (relative gap %.3g)" % gap)
    if gap > NEAREST_TIE_REL:
        return quat_canonical_sign(quat_normalized(vecs[order[0]])), True
    # tie: project e_w onto the top eigenspace
    space = [vecs[i] for i in order if (l1 - vals[i]) / scale <= NEAREST_TIE_REL]
    p = [0.0] * 4
    for e in space:
        p = [pc + e[0] * ec for pc, ec in zip(p, e)]
    if norm(p) < 1e-7:
        note_sensitive("nearest rotation tie with no rotation nearest the identity")
        p = space[0]
    return quat_canonical_sign(quat_normalized(p)), False


def nearest_rotation(m):
    q, unique = nearest_rotation_quat(m)
    return quat_to_matrix(q), q, unique


# ---------------------------------------------------------------------------
# 8. Orientation specs
# ---------------------------------------------------------------------------

def _numbers(text, count, what):
    parts = text.split(",")
    if len(parts) != count:
        raise ValueError("%s: expected %d numbers" % (what, count))
    out = []
    for p in parts:
        x = float(p)
        if not math.isfinite(x):
            raise ValueError("%s: not finite" % what)
        out.append(x)
    return out


def look_matrix(d, up=(0.0, 1.0, 0.0)):
    """Matrix of direction cosines (Eqs 2.18-2.20): columns u = up x d, v = d x u,
    w = d, each normalised.  Rejected when d is parallel to up."""
    if norm(d) == 0.0 or norm(up) == 0.0:
        raise ValueError("look: zero vector")
    u = cross(up, d)
    if norm(u) < 1e-9 * norm(up) * norm(d):   # threshold is ours; conventions.md has none
        raise ValueError("look: direction parallel to the up hint")
    v = cross(d, u)
    return from_columns(normalized(u), normalized(v), normalized(d))


def parse_spec(spec):
    """Parse an orientation spec into a key: a dict with `spec`, `representation`,
    `matrix` and the authored numbers."""
    kind, _, rest = spec.partition(":")
    key = {"spec": spec, "representation": kind}
    if kind in ("fixed", "euler"):
        order, _, nums = rest.partition(":")
        check_order(order)
        ang = _numbers(nums, 3, kind)
        key.update(order=order, angles_deg=ang)
        key["matrix"] = (fixed_to_matrix if kind == "fixed" else euler_to_matrix)(order, ang)
    elif kind == "axis":
        ax, _, deg = rest.partition(":")
        a = _numbers(ax, 3, "axis")
        th = _numbers(deg, 1, "axis angle")[0]
        a = normalized(a)
        key.update(axis=a, angle=math.radians(th))
        key["matrix"] = axis_angle_to_matrix(a, math.radians(th))
    elif kind == "quat":
        q = quat_normalized(_numbers(rest, 4, "quat"))
        key.update(quat=q)
        key["matrix"] = quat_to_matrix(q)
    elif kind == "exp":
        v = _numbers(rest, 3, "exp")
        key.update(exp=v)
        key["matrix"] = exp_to_matrix(v)
    elif kind == "matrix":
        n = _numbers(rest, 9, "matrix")
        m = [n[0:3], n[3:6], n[6:9]]
        if orthonormality_error(m) > 1e-6 or abs(det3(m) - 1.0) > 1e-6:
            raise ValueError("matrix: not a rotation")
        key["matrix"] = m
    elif kind == "look":
        parts = rest.split(":")
        d = _numbers(parts[0], 3, "look direction")
        up = _numbers(parts[1], 3, "look up") if len(parts) > 1 else [0.0, 1.0, 0.0]
        if len(parts) > 2:
            raise ValueError("look: too many fields")
        key["matrix"] = look_matrix(d, up)
    else:
        raise ValueError("unknown spec kind %r" % kind)
    return key


def key_quat(key):
    """The key's quaternion for slerp/nlerp: authored quaternions as authored
    (normalised, sign kept), others canonically."""
    if key["representation"] == "quat":
        return list(key["quat"])
    return quat_from_matrix(key["matrix"], watch=True)


def key_axis_angle(key):
    """(A, theta radians) for axis-angle lerp: authored as authored, others canonical."""
    if key["representation"] == "axis":
        return list(key["axis"]), key["angle"]
    return axis_angle_from_matrix(key["matrix"], watch=True)


def key_exp(key):
    """Exp-map vector for expmap lerp: authored reduced to |v| <= pi, others canonical."""
    if key["representation"] == "exp":
        return exp_reduce(key["exp"])
    return exp_from_matrix(key["matrix"], watch=True)


def key_fixed(key, order):
    """Fixed angles (deg) in ORDER: fixed keys in that order and Euler keys in the
    reversed order (Eq 2.23, a and c swapped) are used as authored."""
    if key["representation"] == "fixed" and key["order"] == order:
        return list(key["angles_deg"])
    if key["representation"] == "euler" and key["order"] == order[::-1]:
        return euler_as_fixed(key["order"], key["angles_deg"])[1]
    return matrix_to_fixed(order, key["matrix"])


# The `euler` method uses keys authored as Euler in its order, or as fixed in the
# reversed order (Eq 2.23: the same numbers with a and c swapped), as authored.
def key_euler(key, order):
    if key["representation"] == "euler" and key["order"] == order:
        return list(key["angles_deg"])
    if key["representation"] == "fixed" and key["order"] == order[::-1]:
        a = key["angles_deg"]
        return [a[2], a[1], a[0]]
    return matrix_to_euler(order, key["matrix"])


# ---------------------------------------------------------------------------
# 9. Interpolation
# ---------------------------------------------------------------------------

SLERP_SIN_EPS = 1e-9
AXIS_PARALLEL_EPS = 1e-12
ORTHO_EPS = 1e-9


def slerp_keys(q0, q1, long_way):
    """Path choice: shortest negates q1 when q0.q1 < 0; long way negates when > 0;
    exactly 0 keeps q1."""
    d = dot(q0, q1)
    if abs(d) < 1e-7 and d != 0.0:
        note_sensitive("slerp keys 180 degrees apart (q0.q1 near 0)")
    if (not long_way and d < 0.0) or (long_way and d > 0.0):
        q1 = [-x for x in q1]
    return q0, q1


def slerp(q0, q1, t, long_way=False):
    """Shoemake's slerp with attitude's choices (conventions.md "Slerp details")."""
    q0, q1 = slerp_keys(q0, q1, long_way)
    omega = 2.0 * math.atan2(norm([b - a for a, b in zip(q0, q1)]),
                             norm([b + a for a, b in zip(q0, q1)]))
    so = math.sin(omega)
    d = dot(q0, q1)
    if d < 0.0 and _in_band(so, 1e-14, 1e-5):
        note_sensitive("long-way slerp between nearly equal rotations")
    if so < SLERP_SIN_EPS:
        if d > 0.0:
            return _nlerp_chosen(q0, q1, t)
        # the long way between equal rotations: a full turn about the local x axis
        p = quat_mul(q0, [0.0, 1.0, 0.0, 0.0])
        c, s = math.cos(math.pi * t), math.sin(math.pi * t)
        return [c * a + s * b for a, b in zip(q0, p)]
    w0, w1 = math.sin((1.0 - t) * omega) / so, math.sin(t * omega) / so
    return [w0 * a + w1 * b for a, b in zip(q0, q1)]


def _nlerp_chosen(q0, q1, t):
    q = [lerp(a, b, t) for a, b in zip(q0, q1)]
    n = norm(q)
    if n < 1e-7:
        note_sensitive("nlerp through (near) zero: undefined")
        if n == 0.0:
            return list(q0)
    return [c / n for c in q]


def nlerp(q0, q1, t, long_way=False):
    q0, q1 = slerp_keys(q0, q1, long_way)
    return _nlerp_chosen(q0, q1, t)


def axis_angle_interp(k0, k1, t):
    """The chapter's Figure 2.22 with attitude's rules; returns (axis, theta radians)."""
    a0, th0 = k0
    a1, th1 = k1
    if th0 == 0.0 and th1 != 0.0:      # zero-angle rule: borrow the other's axis
        a0 = a1
    elif th1 == 0.0:                   # (both zero: the axis is A0)
        a1 = a0
    alpha = math.atan2(norm(cross(a0, a1)), dot(a0, a1))
    if _in_band(math.pi - alpha, 1e-14, 1e-6):
        note_sensitive("axis-angle keys nearly antiparallel")
    th = lerp(th0, th1, t)
    if alpha < AXIS_PARALLEL_EPS:
        return list(a0), th
    if math.pi - alpha < AXIS_PARALLEL_EPS:
        # (A1, theta1) is (A0, -theta1): the axis stays A0
        return list(a0), lerp(th0, -th1, t)
    sa = math.sin(alpha)
    w0, w1 = math.sin((1.0 - t) * alpha) / sa, math.sin(t * alpha) / sa
    return [w0 * x + w1 * y for x, y in zip(a0, a1)], th


def ortho_cross(m):
    """The chapter's cross-product orthonormalisation of the columns, the mathematics'
    way round: c0' = c0/|c0|, c2' = (c0' x c1)/|.|, c1' = c2' x c0'.  None when undefined."""
    c0, c1, _ = columns(m)
    n0 = norm(c0)
    if _in_band(n0, 1e-12, 1e-6):
        note_sensitive("matrix-ortho: |c0| near the 1e-9 threshold")
    if n0 < ORTHO_EPS:
        return None
    c0n = [x / n0 for x in c0]
    x = cross(c0n, c1)
    nx = norm(x)
    if _in_band(nx, 1e-12, 1e-6):
        note_sensitive("matrix-ortho: |c0' x c1| near the 1e-9 threshold")
    if nx < ORTHO_EPS:
        return None
    c2n = [c / nx for c in x]
    c1n = cross(c2n, c0n)
    return from_columns(c0n, c1n, c2n)


def interpolate(method, k0, k1, t, order="xyz", long_way=False):
    """One interpolated orientation.  Returns a dict with `matrix` (the raw 3x3 result),
    `quat` (the quaternion reported), `rotation` (the rotation matrix behind the
    readouts) and, for `matrix`, `nearest_rotation_unique`."""
    if method == "matrix":
        m = mat_lerp(k0["matrix"], k1["matrix"], t)
        r, q, unique = nearest_rotation(m)
        return {"matrix": m, "quat": q, "rotation": r, "nearest_rotation_unique": unique}
    if method in ("slerp", "nlerp"):
        f = slerp if method == "slerp" else nlerp
        q = f(key_quat(k0), key_quat(k1), t, long_way)
        m = quat_to_matrix(q)
        return {"matrix": m, "quat": q, "rotation": m}
    if method == "fixed":
        a = [lerp(x, y, t) for x, y in zip(key_fixed(k0, order), key_fixed(k1, order))]
        m = fixed_to_matrix(order, a)
    elif method == "euler":
        a = [lerp(x, y, t) for x, y in zip(key_euler(k0, order), key_euler(k1, order))]
        m = euler_to_matrix(order, a)
    elif method == "axis-angle":
        ax, th = axis_angle_interp(key_axis_angle(k0), key_axis_angle(k1), t)
        m = axis_angle_to_matrix(ax, th)
    elif method == "expmap":
        v = [lerp(x, y, t) for x, y in zip(key_exp(k0), key_exp(k1))]
        m = exp_to_matrix(v)
    elif method == "matrix-ortho":
        raw = mat_lerp(k0["matrix"], k1["matrix"], t)
        m = ortho_cross(raw)
        if m is None:
            m = nearest_rotation(raw)[0]
    else:
        raise ValueError("unknown method %r" % method)
    return {"matrix": m, "quat": quat_from_matrix(m), "rotation": m}


def key_json(key):
    return {"spec": key["spec"], "representation": key["representation"],
            "matrix": [list(r) for r in key["matrix"]],
            "quat": quat_from_matrix(key["matrix"])}


def expand_methods(methods):
    if methods is None:
        return list(METHODS_DEFAULT)
    out = []
    for m in methods:
        for part in m.split(","):
            out.extend(METHODS_ALL if part == "all" else [part])
    return out


def interp_json(from_spec, to_spec, methods=None, ts=None, order="xyz", long_way=False):
    """The object `attitude interp --json` prints (docs/cli.md)."""
    check_order(order)
    k0, k1 = parse_spec(from_spec), parse_spec(to_spec)
    methods = expand_methods(methods)
    ts = [0.0, 0.25, 0.5, 0.75, 1.0] if ts is None else list(ts)
    samples = []
    for method in methods:
        for t in ts:
            r = interpolate(method, k0, k1, t, order, long_way)
            ref = slerp(key_quat(k0), key_quat(k1), t, long_way)
            s = {"method": method, "t": t,
                 "matrix": [list(row) for row in r["matrix"]],
                 "det": det3(r["matrix"]),
                 "orthonormality_error": orthonormality_error(r["matrix"]),
                 "quat": list(r["quat"])}
            if method == "matrix":
                s["nearest_rotation_unique"] = r["nearest_rotation_unique"]
            s["angle_from_slerp_deg"] = math.degrees(angle_from_slerp(r["quat"], ref))
            canon = quat_canonical_sign(quat_normalized(r["quat"]))
            axis, th = axis_angle_from_quat(canon)
            s["fixed_deg"] = matrix_to_fixed(order, r["rotation"], watch=False)
            s["axis"] = axis
            s["angle_deg"] = math.degrees(th)
            s["exp"] = vscale(th, axis)
            samples.append(s)
    return {"from": key_json(k0), "to": key_json(k1), "order": order,
            "long_way": bool(long_way), "samples": samples}


# ---------------------------------------------------------------------------
# 10. Display pipeline
# ---------------------------------------------------------------------------

DEGENERATE_UP_EPS = 1e-9
WORLD_AXES = {"x": [1.0, 0.0, 0.0], "y": [0.0, 1.0, 0.0], "z": [0.0, 0.0, 1.0]}


def fallback_up(w):
    """The world axis least parallel to w (smallest |w . e|; ties go to z, then x,
    then y)."""
    best = None
    vals = {}
    for name in ("z", "x", "y"):
        vals[name] = abs(dot(w, WORLD_AXES[name]))
        if best is None or vals[name] < vals[best]:
            best = name
    others = sorted(vals.values())
    if others[1] != others[0] and others[1] - others[0] < 1e-7 * norm(w):
        note_sensitive("degenerate-up fallback: near tie between world axes")
    return list(WORLD_AXES[best])


def observer(eye, coi, up=None, tilt_deg=None):
    """Eqs 2.1, 2.2: w = COI - EYE, u = w x UP, v = u x w, each normalised; with a tilt,
    UP = world y and then v' = cos v - sin u, u' = cos u + sin v.  Degenerate up
    (|w x UP| < 1e-9 |w| |UP|) falls back to `fallback_up`.  Returns
    (u, v, w, up_used, degenerate)."""
    wv = vsub(coi, eye)
    if norm(wv) == 0.0:
        raise ValueError("eye and coi coincide")
    hint = [0.0, 1.0, 0.0] if (up is None or tilt_deg is not None) else list(up)
    rel = norm(cross(wv, hint)) / (norm(wv) * norm(hint))
    if _in_band(rel, 1e-14, 1e-5):
        note_sensitive("view direction nearly parallel to up (degenerate-up threshold)")
    degenerate = rel < DEGENERATE_UP_EPS
    if degenerate:
        hint = fallback_up(wv)
    w = normalized(wv)
    u = normalized(cross(w, hint))
    v = normalized(cross(u, w))
    if tilt_deg is not None:
        c, s = math.cos(math.radians(tilt_deg)), math.sin(math.radians(tilt_deg))
        u, v = ([c * a + s * b for a, b in zip(u, v)],
                [c * b - s * a for a, b in zip(u, v)])
    return u, v, w, hint, degenerate


def world_to_eye(u, v, w, eye):
    """[u; v; w] * translate(-EYE), 4x4 row-major."""
    return [u + [-dot(u, eye)], v + [-dot(v, eye)], w + [-dot(w, eye)],
            [0.0, 0.0, 0.0, 1.0]]


def perspective(fov_deg, aspect, near, far, axis="vertical"):
    """The chapter form (conventions.md): T = tan(half angle along the chosen axis);
    vertical   [1/aspect 0 0 0; 0 1 0 0; 0 0 T f/(f-n) -T f n/(f-n); 0 0 T 0]
    horizontal [1 0 0 0; 0 aspect 0 0; 0 0 T f/(f-n) -T f n/(f-n); 0 0 T 0]
    Clip w = z_e tan(phi); after the divide z maps near -> 0, far -> 1."""
    T = math.tan(math.radians(fov_deg) / 2.0)
    a = T * far / (far - near)
    b = -T * far * near / (far - near)
    if axis == "vertical":
        sx, sy = 1.0 / aspect, 1.0
    elif axis == "horizontal":
        sx, sy = 1.0, aspect
    else:
        raise ValueError("fov axis must be vertical or horizontal")
    return [[sx, 0.0, 0.0, 0.0], [0.0, sy, 0.0, 0.0], [0.0, 0.0, a, b], [0.0, 0.0, T, 0.0]]


def image_to_screen(width, height):
    """x_s = (x + 1)/2 W, y_s = (1 - y)/2 H, depth kept as z_ndc; 4x4 row-major."""
    return [[width / 2.0, 0.0, 0.0, width / 2.0],
            [0.0, -height / 2.0, 0.0, height / 2.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0]]


def pipeline_point(p, w2e, proj, width, height):
    """Per-point world, eye, clip, ndc, screen and inside."""
    e = matvec(w2e, list(p) + [1.0])
    clip = matvec(proj, e)
    x, y, z, cw = clip
    scale = max(abs(c) for c in clip) or 1.0
    if abs(cw) <= 1e-9 * scale and cw != 0.0:
        note_sensitive("point on the eye plane (clip w near 0)")
    if cw > 0.0:
        ndc = [x / cw, y / cw, z / cw]
        screen = [(ndc[0] + 1.0) / 2.0 * width, (1.0 - ndc[1]) / 2.0 * height, ndc[2]]
        for margin in (cw - abs(x), cw - abs(y), z, cw - z):
            if abs(margin) < 1e-9 * scale:
                note_sensitive("point on the view-volume boundary")
        inside = abs(x) <= cw and abs(y) <= cw and 0.0 <= z <= cw
    else:
        ndc = screen = None
        inside = False
    return {"world": list(p), "eye": e[:3], "clip": clip, "ndc": ndc, "screen": screen,
            "inside": inside}


def pipeline_json(eye, coi, up=None, tilt_deg=None, fov_deg=60.0, fov_axis="vertical",
                  near=1.0, far=100.0, size=(640, 480), points=()):
    """The object `attitude pipeline --json` prints (docs/cli.md)."""
    width, height = size
    aspect = width / height
    u, v, w, up_used, degenerate = observer(eye, coi, up, tilt_deg)
    w2e = world_to_eye(u, v, w, list(eye))
    proj = perspective(fov_deg, aspect, near, far, fov_axis)
    return {"eye": list(eye), "coi": list(coi), "up": up_used, "tilt_deg": tilt_deg,
            "fov_deg": fov_deg, "fov_axis": fov_axis, "near": near, "far": far,
            "size": [width, height], "aspect": aspect,
            "u": u, "v": v, "w": w, "degenerate_up": degenerate,
            "world_to_eye": w2e, "perspective": proj,
            "image_to_screen": image_to_screen(width, height),
            "points": [pipeline_point(p, w2e, proj, width, height) for p in points]}
