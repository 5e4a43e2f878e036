#include "math/interpolate.hpp"

#include <cmath>
#include <numbers>

#include "math/orthonormalize.hpp"

namespace attitude {

std::string_view method_id(Method m) {
    switch (m) {
        case Method::MatrixLerp:
            return "matrix";
        case Method::FixedLerp:
            return "fixed";
        case Method::AxisAngleLerp:
            return "axis-angle";
        case Method::Slerp:
            return "slerp";
        case Method::ExpMapLerp:
            return "expmap";
        case Method::MatrixLerpOrtho:
            return "matrix-ortho";
        case Method::EulerLerp:
            return "euler";
        case Method::Nlerp:
            return "nlerp";
    }
    return "?";
}

std::optional<Method> parse_method(std::string_view id) {
    for (Method m : kAllMethods)
        if (method_id(m) == id) return m;
    return std::nullopt;
}

namespace {
double lerp(double a, double b, double t) {
    return (1.0 - t) * a + t * b;
}
Radians lerp(Radians a, Radians b, double t) {
    return Radians(lerp(a.value, b.value, t));
}

// Below this sin(Omega) slerp's quotient loses its digits (docs/conventions.md).
constexpr double kSlerpEpsilon = 1e-9;
// Axes closer than this are parallel (or antiparallel) for axis-angle lerp.
constexpr double kAxisEpsilon = 1e-12;

// Picks the sign of q1 for the requested path: the shorter arc has q0 . q1 >= 0.
Quat oriented(Quat q0, Quat q1, QuatPath path) {
    const double d = dot(q0, q1);
    if (path == QuatPath::Shortest ? d < 0 : d > 0) return -q1;
    return q1;
}

// A full turn about q0's local x axis: the long way between equal rotations has
// no other defined plane.
Quat full_turn(Quat q0, double t) {
    const Quat p = q0 * Quat::pure({1, 0, 0});
    return std::cos(std::numbers::pi * t) * q0 + std::sin(std::numbers::pi * t) * p;
}

Quat slerp_oriented(Quat q0, Quat q1, double t) {
    // Omega is the angle between q0 and q1 on the unit sphere in 4D; half the
    // angle of the rotation between them.
    // acos of the dot product is accurate away from +-1 (its error grows as
    // 1 / sqrt(1 - d^2)); near there the half-chord form keeps every digit.
    const double d = dot(q0, q1);
    const double omega =
        std::fabs(d) < 0.9 ? std::acos(d) : 2.0 * std::atan2(norm(q1 - q0), norm(q1 + q0));
    const double s = std::sin(omega);
    if (s < kSlerpEpsilon) {
        if (dot(q0, q1) > 0) return normalized((1.0 - t) * q0 + t * q1);
        return full_turn(q0, t);
    }
    return (std::sin((1.0 - t) * omega) / s) * q0 + (std::sin(t * omega) / s) * q1;
}

Quat nlerp_oriented(Quat q0, Quat q1, double t) {
    const Quat q = (1.0 - t) * q0 + t * q1;
    const double n = norm(q);
    if (n < kSlerpEpsilon) return full_turn(q0, t);
    return (1.0 / n) * q;
}
}  // namespace

Mat3 matrix_lerp(const Mat3& m0, const Mat3& m1, double t) {
    return (1.0 - t) * m0 + t * m1;
}

FixedAngles fixed_lerp(const FixedAngles& k0, const FixedAngles& k1, double t) {
    return {k0.order, lerp(k0.a, k1.a, t), lerp(k0.b, k1.b, t), lerp(k0.c, k1.c, t)};
}

EulerAngles euler_lerp(const EulerAngles& k0, const EulerAngles& k1, double t) {
    return {k0.order, lerp(k0.a, k1.a, t), lerp(k0.b, k1.b, t), lerp(k0.c, k1.c, t)};
}

AxisAngle axis_angle_lerp(const AxisAngle& k0, const AxisAngle& k1, double t) {
    Vec3 a0 = normalized(k0.axis), a1 = normalized(k1.axis);
    double theta0 = k0.angle.value, theta1 = k1.angle.value;
    // A zero angle leaves the axis meaningless: borrow the other key's.
    if (theta0 == 0.0 && theta1 != 0.0) a0 = a1;
    if (theta1 == 0.0) a1 = a0;
    const double alpha = std::atan2(length(cross(a0, a1)), dot(a0, a1));
    Vec3 axis = a0;
    if (std::numbers::pi - alpha < kAxisEpsilon) {
        // (A1, theta1) is (A0, -theta1): turn about A0 throughout.
        theta1 = -theta1;
    } else if (alpha >= kAxisEpsilon) {
        // A0 rotated toward A1 about A0 x A1 by t alpha: the great circle
        // between them, written as slerp of the two unit vectors (Figure 2.22).
        const double s = std::sin(alpha);
        axis = (std::sin((1.0 - t) * alpha) / s) * a0 + (std::sin(t * alpha) / s) * a1;
    }
    return {axis, Radians(lerp(theta0, theta1, t))};
}

ExpMap expmap_lerp(const ExpMap& k0, const ExpMap& k1, double t) {
    return {lerp(k0.v, k1.v, t)};
}

Quat slerp_as_given(Quat q0, Quat q1, double t) {
    return slerp_oriented(q0, q1, t);
}
Quat slerp(Quat q0, Quat q1, double t) {
    return slerp_oriented(q0, oriented(q0, q1, QuatPath::Shortest), t);
}
Quat slerp_long_way(Quat q0, Quat q1, double t) {
    return slerp_oriented(q0, oriented(q0, q1, QuatPath::LongWay), t);
}
Quat nlerp(Quat q0, Quat q1, double t) {
    return nlerp_oriented(q0, oriented(q0, q1, QuatPath::Shortest), t);
}
Quat nlerp_long_way(Quat q0, Quat q1, double t) {
    return nlerp_oriented(q0, oriented(q0, q1, QuatPath::LongWay), t);
}

Interpolated interpolate(Method method, const Orientation& k0, const Orientation& k1, double t,
                         const InterpolationOptions& options) {
    const auto rotation = [](const Mat3& m) { return Interpolated{m, quat_from_matrix(m), true}; };
    switch (method) {
        case Method::MatrixLerp: {
            const Mat3 m = matrix_lerp(k0.matrix(), k1.matrix(), t);
            const NearestRotation nearest = nearest_rotation(m);
            return {m, nearest.quat, nearest.unique};
        }
        case Method::FixedLerp:
            return rotation(
                to_matrix(fixed_lerp(k0.fixed(options.order), k1.fixed(options.order), t)));
        case Method::EulerLerp:
            return rotation(
                to_matrix(euler_lerp(k0.euler(options.order), k1.euler(options.order), t)));
        case Method::AxisAngleLerp:
            return rotation(to_matrix(axis_angle_lerp(k0.axis_angle(), k1.axis_angle(), t)));
        case Method::ExpMapLerp:
            return rotation(to_matrix(expmap_lerp(k0.exp_map(), k1.exp_map(), t)));
        case Method::Slerp: {
            const Quat q = options.path == QuatPath::Shortest
                               ? slerp(k0.quat(), k1.quat(), t)
                               : slerp_long_way(k0.quat(), k1.quat(), t);
            return {to_matrix(q), q, true};
        }
        case Method::Nlerp: {
            const Quat q = options.path == QuatPath::Shortest
                               ? nlerp(k0.quat(), k1.quat(), t)
                               : nlerp_long_way(k0.quat(), k1.quat(), t);
            return {to_matrix(q), q, true};
        }
        case Method::MatrixLerpOrtho: {
            const Mat3 m = matrix_lerp(k0.matrix(), k1.matrix(), t);
            if (const auto r = orthonormalized_cross(m)) return rotation(*r);
            return rotation(to_matrix(nearest_rotation(m).quat));
        }
    }
    return rotation(Mat3::identity());
}

}  // namespace attitude
