// Keyframe sequences (SPEC section 9, math/sequence.hpp): refusals, the keys
// passed through, continuity as each curve promises it (and the jump where it
// does not), unit quaternions, independence from where the times start, the
// analytic angular velocity against differences, and glTF's samplers.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "math/sequence.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::Random;
using test::SameRotation;
using test::VecNear;

constexpr SequenceMethod kSlerp{Curve::Piecewise, Method::Slerp};
constexpr SequenceMethod kBezier{Curve::BezierSlerp};
constexpr SequenceMethod kSquad{Curve::Squad};
constexpr SequenceMethod kSpline{Curve::RotationSpline};
constexpr SequenceMethod kCatmullRom{Curve::FixedCatmullRom};

std::vector<SequenceMethod> every_method() {
    std::vector<SequenceMethod> all;
    for (Method m : kAllMethods)
        all.push_back({Curve::Piecewise, m});
    for (Curve c : kCurves)
        all.push_back({c});
    return all;
}

// n random keys; times random increasing from `start` (evenly spaced when
// `even`), consecutive keys at most `max_step` radians apart so that the
// curves are well away from their 180-degree ambiguities.
std::vector<Keyframe> random_keys(Random& rng, int n, bool even, double start = 0.0,
                                  double max_step = 2.0) {
    std::vector<Keyframe> keys;
    double t = start;
    Quat q = rng.rotation();
    for (int i = 0; i < n; ++i) {
        keys.push_back({t, Orientation(q)});
        t += even ? 0.5 : rng.uniform(0.2, 2.0);
        const Quat step =
            to_quat(AxisAngle{rng.unit_vector(), Radians(rng.uniform(0.05, max_step))});
        q = step * q;
    }
    return keys;
}

double relative_difference(Vec3 a, Vec3 b) {
    return length(a - b) / std::max(1.0, std::max(length(a), length(b)));
}

TEST(SequenceRefusals, NameTheKeyAtFault) {
    std::vector<Keyframe> keys{{0.0, Orientation()}};
    EXPECT_EQ(sequence_problem(keys), "a sequence needs at least two keys, not 1");
    keys.push_back({1.0, Orientation()});
    EXPECT_EQ(sequence_problem(keys), "");
    keys.push_back({1.0, Orientation()});
    EXPECT_EQ(sequence_problem(keys),
              "key 2: its time is not after key 1's (times must increase strictly)");
    keys.back().time = 0.5;
    EXPECT_EQ(sequence_problem(keys),
              "key 2: its time is not after key 1's (times must increase strictly)");
    keys.back().time = std::nan("");
    EXPECT_EQ(sequence_problem(keys), "key 2: its time is not a finite number");
    keys.back().time = std::numeric_limits<double>::infinity();
    EXPECT_EQ(sequence_problem(keys), "key 2: its time is not a finite number");
    keys.back().time = 1.0 + 1e-15;
    EXPECT_EQ(sequence_problem(keys),
              "key 2: its time is too close to key 1's to tell the segment apart");
}

TEST(SequenceIds, EveryMethodAndCurveReadsBack) {
    for (const SequenceMethod m : every_method()) {
        const auto back = parse_sequence_method(sequence_method_id(m));
        ASSERT_TRUE(back) << sequence_method_id(m);
        EXPECT_EQ(*back, m);
    }
    EXPECT_FALSE(parse_sequence_method("catmull-rom"));
}

TEST(SequenceSegments, KeysBelongToTheSegmentTheyStart) {
    Random rng(1);
    const Sequence s(random_keys(rng, 4, false, 10.0));
    const auto& k = s.keys();
    EXPECT_EQ(s.segment_at(k[0].time), 0u);
    EXPECT_EQ(s.segment_at(k[1].time), 1u);
    EXPECT_EQ(s.segment_at(std::nextafter(k[1].time, 0.0)), 0u);
    EXPECT_EQ(s.segment_at(k[3].time), 2u);  // the last key ends the last segment
    EXPECT_EQ(s.segment_at(k[3].time + 5), 2u);
    EXPECT_EQ(s.segment_at(k[0].time - 5), 0u);
    EXPECT_DOUBLE_EQ(s.sample(kSlerp, k[3].time).u, 1.0);
}

// Every curve passes through every key, from either side, in unit
// quaternions; seeded random sequences of 2 to 7 keys, uneven times.
TEST(SequenceProperties, EveryCurvePassesThroughItsKeysWithUnitQuaternions) {
    Random rng(20261218);
    int checked = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const int n = rng.integer(2, 7);
        const auto keys = random_keys(rng, n, trial % 2 == 0);
        const Sequence s(keys, {rng.order(), QuatPath::Shortest});
        for (const SequenceMethod m : every_method()) {
            if (m == SequenceMethod{Curve::Piecewise, Method::MatrixLerp})
                continue;  // not a rotation between keys
            for (int i = 0; i < n; ++i) {
                const SequenceSample at = s.sample(m, keys[i].time);
                ASSERT_TRUE(SameRotation(at.result.quat, keys[i].key.quat(), 1e-12))
                    << sequence_method_id(m) << " key " << i << " of " << n;
                if (i > 0 && m.curve != Curve::GltfStep) {
                    const SequenceSample before = s.sample_segment(m, i - 1, 1.0);
                    ASSERT_TRUE(SameRotation(before.result.quat, keys[i].key.quat(), 1e-12))
                        << sequence_method_id(m) << " end of segment " << i - 1;
                }
            }
            for (int j = 0; j < 5; ++j) {
                const SequenceSample x = s.sample(m, rng.uniform(s.start_time(), s.end_time()));
                ASSERT_NEAR(norm(x.result.quat), 1.0, 1e-14) << sequence_method_id(m);
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 10000);
}

// Two keys: the piecewise methods are the two-key methods, and the smooth
// quaternion curves and glTF LINEAR reduce to slerp.
TEST(SequenceProperties, TwoKeysGiveTheTwoKeyMethods) {
    Random rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const Orientation k0 = rng.key(), k1 = rng.key();
        const InterpolationOptions options{rng.order(),
                                           trial % 3 == 0 ? QuatPath::LongWay : QuatPath::Shortest};
        const Sequence s({{2.0, k0}, {5.0, k1}}, options);
        for (double u : {0.0, 0.1, 0.5, 0.77, 1.0}) {
            for (Method m : kAllMethods) {
                const Interpolated a = interpolate(m, k0, k1, u, options);
                const Interpolated b = s.sample({Curve::Piecewise, m}, 2.0 + 3.0 * u).result;
                ASSERT_TRUE(test::MatNear(a.matrix, b.matrix, 1e-14)) << method_id(m) << " u " << u;
            }
            const Quat slerped = interpolate(Method::Slerp, k0, k1, u, options).quat;
            for (const SequenceMethod m : {kBezier, kSquad, kSpline}) {
                if (m == kSpline && options.path == QuatPath::LongWay)
                    continue;  // the spline has no long way
                ASSERT_TRUE(SameRotation(s.sample(m, 2.0 + 3.0 * u).result.quat, slerped, 1e-9))
                    << sequence_method_id(m) << " u " << u << " trial " << trial;
            }
            if (options.path == QuatPath::Shortest) {
                ASSERT_TRUE(SameRotation(s.sample({Curve::GltfLinear}, 2.0 + 3.0 * u).result.quat,
                                         slerped, 1e-12));
            }
        }
    }
}

// Piecewise slerp's angular velocity: analytic, constant on a segment, equal
// to differences of the curve; and it jumps at an interior key.
TEST(SequenceProperties, PiecewiseSlerpTurnsAtAConstantRateAndJumpsAtKeys) {
    Random rng(11);
    int jumps = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const auto keys = random_keys(rng, 3, false);
        const Sequence s(keys);
        const SequenceSample a =
            s.sample(kSlerp, keys[0].time + 0.3 * (keys[1].time - keys[0].time));
        EXPECT_EQ(a.derivative, Derivative::Analytic);
        // Differences of the same curve, by the nlerp-free route of a piecewise
        // method that is sampled numerically (slerp through interpolate()).
        const double h = 1e-6, t = a.time;
        const Quat qp = s.sample(kSlerp, t + h).result.quat,
                   qm = s.sample(kSlerp, t - h).result.quat;
        const Quat dq = (1.0 / (2 * h)) * (qp - (dot(qm, qp) < 0 ? -1.0 : 1.0) * qm);
        const Vec3 numeric = 2.0 * (dq * conjugate(a.result.quat)).vector();
        ASSERT_LT(relative_difference(a.angular_velocity, numeric), 1e-7);
        EXPECT_TRUE(VecNear(a.angular_acceleration, {0, 0, 0}, 0));
        const Vec3 left = s.sample_segment(kSlerp, 0, 1.0).angular_velocity;
        const Vec3 right = s.sample_segment(kSlerp, 1, 0.0).angular_velocity;
        if (relative_difference(left, right) > 1e-3) ++jumps;
    }
    EXPECT_EQ(jumps, 200);  // the kink: every random sequence shows it
}

// bezier-slerp and squad on evenly spaced keys: C1 at interior keys.
TEST(SequenceProperties, BezierSlerpAndSquadAreC1OnEvenlySpacedKeys) {
    Random rng(12);
    for (int trial = 0; trial < 300; ++trial) {
        const int n = rng.integer(3, 6);
        const Sequence s(random_keys(rng, n, true));
        for (const SequenceMethod m : {kBezier, kSquad}) {
            for (int i = 1; i + 1 < n; ++i) {
                const Vec3 left =
                    s.sample_segment(m, static_cast<std::size_t>(i - 1), 1.0).angular_velocity;
                const Vec3 right =
                    s.sample_segment(m, static_cast<std::size_t>(i), 0.0).angular_velocity;
                ASSERT_LT(relative_difference(left, right), 1e-9)
                    << sequence_method_id(m) << " key " << i << "\n left " << test::str(left)
                    << "\n right " << test::str(right);
            }
        }
    }
}

// With uneven spacing the tangent's direction is continuous and its length
// jumps with the ratio of the durations (G1).
TEST(SequenceProperties, BezierSlerpAndSquadAreG1OnUnevenKeys) {
    Random rng(13);
    for (int trial = 0; trial < 300; ++trial) {
        const auto keys = random_keys(rng, 3, false);
        const Sequence s(keys);
        const double ratio = (keys[2].time - keys[1].time) / (keys[1].time - keys[0].time);
        for (const SequenceMethod m : {kBezier, kSquad}) {
            const Vec3 left = s.sample_segment(m, 0, 1.0).angular_velocity;
            const Vec3 right = s.sample_segment(m, 1, 0.0).angular_velocity;
            ASSERT_LT(relative_difference(left, ratio * right), 1e-9) << sequence_method_id(m);
        }
    }
}

// rotation-spline: angular rate and acceleration continuous at every
// interior key on any spacing; the analytic derivatives agree with
// differences of the curve; the end rates are the end segments' rotation
// vectors over their durations.
TEST(SequenceProperties, RotationSplineIsC2OnAnySpacing) {
    Random rng(14);
    for (int trial = 0; trial < 300; ++trial) {
        const int n = rng.integer(3, 8);
        const auto keys = random_keys(rng, n, trial % 2 == 0);
        const Sequence s(keys);
        EXPECT_LT(s.spline_iterations(), 20);
        for (int i = 1; i + 1 < n; ++i) {
            const SequenceSample left =
                s.sample_segment(kSpline, static_cast<std::size_t>(i - 1), 1.0);
            const SequenceSample right =
                s.sample_segment(kSpline, static_cast<std::size_t>(i), 0.0);
            ASSERT_LT(relative_difference(left.angular_velocity, right.angular_velocity), 1e-12)
                << "key " << i;
            ASSERT_LT(relative_difference(left.angular_acceleration, right.angular_acceleration),
                      1e-9)
                << "key " << i << " of " << n << "\n left " << test::str(left.angular_acceleration)
                << "\n right " << test::str(right.angular_acceleration);
        }
        // Against central differences of the curve itself (a different route:
        // quaternions, not the J_r algebra).
        const double t = rng.uniform(s.start_time(), s.end_time());
        const SequenceSample x = s.sample(kSpline, t);
        const std::size_t seg = x.segment;
        const double h = 1e-4;
        const double duration = keys[seg + 1].time - keys[seg].time;
        const auto q_at = [&](double dt) {
            const Quat q = s.sample_segment(kSpline, seg, x.u + dt / duration).result.quat;
            return dot(q, x.result.quat) < 0 ? -q : q;
        };
        if (x.u < 1e-3 || x.u > 1 - 1e-3) continue;  // sample_segment clamps u to [0, 1]
        const Quat d1 = (1.0 / (2 * h)) * (q_at(h) - q_at(-h));
        const Quat d2 = (1.0 / (h * h)) * (q_at(h) - 2.0 * x.result.quat + q_at(-h));
        ASSERT_LT(
            relative_difference(x.angular_velocity, 2.0 * (d1 * conjugate(x.result.quat)).vector()),
            1e-6);
        ASSERT_LT(relative_difference(x.angular_acceleration,
                                      2.0 * (d2 * conjugate(x.result.quat)).vector()),
                  1e-5);
        // End rates (SPEC section 9), in the world frame.
        const Vec3 first = s.sample(kSpline, keys[0].time).angular_velocity;
        const Quat q01 = s.quats()[1] * conjugate(s.quats()[0]);
        const Vec3 world_rv =
            2.0 * std::atan2(length(q01.vector()), q01.w) / length(q01.vector()) * q01.vector();
        ASSERT_LT(relative_difference(first, (1.0 / (keys[1].time - keys[0].time)) * world_rv),
                  1e-12);
    }
}

// The piecewise methods' angular velocity jumps at keys: the test that shows
// what rotation-spline removes, on the same sequence.
TEST(SequenceProperties, TheCornerOfPiecewiseSlerpIsWhatTheSplineRemoves) {
    Random rng(15);
    const auto keys = random_keys(rng, 4, false);
    const Sequence s(keys);
    const double slerp_jump = length(s.sample_segment(kSlerp, 0, 1.0).angular_velocity -
                                     s.sample_segment(kSlerp, 1, 0.0).angular_velocity);
    const double spline_jump = length(s.sample_segment(kSpline, 0, 1.0).angular_velocity -
                                      s.sample_segment(kSpline, 1, 0.0).angular_velocity);
    EXPECT_GT(slerp_jump, 0.05);
    EXPECT_LT(spline_jump, 1e-12);
}

TEST(SequenceProperties, SamplingDoesNotDependOnWhereTheTimesStart) {
    Random rng(16);
    for (int trial = 0; trial < 100; ++trial) {
        Random copy = rng;
        const auto a = random_keys(rng, 5, false, 0.0);
        const auto b = random_keys(copy, 5, false, 1000.0);
        const Sequence sa(a), sb(b);
        for (const SequenceMethod m : every_method()) {
            for (double f : {0.0, 0.13, 0.5, 0.81, 1.0}) {
                const SequenceSample x =
                    sa.sample(m, sa.start_time() + f * (sa.end_time() - sa.start_time()));
                const SequenceSample y =
                    sb.sample(m, sb.start_time() + f * (sb.end_time() - sb.start_time()));
                ASSERT_EQ(x.segment, y.segment) << sequence_method_id(m);
                // 1000 + t keeps about 13 of t's 16 digits.
                ASSERT_TRUE(test::MatNear(x.result.matrix, y.result.matrix, 1e-10))
                    << sequence_method_id(m);
                ASSERT_LT(relative_difference(x.angular_velocity, y.angular_velocity), 1e-6)
                    << sequence_method_id(m);
            }
        }
    }
}

// The long way: every segment of the quaternion curves turns more than half a
// turn, as two-key slerp does with --long-way; rotation-spline, defined on
// matrices, is the same curve either way.
TEST(SequenceProperties, TheLongWayTurnsEverySegmentTheLongWay) {
    Random rng(17);
    const auto keys = random_keys(rng, 4, true);
    const Sequence s(keys, {AxisOrder::xyz(), QuatPath::LongWay});
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
        EXPECT_LT(dot(s.quats()[i], s.quats()[i + 1]), 0.0);
        const double angle = length(s.sample_segment(kSlerp, i, 0.5).angular_velocity) *
                             (keys[i + 1].time - keys[i].time);
        EXPECT_GT(angle, std::numbers::pi) << "segment " << i;
        for (const SequenceMethod m : {kBezier, kSquad}) {
            const double turned = length(s.sample_segment(m, i, 0.5).angular_velocity) *
                                  (keys[i + 1].time - keys[i].time);
            EXPECT_GT(turned, 0.5 * std::numbers::pi) << sequence_method_id(m) << " segment " << i;
        }
    }
    const Sequence shortest(keys);
    for (double f : {0.1, 0.4, 0.77}) {
        const double t = keys.front().time + f * (keys.back().time - keys.front().time);
        EXPECT_TRUE(SameRotation(s.sample(kSpline, t).result.quat,
                                 shortest.sample(kSpline, t).result.quat, 1e-14));
    }
}

// The long way between equal keys is a full turn about the first key's
// local x axis (docs/conventions.md): piecewise slerp turns at 2 pi per
// segment's duration there, not 0.
TEST(SequenceProperties, TheLongWayBetweenEqualKeysIsAFullTurn) {
    const Quat q = to_quat(AxisAngle{normalized(Vec3{1, 2, 3}), Degrees(40.0)});
    const Sequence s({{0.0, Orientation(q)},
                      {2.0, Orientation(q)},
                      {3.0, Orientation(to_quat(AxisAngle{{0, 1, 0}, Degrees(30.0)}))}},
                     {AxisOrder::xyz(), QuatPath::LongWay});
    const SequenceSample x = s.sample(kSlerp, 0.7);
    EXPECT_TRUE(VecNear(x.angular_velocity, std::numbers::pi * rotate(q, {1, 0, 0}), 1e-9))
        << test::str(x.angular_velocity);
}

// fixed-catmull-rom interpolates the unwrapped fixed angles: a key at 170
// degrees and the next at -170 go 20 degrees through 180, not 340 back.
TEST(SequenceCatmullRom, UnwrapsAnglesAndUsesCatmullRomTangents) {
    const auto fixed = [](double a, double b, double c) {
        return Orientation(FixedAngles{AxisOrder::xyz(), Degrees(a), Degrees(b), Degrees(c)});
    };
    const Sequence s({{0.0, fixed(0, 0, 150)},
                      {1.0, fixed(0, 0, 170)},
                      {2.0, fixed(0, 0, -170)},
                      {4.0, fixed(0, 0, -120)}});
    // Midway through the middle segment the z angle is near 180, not near 0.
    const Quat mid = s.sample(kCatmullRom, 1.5).result.quat;
    const FixedAngles f = fixed_from_matrix(to_matrix(mid), AxisOrder::xyz());
    EXPECT_GT(std::fabs(Degrees(f.c).value), 175.0);
    // The tangent at key 1 is (a2 - a0) / (t2 - t0) = (190 - 150) / 2 deg/s
    // about z: the angular velocity there (a pure z turn).
    const Vec3 w = s.sample(kCatmullRom, 1.0).angular_velocity;
    EXPECT_TRUE(VecNear(w, {0, 0, Radians(Degrees(20.0)).value}, 1e-8)) << test::str(w);
    // The end tangent is one-sided: (a3 - a2) / (t3 - t2) = 50 / 2 deg/s.
    const Vec3 end = s.sample(kCatmullRom, 4.0).angular_velocity;
    EXPECT_TRUE(VecNear(end, {0, 0, Radians(Degrees(25.0)).value}, 1e-7)) << test::str(end);
}

// glTF 2.0's samplers (Appendix C): STEP holds each key's value; LINEAR is
// slerp; CUBICSPLINE is Hermite on the stored values with tangents times
// the duration, normalised.
TEST(SequenceGltf, SamplersFollowTheGltfSpecification) {
    const Quat q0 = to_quat(AxisAngle{{0, 1, 0}, Degrees(10.0)}),
               q1 = to_quat(AxisAngle{{0, 1, 0}, Degrees(70.0)}),
               q2 = to_quat(AxisAngle{{1, 0, 0}, Degrees(40.0)});
    std::vector<CubicTangents> tangents(3);
    tangents[0].out = {0.0, 0.1, 0.2, 0.0};
    tangents[1].in = {0.0, 0.0, 0.3, 0.1};
    const Sequence s({{1.0, Orientation(q0)}, {3.0, Orientation(q1)}, {4.0, Orientation(q2)}}, {},
                     tangents);
    EXPECT_TRUE(SameRotation(s.sample({Curve::GltfStep}, 2.9).result.quat, q0, 1e-15));
    EXPECT_TRUE(SameRotation(s.sample({Curve::GltfStep}, 3.0).result.quat, q1, 1e-15));
    EXPECT_TRUE(SameRotation(s.sample({Curve::GltfStep}, 4.0).result.quat, q2, 1e-15));
    EXPECT_TRUE(VecNear(s.sample({Curve::GltfStep}, 2.0).angular_velocity, {0, 0, 0}, 0));
    EXPECT_TRUE(
        SameRotation(s.sample({Curve::GltfLinear}, 2.0).result.quat, slerp(q0, q1, 0.5), 1e-15));
    // CUBICSPLINE at u = 0.25 of the first segment, by hand.
    const double u = 0.25, h = 2.0;
    const Quat v = (2 * u * u * u - 3 * u * u + 1) * q0 +
                   ((u * u * u - 2 * u * u + u) * h) * tangents[0].out +
                   (-2 * u * u * u + 3 * u * u) * q1 + ((u * u * u - u * u) * h) * tangents[1].in;
    EXPECT_TRUE(
        SameRotation(s.sample({Curve::GltfCubicSpline}, 1.5).result.quat, normalized(v), 1e-15));
    // At a key, d/dt of the normalised curve is the out-tangent less its part
    // along the key: w = 2 (out - (q0 . out) q0) q0*.
    const Quat out = tangents[0].out;
    const Vec3 w = 2.0 * ((out - dot(q0, out) * q0) * conjugate(q0)).vector();
    EXPECT_LT(relative_difference(s.sample({Curve::GltfCubicSpline}, 1.0).angular_velocity, w),
              1e-8);
}

}  // namespace
}  // namespace attitude
