// The five interpolation methods of SPEC section 4, and three extras beside
// them. Each maps keys K0, K1 and t in [0, 1] to an orientation, and returns K0
// at t = 0 and K1 at t = 1. The primitives work on one representation; the
// interpolate() entry point takes authored keys and applies the rules of
// docs/conventions.md for which form of each key a method uses.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>

#include "math/orientation.hpp"

namespace attitude {

enum class Method {
    MatrixLerp,       // "matrix": element-wise, not a rotation in general
    FixedLerp,        // "fixed": the three fixed angles of one order
    AxisAngleLerp,    // "axis-angle": Figure 2.22
    Slerp,            // "slerp": Shoemake
    ExpMapLerp,       // "expmap": the vectors theta A
    MatrixLerpOrtho,  // "matrix-ortho" (extra): matrix lerp, then orthonormalised
    EulerLerp,        // "euler" (extra): the three Euler angles of one order
    Nlerp,            // "nlerp" (extra): normalised quaternion lerp
};

inline constexpr std::array<Method, 5> kFiveMethods = {Method::MatrixLerp, Method::FixedLerp,
                                                       Method::AxisAngleLerp, Method::Slerp,
                                                       Method::ExpMapLerp};
inline constexpr std::array<Method, 8> kAllMethods = {
    Method::MatrixLerp, Method::FixedLerp,       Method::AxisAngleLerp, Method::Slerp,
    Method::ExpMapLerp, Method::MatrixLerpOrtho, Method::EulerLerp,     Method::Nlerp};

std::string_view method_id(Method m);
std::optional<Method> parse_method(std::string_view id);

enum class QuatPath { Shortest, LongWay };

struct InterpolationOptions {
    AxisOrder order = AxisOrder::xyz();  // for FixedLerp and EulerLerp
    QuatPath path = QuatPath::Shortest;  // for Slerp and Nlerp
};

// What a method produced at one t.
struct Interpolated {
    Mat3 matrix;                          // the raw result; a rotation except for MatrixLerp
    Quat quat;                            // see docs/conventions.md, "Reported quantities"
    bool nearest_rotation_unique = true;  // MatrixLerp only
};

Interpolated interpolate(Method method, const Orientation& k0, const Orientation& k1, double t,
                         const InterpolationOptions& options = {});

// ---- primitives -----------------------------------------------------------

Mat3 matrix_lerp(const Mat3& m0, const Mat3& m1, double t);
FixedAngles fixed_lerp(const FixedAngles& k0, const FixedAngles& k1, double t);  // same order
EulerAngles euler_lerp(const EulerAngles& k0, const EulerAngles& k1, double t);  // same order
AxisAngle axis_angle_lerp(const AxisAngle& k0, const AxisAngle& k1, double t);
ExpMap expmap_lerp(const ExpMap& k0, const ExpMap& k1, double t);

// Shoemake's slerp along the shorter arc (q1 negated when q0 . q1 < 0), and
// along the longer one. Unit inputs; unit output.
Quat slerp(Quat q0, Quat q1, double t);
Quat slerp_long_way(Quat q0, Quat q1, double t);
// Slerp along the arc from q0 to q1 as their signs are, without choosing a
// path (the keyframe curves of SPEC section 9 take their signs from the
// sequence). Unit inputs; unit output.
Quat slerp_as_given(Quat q0, Quat q1, double t);
Quat nlerp(Quat q0, Quat q1, double t);
Quat nlerp_long_way(Quat q0, Quat q1, double t);

}  // namespace attitude
