"""Self-test of spec_reference.py against hand-derivable facts.

Run from this folder: `python3 -m unittest` or `python3 test_spec_reference.py`.
"""

import math
import os
import random
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spec_reference as R  # noqa: E402
import sequence_reference as SR  # noqa: E402

S2 = math.sqrt(0.5)


class Case(unittest.TestCase):
    def assertVecClose(self, a, b, tol=1e-12):
        self.assertEqual(len(a), len(b))
        for x, y in zip(a, b):
            self.assertAlmostEqual(x, y, delta=tol, msg="%r != %r" % (a, b))

    def assertMatClose(self, a, b, tol=1e-12):
        self.assertEqual(len(a), len(b))
        for ra, rb in zip(a, b):
            self.assertVecClose(ra, rb, tol)

    def assertSameRotation(self, qa, qb, tol=1e-12):
        if R.dot(qa, qb) < 0:
            qb = [-x for x in qb]
        self.assertVecClose(qa, qb, tol)


class Rotations(Case):
    def test_eqs_2_13_to_2_15_at_90(self):
        h = math.pi / 2
        self.assertMatClose(R.Rx(h), [[1, 0, 0], [0, 0, -1], [0, 1, 0]])
        self.assertMatClose(R.Ry(h), [[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
        self.assertMatClose(R.Rz(h), [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
        # counter-clockwise from the positive end: Rz(90) takes x to y
        self.assertVecClose(R.matvec(R.Rz(h), [1, 0, 0]), [0, 1, 0])

    def test_fixed_xyz_is_rz_ry_rx(self):
        a, b, c = 10.0, -20.0, 30.0
        m = R.matmul(R.Rz(math.radians(c)), R.matmul(R.Ry(math.radians(b)), R.Rx(math.radians(a))))
        self.assertMatClose(R.fixed_to_matrix("xyz", [a, b, c]), m)

    def test_euler_xyz_equals_fixed_zyx_reversed(self):
        # Eq 2.23
        rng = random.Random(5)
        for _ in range(50):
            a, b, c = (rng.uniform(-180, 180) for _ in range(3))
            self.assertMatClose(R.euler_to_matrix("xyz", [a, b, c]),
                                R.fixed_to_matrix("zyx", [c, b, a]))
            self.assertMatClose(R.euler_to_matrix("xyz", [a, b, c]),
                                R.matmul(R.Rx(math.radians(a)),
                                         R.matmul(R.Ry(math.radians(b)), R.Rz(math.radians(c)))))

    def test_extraction_round_trips_all_orders(self):
        rng = random.Random(7)
        for order in R.ORDERS:
            repeated = order[0] == order[2]
            for _ in range(200):
                a, c = rng.uniform(-179.9, 179.9), rng.uniform(-179.9, 179.9)
                b = rng.uniform(0.1, 179.9) if repeated else rng.uniform(-89.9, 89.9)
                f = R.matrix_to_fixed(order, R.fixed_to_matrix(order, [a, b, c]))
                self.assertVecClose(f, [a, b, c], 1e-9)
                e = R.matrix_to_euler(order, R.euler_to_matrix(order, [a, b, c]))
                self.assertVecClose(e, [a, b, c], 1e-9)

    def test_extraction_ranges_and_gimbal_rule(self):
        rng = random.Random(8)
        for order in R.ORDERS:
            repeated = order[0] == order[2]
            for b in ((0.0, 180.0) if repeated else (90.0, -90.0)):
                a, c = rng.uniform(-170, 170), rng.uniform(-170, 170)
                m = R.fixed_to_matrix(order, [a, b, c])
                f = R.matrix_to_fixed(order, m)
                self.assertEqual(f[2], 0.0)                  # c = 0 at gimbal lock
                self.assertAlmostEqual(f[1], b, delta=1e-9)
                self.assertMatClose(R.fixed_to_matrix(order, f), m)
            # any rotation: canonical ranges
            for _ in range(100):
                q = R.quat_normalized([rng.gauss(0, 1) for _ in range(4)])
                f = R.matrix_to_fixed(order, R.quat_to_matrix(q))
                self.assertTrue(-180 < f[0] <= 180 and -180 < f[2] <= 180)
                if repeated:
                    self.assertTrue(0 <= f[1] <= 180)
                else:
                    self.assertTrue(-90 <= f[1] <= 90)
                self.assertMatClose(R.fixed_to_matrix(order, f), R.quat_to_matrix(q))


class Quaternions(Case):
    def test_q_and_minus_q_same_matrix(self):
        q = R.quat_normalized([0.3, -0.5, 0.7, 0.1])
        self.assertMatClose(R.quat_to_matrix(q), R.quat_to_matrix([-x for x in q]))

    def test_axis_angle_quaternion_eq_2_29_and_rotation_eq_2_31(self):
        q = R.quat_from_axis_angle([0, 0, 2], math.pi / 2)
        self.assertVecClose(q, [S2, 0, 0, S2])
        self.assertVecClose(R.quat_rotate(q, [1, 0, 0]), [0, 1, 0])
        self.assertMatClose(R.quat_to_matrix(q), R.Rz(math.pi / 2))

    def test_product_eq_2_24_inverse_eq_2_27_concat_eq_2_32(self):
        i, j, k = [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]
        self.assertVecClose(R.quat_mul(i, j), k)
        self.assertVecClose(R.quat_mul(j, i), [0, 0, 0, -1])
        q = [1.0, 2.0, -3.0, 0.5]
        self.assertVecClose(R.quat_mul(q, R.quat_inverse(q)), [1, 0, 0, 0])
        p = R.quat_from_axis_angle([1, 0, 0], 0.4)
        r = R.quat_from_axis_angle([0, 1, 1], 1.1)
        v = [0.3, -1.2, 2.0]
        self.assertVecClose(R.quat_rotate(R.quat_concat(p, r), v),
                            R.quat_rotate(r, R.quat_rotate(p, v)))

    def test_shepperd_canonical(self):
        rng = random.Random(9)
        for _ in range(200):
            q = R.quat_normalized([rng.gauss(0, 1) for _ in range(4)])
            c = R.quat_from_matrix(R.quat_to_matrix(q))
            self.assertGreaterEqual(c[0], 0.0)
            self.assertSameRotation(c, q)
        # w == 0: first non-zero of x, y, z positive
        self.assertVecClose(R.quat_from_matrix([[-1, 0, 0], [0, 1, 0], [0, 0, -1]]), [0, 0, 1, 0])
        self.assertVecClose(R.quat_from_matrix([[1, 0, 0], [0, -1, 0], [0, 0, -1]]), [0, 1, 0, 0])

    def test_axis_angle_and_exp_canonical(self):
        a, th = R.axis_angle_from_matrix(R.axis_angle_to_matrix([0, 0, -1], math.radians(-30)))
        self.assertVecClose(a, [0, 0, 1])
        self.assertAlmostEqual(math.degrees(th), 30, delta=1e-12)
        a, th = R.axis_angle_from_matrix(R.identity3())
        self.assertEqual((a, th), ([1.0, 0.0, 0.0], 0.0))
        self.assertVecClose(R.exp_from_matrix(R.Rx(1.0)), [1, 0, 0])
        # reduction of an authored exp map: 4 rad about +x is -(2 pi - 4) about x
        self.assertVecClose(R.exp_reduce([4.0, 0, 0]), [4.0 - 2 * math.pi, 0, 0])
        self.assertMatClose(R.exp_to_matrix([4.0, 0, 0]), R.exp_to_matrix(R.exp_reduce([4.0, 0, 0])))


class Specs(Case):
    def test_look_aircraft(self):
        # Eqs 2.16-2.20: nose toward (3, -4, 5)
        m = R.parse_spec("look:3,-4,5")["matrix"]
        u, v, w = R.columns(m)
        self.assertVecClose(u, [5 / math.sqrt(34), 0, -3 / math.sqrt(34)])
        self.assertVecClose(v, [12 / math.sqrt(1700), 34 / math.sqrt(1700), 20 / math.sqrt(1700)])
        self.assertVecClose(w, [3 / math.sqrt(50), -4 / math.sqrt(50), 5 / math.sqrt(50)])
        psi = math.asin(4 / math.sqrt(50))
        phi = math.asin(3 / math.sqrt(34))
        self.assertMatClose(m, R.matmul(R.Ry(phi), R.Rx(psi)))
        self.assertAlmostEqual(R.det3(m), 1.0, delta=1e-12)

    def test_spec_kinds_agree(self):
        m = R.fixed_to_matrix("xyz", [10, 20, 30])
        q = R.quat_from_matrix(m)
        a, th = R.axis_angle_from_quat(q)
        e = R.exp_from_quat(q)
        specs = ["fixed:xyz:10,20,30", "euler:zyx:30,20,10",
                 "quat:%r,%r,%r,%r" % tuple(-2 * x for x in q),
                 "axis:%r,%r,%r:%r" % (a[0], a[1], a[2], math.degrees(th)),
                 "exp:%r,%r,%r" % tuple(e),
                 "matrix:" + ",".join(repr(x) for r in m for x in r)]
        for s in specs:
            self.assertMatClose(R.parse_spec(s)["matrix"], m, 1e-12)

    def test_rejections(self):
        for bad in ["quat:0,0,0,0", "matrix:1,0,0,0,1,0,0,0,-1", "look:0,2,0",
                    "fixed:xxy:1,2,3", "axis:0,0,0:10", "exp:1,2", "fixed:xyz:nan,0,0"]:
            with self.assertRaises(ValueError):
                R.parse_spec(bad)


class Interpolation(Case):
    def sample(self, frm, to, method, t, **kw):
        out = R.interp_json(frm, to, [method], [t], **kw)
        return out["samples"][0]

    def test_matrix_nonsense_y_plus_minus_90(self):
        # Figure 2.15: halfway is not a rotation
        s = self.sample("axis:0,1,0:90", "axis:0,1,0:-90", "matrix", 0.5)
        self.assertMatClose(s["matrix"], [[0, 0, 0], [0, 1, 0], [0, 0, 0]])
        self.assertAlmostEqual(s["det"], 0.0, delta=1e-15)
        self.assertFalse(s["nearest_rotation_unique"])
        self.assertVecClose(s["quat"], [1, 0, 0, 0])      # tie: the one nearest identity
        self.assertAlmostEqual(s["orthonormality_error"], math.sqrt(2), delta=1e-12)

    def test_gimbal_preset_fixed_and_slerp(self):
        # fixed xyz (0,90,0) -> (90,45,90), Figures 2.17-2.19
        f = self.sample("fixed:xyz:0,90,0", "fixed:xyz:90,45,90", "fixed", 0.5)
        self.assertMatClose(f["matrix"], R.fixed_to_matrix("xyz", [45, 67.5, 45]))
        s = self.sample("fixed:xyz:0,90,0", "fixed:xyz:90,45,90", "slerp", 0.5)
        # the chapter prints (90, 22.5, 90); the mathematics gives (90, 67.5, 90)
        self.assertMatClose(s["matrix"], R.fixed_to_matrix("xyz", [90, 67.5, 90]))
        self.assertVecClose(s["fixed_deg"], [90, 67.5, 90], 1e-9)
        # the slerp midpoint halves the rotation angle between the keys
        q0 = R.quat_from_matrix(R.fixed_to_matrix("xyz", [0, 90, 0]))
        q1 = R.quat_from_matrix(R.fixed_to_matrix("xyz", [90, 45, 90]))
        self.assertAlmostEqual(R.rotation_angle_between(q0, s["quat"]),
                               R.rotation_angle_between(q0, q1) / 2, delta=1e-12)

    def test_every_method_hits_the_keys(self):
        rng = random.Random(11)
        specs = ["fixed:zyx:170,-100,33", "euler:yzy:-12,140,77", "axis:1,-2,0.5:300",
                 "quat:-0.2,0.4,0.1,-0.8", "exp:2.5,-2,1.5", "look:1,2,-3:0,0,1",
                 "matrix:" + ",".join(repr(x) for r in R.Rx(0.3) for x in r)]
        for _ in range(30):
            a, b = rng.choice(specs), rng.choice(specs)
            order = rng.choice(R.ORDERS)
            lw = rng.random() < 0.5
            out = R.interp_json(a, b, ["all"], [0.0, 1.0], order=order, long_way=lw)
            m0, m1 = out["from"]["matrix"], out["to"]["matrix"]
            for s in out["samples"]:
                self.assertMatClose(s["matrix"], m0 if s["t"] == 0.0 else m1, 1e-9)

    def test_slerp_endpoints_and_sign(self):
        q0, q1 = "quat:-0.5,0.5,0.5,0.5", "quat:0.2,0.3,-0.4,-0.5"
        s0 = self.sample(q0, q1, "slerp", 0.0)
        self.assertVecClose(s0["quat"], [-0.5, 0.5, 0.5, 0.5])      # authored sign kept
        s1 = self.sample(q0, q1, "slerp", 1.0)
        qq = R.quat_normalized([0.2, 0.3, -0.4, -0.5])
        # shortest path: q0.q1 < 0 here, so q1 is negated
        self.assertLess(R.dot([-0.5, 0.5, 0.5, 0.5], qq), 0)
        self.assertVecClose(s1["quat"], [-x for x in qq])
        l1 = self.sample(q0, q1, "slerp", 1.0, long_way=True)
        self.assertVecClose(l1["quat"], qq)
        # the long way is longer than 180 degrees
        h = self.sample(q0, q1, "slerp", 0.5)
        hl = self.sample(q0, q1, "slerp", 0.5, long_way=True)
        self.assertAlmostEqual(h["angle_from_slerp_deg"], 0.0, delta=1e-12)
        ang = R.rotation_angle_between(h["quat"], hl["quat"])
        self.assertAlmostEqual(math.degrees(ang), 180.0, delta=1e-9)
        # conventions.md's printed formula 2 atan2(|a-b|, |a+b|) is the 4-vector angle,
        # half the rotation angle; angle_from_slerp_deg reports the rotation angle
        q60 = R.quat_from_axis_angle([0, 0, 1], math.radians(60))
        self.assertAlmostEqual(math.degrees(R.quat_angle_between([1, 0, 0, 0], q60)), 30.0,
                               delta=1e-12)
        self.assertAlmostEqual(math.degrees(R.angle_from_slerp([1, 0, 0, 0], q60)), 60.0,
                               delta=1e-12)
        f = self.sample("axis:0,0,1:0", "axis:0,0,1:120", "fixed", 0.5)
        self.assertAlmostEqual(f["angle_from_slerp_deg"], 0.0, delta=1e-9)
        m = self.sample("axis:0,0,1:0", "axis:0,0,1:120", "expmap", 0.25)
        self.assertAlmostEqual(m["angle_from_slerp_deg"], 0.0, delta=1e-9)

    def test_slerp_equal_keys(self):
        s = self.sample("fixed:xyz:10,20,30", "fixed:xyz:10,20,30", "slerp", 0.5)
        self.assertMatClose(s["matrix"], R.fixed_to_matrix("xyz", [10, 20, 30]))
        # long way: a full turn about the local x axis, at t = 0.5 a half turn
        s = self.sample("fixed:xyz:10,20,30", "fixed:xyz:10,20,30", "slerp", 0.5, long_way=True)
        self.assertMatClose(s["matrix"], R.matmul(R.fixed_to_matrix("xyz", [10, 20, 30]),
                                                  R.Rx(math.pi)))

    def test_axis_angle_rules(self):
        # zero-angle key borrows the other key's axis
        s = self.sample("axis:1,0,0:0", "axis:0,0,1:90", "axis-angle", 0.5)
        self.assertMatClose(s["matrix"], R.Rz(math.radians(45)))
        # perpendicular axes: halfway axis is their bisector, angle the mean
        s = self.sample("axis:1,0,0:40", "axis:0,1,0:80", "axis-angle", 0.5)
        self.assertMatClose(s["matrix"], R.axis_angle_to_matrix([S2, S2, 0], math.radians(60)))
        # antiparallel: (A1, th1) = (A0, -th1)
        s = self.sample("axis:0,0,1:30", "axis:0,0,-1:50", "axis-angle", 0.5)
        self.assertMatClose(s["matrix"], R.Rz(math.radians(-10)))
        # authored angles above 180 used as authored
        s = self.sample("axis:0,0,1:0", "axis:0,0,1:300", "axis-angle", 0.5)
        self.assertMatClose(s["matrix"], R.Rz(math.radians(150)))

    def test_fixed_uses_authored_numbers(self):
        # fixed lerp of the authored (0, 200, 0) differs from its canonical form
        s = self.sample("fixed:xyz:0,0,0", "fixed:xyz:0,200,0", "fixed", 0.5)
        self.assertMatClose(s["matrix"], R.Ry(math.radians(100)))
        # an Euler key in the reversed order is used as authored (a, c swapped)
        s = self.sample("fixed:xyz:0,0,0", "euler:zyx:30,200,10", "fixed", 0.5)
        self.assertMatClose(s["matrix"], R.fixed_to_matrix("xyz", [5, 100, 15]))

    def test_expmap_reduction(self):
        s = self.sample("exp:0,0,0", "exp:0,0,4", "expmap", 0.5)
        self.assertMatClose(s["matrix"], R.Rz((4 - 2 * math.pi) / 2))

    def test_matrix_ortho_and_nlerp(self):
        s = self.sample("axis:0,0,1:0", "axis:0,0,1:90", "matrix-ortho", 0.5)
        self.assertMatClose(s["matrix"], R.Rz(math.radians(45)))
        s = self.sample("axis:0,0,1:0", "axis:0,0,1:90", "nlerp", 0.5)
        self.assertMatClose(s["matrix"], R.Rz(math.radians(45)))
        s = self.sample("axis:0,0,1:10", "axis:0,0,1:90", "matrix-ortho", 0.5)
        self.assertAlmostEqual(s["det"], 1.0, delta=1e-12)

    def test_nearest_rotation_of_a_scaled_rotation(self):
        m = [[2 * x for x in r] for r in R.fixed_to_matrix("xyz", [10, 20, 30])]
        q, unique = R.nearest_rotation_quat(m)
        self.assertTrue(unique)
        self.assertSameRotation(q, R.quat_from_matrix(R.fixed_to_matrix("xyz", [10, 20, 30])))


class Pipeline(Case):
    def test_default_observer_and_depth(self):
        out = R.pipeline_json([0, 0, 0], [0, 0, -10], fov_deg=90, near=1, far=100,
                              size=(200, 100), points=[[0, 0, -1], [0, 0, -100], [0, 0, 5]])
        self.assertVecClose(out["u"], [1, 0, 0])
        self.assertVecClose(out["v"], [0, 1, 0])
        self.assertVecClose(out["w"], [0, 0, -1])
        w2e = [r[:3] for r in out["world_to_eye"][:3]]
        self.assertAlmostEqual(R.det3(w2e), -1.0, delta=1e-12)   # left-handed eye space
        near, far, behind = out["points"]
        self.assertAlmostEqual(near["ndc"][2], 0.0, delta=1e-12)
        self.assertAlmostEqual(far["ndc"][2], 1.0, delta=1e-12)
        self.assertVecClose(near["screen"], [100, 50, 0])
        self.assertTrue(near["inside"] and far["inside"])
        self.assertIsNone(behind["ndc"])
        self.assertIsNone(behind["screen"])
        self.assertFalse(behind["inside"])

    def test_fov_edges(self):
        # vertical fov 90: the top edge is y_e = z_e; horizontal edge is x_e = aspect z_e
        out = R.pipeline_json([0, 0, 0], [0, 0, 1], fov_deg=90, near=1, far=10,
                              size=(300, 100), points=[[0, 2, 2], [6, 0, 2]])
        self.assertAlmostEqual(out["points"][0]["ndc"][1], 1.0, delta=1e-12)
        self.assertAlmostEqual(abs(out["points"][1]["ndc"][0]), 1.0, delta=1e-12)
        self.assertAlmostEqual(out["points"][0]["screen"][1], 0.0, delta=1e-9)
        outh = R.pipeline_json([0, 0, 0], [0, 0, 1], fov_deg=90, fov_axis="horizontal",
                               near=1, far=10, size=(300, 100), points=[[2, 0, 2], [0, 2 / 3, 2]])
        self.assertAlmostEqual(abs(outh["points"][0]["ndc"][0]), 1.0, delta=1e-12)
        self.assertAlmostEqual(outh["points"][1]["ndc"][1], 1.0, delta=1e-12)

    def test_degenerate_up_and_tilt(self):
        out = R.pipeline_json([0, 5, 0], [0, 0, 0], fov_deg=60, near=1, far=10,
                              size=(10, 10))
        self.assertTrue(out["degenerate_up"])
        self.assertVecClose(out["up"], [0, 0, 1])
        self.assertVecClose(out["v"], [0, 0, 1])       # image top toward world +z
        out = R.pipeline_json([0, 0, 0], [0, 0, 1], tilt_deg=90, fov_deg=60, near=1,
                              far=10, size=(10, 10))
        # looking down +z: u = (-1,0,0), v = (0,1,0); tilt 90 ccw: v' = -u, u' = v
        self.assertVecClose(out["v"], [1, 0, 0])
        self.assertVecClose(out["u"], [0, 1, 0])



class SequenceReference(Case):
    """sequence_reference.py against facts of SPEC section 9 that need no program."""

    KEYS = [(0.0, "axis:0,0,1:0"), (1.0, "axis:0,0,1:90"), (3.0, "fixed:xyz:90,0,90"),
            (3.5, "axis:1,0,0:30")]

    def test_two_keys_are_slerp(self):
        keys = [(2.0, "axis:1,2,3:20"), (5.0, "fixed:zyx:30,-40,70")]
        out = SR.sequence_json(keys, ["slerp", "bezier-slerp", "squad", "rotation-spline"],
                               [2.0, 3.1, 4.4, 5.0])
        slerp = [s for s in out["samples"] if s["method"] == "slerp"]
        for s in out["samples"]:
            ref = slerp[[2.0, 3.1, 4.4, 5.0].index(s["time"])]
            self.assertSameRotation(s["quat"], ref["quat"], 1e-9)
            self.assertVecClose(s["angular_velocity"], ref["angular_velocity"], 1e-8)

    def test_curves_pass_through_keys(self):
        times = [t for t, _ in self.KEYS]
        out = SR.sequence_json(self.KEYS, ["all"], times)
        for s in out["samples"]:
            spec = dict(self.KEYS)[s["time"]]
            want = R.quat_from_matrix(R.parse_spec(spec)["matrix"])
            if s["method"] != "matrix":
                self.assertSameRotation(s["quat"], want, 1e-12)

    def test_rotation_spline_is_c2_and_slerp_is_not(self):
        seq = SR.Sequence(self.KEYS)
        SR.prepare_spline(seq)
        for k in (1, 2):
            h0, h1 = seq.h(k - 1), seq.h(k)
            wl, al = SR.derivatives(lambda u: seq.spline_matrix(k - 1, u), 1.0, h0)
            wr, ar = SR.derivatives(lambda u: seq.spline_matrix(k, u), 0.0, h1)
            self.assertVecClose(wl, wr, 1e-9)
            self.assertVecClose(al, ar, 1e-8)
            sl, _ = SR.derivatives(lambda u: seq.value("slerp", k - 1, u)[2], 1.0, h0)
            sr, _ = SR.derivatives(lambda u: seq.value("slerp", k, u)[2], 0.0, h1)
            self.assertGreater(R.norm([a - b for a, b in zip(sl, sr)]), 0.1)

    def test_slerp_rate_by_differences(self):
        # 90 degrees about z in 1 s: (0, 0, pi/2) rad/s, and no acceleration.
        out = SR.sequence_json(self.KEYS[:2], ["slerp"], [0.5])
        self.assertVecClose(out["samples"][0]["angular_velocity"], [0, 0, math.pi / 2], 1e-11)
        self.assertVecClose(out["samples"][0]["angular_acceleration"], [0, 0, 0], 1e-8)


if __name__ == "__main__":
    unittest.main()
