// The orientation representations of the chapter's section 2.2 (SPEC section 3)
// and the conversions between them. Every conversion goes through a matrix or a
// quaternion; the choices made at the singular places (gimbal lock, angle 0 or
// 180 degrees, q versus -q) are listed in docs/conventions.md.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "math/angle.hpp"
#include "math/mat.hpp"
#include "math/quat.hpp"
#include "math/vec.hpp"

namespace attitude {

enum class Axis : std::uint8_t { X = 0, Y = 1, Z = 2 };

// The order of three rotations, first axes[0]. The twelve valid ones are the six
// with three different axes (Tait-Bryan) and the six whose first and last axes
// repeat (proper Euler); an axis never follows itself.
struct AxisOrder {
    std::array<Axis, 3> axes{Axis::X, Axis::Y, Axis::Z};

    static constexpr AxisOrder xyz() { return {}; }
    static std::optional<AxisOrder> parse(std::string_view name);  // "xyz", "zxz", ...
    static const std::array<AxisOrder, 12>& all();

    std::string name() const;
    constexpr bool repeats_first_axis() const { return axes[0] == axes[2]; }
    constexpr AxisOrder reversed() const { return {{axes[2], axes[1], axes[0]}}; }
    friend constexpr bool operator==(AxisOrder, AxisOrder) = default;
};

// Fixed angles: rotations about the fixed global axes, first a about
// order.axes[0], then b, then c. Fixed xyz (a, b, c) is Rz(c) Ry(b) Rx(a)
// (section 2.2.1: the matrices appear right to left).
struct FixedAngles {
    AxisOrder order;
    Radians a, b, c;
};

// Euler angles: the same rotations about the rotating local axes. Euler xyz
// (a, b, c) is Rx(a) Ry(b) Rz(c), which is fixed zyx (c, b, a) (Eq 2.23).
struct EulerAngles {
    AxisOrder order;
    Radians a, b, c;
};

// Rotation by angle about a unit axis, right-hand rule (section 2.2.3).
struct AxisAngle {
    Vec3 axis{1, 0, 0};
    Radians angle;
};

// The exponential map: the vector angle * axis, in radians (section 2.2.5).
struct ExpMap {
    Vec3 v;
};

// Eqs 2.13 to 2.15.
Mat3 rotation_about(Axis axis, Radians angle);

Mat3 to_matrix(const FixedAngles& f);
Mat3 to_matrix(const EulerAngles& e);
Mat3 to_matrix(const AxisAngle& aa);
Mat3 to_matrix(const ExpMap& e);
// For a unit quaternion; a non-unit one is normalised on the way (its scale
// divides out, as in Eq 2.31).
Mat3 to_matrix(Quat q);

// Eq 2.29: [cos(theta/2), sin(theta/2) A].
Quat to_quat(const AxisAngle& aa);
Quat to_quat(const ExpMap& e);
Quat to_quat(const FixedAngles& f);
Quat to_quat(const EulerAngles& e);

// Eq 2.23 both ways: Euler ORDER (a, b, c) is fixed reversed(ORDER) (c, b, a).
FixedAngles to_fixed(const EulerAngles& e);
EulerAngles to_euler(const FixedAngles& f);

// Shepperd's largest-component method, normalised, canonical sign. Robust for
// matrices slightly off orthonormal; see nearest_rotation for badly-off ones.
Quat quat_from_matrix(const Mat3& m);

// atan2 extraction in the principal ranges; at gimbal lock all of the rotation
// about the coinciding axes goes into a and c = 0.
FixedAngles fixed_from_matrix(const Mat3& m, AxisOrder order);
EulerAngles euler_from_matrix(const Mat3& m, AxisOrder order);

// Canonical axis-angle (theta in [0, pi]) and exponential map (|v| <= pi).
AxisAngle axis_angle_from_quat(Quat q);
ExpMap exp_from_quat(Quat q);

// An exponential map with |v| <= pi for the same rotation: whole turns along the
// vector's own axis are removed, which can flip its direction.
ExpMap reduced(const ExpMap& e);

// The matrix of direction cosines (Eqs 2.18 to 2.20): the nose (+z) along
// direction, the up (+y) in the plane of direction and up_hint. Columns are
// u = up_hint x d, v = d x u, w = d, normalised. Empty when the direction is
// zero or parallel to the hint.
std::optional<Mat3> look_rotation(Vec3 direction, Vec3 up_hint = {0, 1, 0});

// The rotation R that maximises trace(Rᵀ M), i.e. the rotation nearest M in the
// Frobenius norm, found as the top eigenvector of the symmetric 4x4 form of
// trace(R(q)ᵀ M) in q. When several rotations are equally near (M singular, for
// example halfway between +90 and -90 degrees about y), the one nearest the
// identity is returned and unique is false.
struct NearestRotation {
    Quat quat;  // canonical
    bool unique = true;
};
NearestRotation nearest_rotation(const Mat3& m);

// True when m is orthonormal with determinant +1 within tolerance (max element
// error of MᵀM - I, and of det - 1).
bool is_rotation(const Mat3& m, double tolerance = 1e-6);

}  // namespace attitude
