// Quaternions [s, (x, y, z)], written w, x, y, z at every interface (SPEC
// section 1), and the chapter's algebra on them (section 2.2.4).
#pragma once

#include <cmath>

#include "math/angle.hpp"
#include "math/vec.hpp"

namespace attitude {

struct Quat {
    double w = 1, x = 0, y = 0, z = 0;

    static constexpr Quat identity() { return {1, 0, 0, 0}; }
    // The quaternion [0, v] that stands for a point or vector (Eq 2.31).
    static constexpr Quat pure(Vec3 v) { return {0, v.x, v.y, v.z}; }

    constexpr Vec3 vector() const { return {x, y, z}; }
    constexpr double operator[](int i) const {
        return i == 0 ? w : (i == 1 ? x : (i == 2 ? y : z));
    }

    friend constexpr Quat operator+(Quat a, Quat b) {
        return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
    }
    friend constexpr Quat operator-(Quat a, Quat b) {
        return {a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z};
    }
    friend constexpr Quat operator-(Quat a) { return {-a.w, -a.x, -a.y, -a.z}; }
    friend constexpr Quat operator*(double s, Quat a) {
        return {s * a.w, s * a.x, s * a.y, s * a.z};
    }

    // Eq 2.24: [s1, v1][s2, v2] = [s1 s2 - v1.v2, s1 v2 + s2 v1 + v1 x v2].
    // Associative, not commutative.
    friend constexpr Quat operator*(Quat a, Quat b) {
        const Vec3 va = a.vector(), vb = b.vector();
        const Vec3 v = a.w * vb + b.w * va + cross(va, vb);
        return {a.w * b.w - dot(va, vb), v.x, v.y, v.z};
    }
    friend constexpr bool operator==(Quat, Quat) = default;
};

constexpr double dot(Quat a, Quat b) {
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
inline double norm(Quat q) {
    return std::sqrt(dot(q, q));
}
constexpr Quat conjugate(Quat q) {
    return {q.w, -q.x, -q.y, -q.z};
}

// Eq 2.27: q^-1 = [s, -v] / ‖q‖². Caller guarantees q != 0.
constexpr Quat inverted(Quat q) {
    return (1.0 / dot(q, q)) * conjugate(q);
}

// Eq 2.28. Caller guarantees q != 0.
inline Quat normalized(Quat q) {
    return (1.0 / norm(q)) * q;
}

// Eq 2.31: Rot_q(v) = q [0, v] q^-1. Any non-zero scalar multiple of q gives the
// same result because the magnitude divides out.
constexpr Vec3 rotate(Quat q, Vec3 v) {
    return (q * Quat::pure(v) * inverted(q)).vector();
}

// Eq 2.32: rotating by p, then by q, is rotating by the product qp.
constexpr Quat then(Quat first, Quat second) {
    return second * first;
}

// q and -q are the same rotation (Eq 2.30); this picks the one with w >= 0, and
// for w == 0 the one whose first non-zero vector component is positive, so that
// every rotation has exactly one canonical quaternion (docs/conventions.md).
constexpr Quat canonical(Quat q) {
    if (q.w > 0) return q;
    if (q.w < 0) return -q;
    if (q.x != 0) return q.x > 0 ? q : -q;
    if (q.y != 0) return q.y > 0 ? q : -q;
    return q.z >= 0 ? q : -q;
}

// The angle of the rotation that takes a to b, in [0, pi]. On the unit sphere
// in 4D, a and b are half that angle apart, and atan2 of the half-chord and
// half-sum gives a quarter of it, accurately near 0 and near pi, where acos of
// the dot product loses half the digits.
inline Radians rotation_angle_between(Quat a, Quat b) {
    if (dot(a, b) < 0) b = -b;
    return Radians(4.0 * std::atan2(norm(a - b), norm(a + b)));
}

inline bool is_finite(Quat q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

}  // namespace attitude
