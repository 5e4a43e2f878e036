// Small fixed-size vectors. Templated on the scalar so that the round-off
// experiment (chapter section 2.1.8) can run the very same code in float and in
// double; everything else uses the double aliases.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

namespace attitude {

template <class T>
struct Vec3T {
    T x{}, y{}, z{};

    constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

    friend constexpr Vec3T operator+(Vec3T a, Vec3T b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend constexpr Vec3T operator-(Vec3T a, Vec3T b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend constexpr Vec3T operator-(Vec3T a) { return {-a.x, -a.y, -a.z}; }
    friend constexpr Vec3T operator*(T s, Vec3T a) { return {s * a.x, s * a.y, s * a.z}; }
    friend constexpr Vec3T operator*(Vec3T a, T s) { return {s * a.x, s * a.y, s * a.z}; }
    friend constexpr Vec3T operator/(Vec3T a, T s) { return {a.x / s, a.y / s, a.z / s}; }
    constexpr Vec3T& operator+=(Vec3T b) { return *this = *this + b; }
    friend constexpr bool operator==(Vec3T, Vec3T) = default;
};

template <class T>
struct Vec4T {
    T x{}, y{}, z{}, w{};

    constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
    constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
    constexpr Vec3T<T> xyz() const { return {x, y, z}; }
    friend constexpr bool operator==(Vec4T, Vec4T) = default;
};

using Vec3 = Vec3T<double>;
using Vec4 = Vec4T<double>;

template <class T>
constexpr T dot(Vec3T<T> a, Vec3T<T> b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T>
constexpr Vec3T<T> cross(Vec3T<T> a, Vec3T<T> b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// hypot-free on purpose: for the lengths here (unit-ish vectors, world
// coordinates) overflow is not a concern and sqrt of the sum is faster.
template <class T>
T length(Vec3T<T> a) {
    return std::sqrt(dot(a, a));
}

// Returns a / |a|; the caller checks the length first where it can be zero.
template <class T>
Vec3T<T> normalized(Vec3T<T> a) {
    return (T(1) / length(a)) * a;
}

// a / |a| for any finite non-zero a: dividing by the largest component first
// keeps |a|² from overflowing (components near 1e200) or underflowing (near
// 1e-200). Empty for zero or non-finite input.
template <class T>
std::optional<Vec3T<T>> unit_vector(Vec3T<T> a) {
    const T m = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)});
    if (!(m > T(0)) || !std::isfinite(m)) return std::nullopt;
    // Divide, not multiply by 1 / m: for a subnormal m that reciprocal is inf.
    return normalized(a / m);
}

template <class T>
bool is_finite(Vec3T<T> a) {
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

template <class T>
constexpr Vec3T<T> lerp(Vec3T<T> a, Vec3T<T> b, T t) {
    return (T(1) - t) * a + t * b;
}

}  // namespace attitude
