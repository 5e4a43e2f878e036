// 3x3 and 4x4 matrices for column vectors premultiplied, P' = M P (SPEC section
// 1). Storage is row-major, m[row][col], so that the code reads like the
// chapter's printed matrices; GPU upload transposes once (see to_column_major).
#pragma once

#include <array>
#include <cmath>

#include "math/vec.hpp"

namespace attitude {

template <class T>
struct Mat3T {
    std::array<std::array<T, 3>, 3> m{};

    static constexpr Mat3T identity() { return from_rows({1, 0, 0}, {0, 1, 0}, {0, 0, 1}); }
    static constexpr Mat3T from_rows(Vec3T<T> r0, Vec3T<T> r1, Vec3T<T> r2) {
        Mat3T a;
        for (int j = 0; j < 3; ++j) {
            a.m[0][j] = r0[j];
            a.m[1][j] = r1[j];
            a.m[2][j] = r2[j];
        }
        return a;
    }
    // The columns are the images of the unit x, y and z axes (Eq 2.19).
    static constexpr Mat3T from_columns(Vec3T<T> c0, Vec3T<T> c1, Vec3T<T> c2) {
        return from_rows(c0, c1, c2).transposed();
    }

    constexpr T operator()(int i, int j) const { return m[i][j]; }
    constexpr T& operator()(int i, int j) { return m[i][j]; }
    constexpr Vec3T<T> row(int i) const { return {m[i][0], m[i][1], m[i][2]}; }
    constexpr Vec3T<T> column(int j) const { return {m[0][j], m[1][j], m[2][j]}; }

    constexpr Mat3T transposed() const {
        Mat3T a;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                a.m[i][j] = m[j][i];
        return a;
    }
    constexpr T trace() const { return m[0][0] + m[1][1] + m[2][2]; }
    constexpr T determinant() const {
        return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
               m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    }

    friend constexpr Mat3T operator*(const Mat3T& a, const Mat3T& b) {
        Mat3T c;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                c.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
        return c;
    }
    friend constexpr Vec3T<T> operator*(const Mat3T& a, Vec3T<T> v) {
        return {dot(a.row(0), v), dot(a.row(1), v), dot(a.row(2), v)};
    }
    friend constexpr Mat3T operator+(const Mat3T& a, const Mat3T& b) {
        Mat3T c;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                c.m[i][j] = a.m[i][j] + b.m[i][j];
        return c;
    }
    friend constexpr Mat3T operator-(const Mat3T& a, const Mat3T& b) { return a + T(-1) * b; }
    friend constexpr Mat3T operator*(T s, const Mat3T& a) {
        Mat3T c;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                c.m[i][j] = s * a.m[i][j];
        return c;
    }
    friend constexpr bool operator==(const Mat3T&, const Mat3T&) = default;
};

template <class T>
struct Mat4T {
    std::array<std::array<T, 4>, 4> m{};

    static constexpr Mat4T identity() {
        Mat4T a;
        for (int i = 0; i < 4; ++i)
            a.m[i][i] = 1;
        return a;
    }
    // An affine transform: the 3x3 part, then the translation (Eq 2.9).
    static constexpr Mat4T affine(const Mat3T<T>& r, Vec3T<T> t = {}) {
        Mat4T a = identity();
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j)
                a.m[i][j] = r.m[i][j];
            a.m[i][3] = t[i];
        }
        return a;
    }
    // Eq 2.10.
    static constexpr Mat4T translation(Vec3T<T> t) { return affine(Mat3T<T>::identity(), t); }

    constexpr T operator()(int i, int j) const { return m[i][j]; }
    constexpr T& operator()(int i, int j) { return m[i][j]; }
    constexpr Mat3T<T> upper3x3() const {
        Mat3T<T> a;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                a.m[i][j] = m[i][j];
        return a;
    }
    constexpr Vec3T<T> translation_part() const { return {m[0][3], m[1][3], m[2][3]}; }

    constexpr Mat4T transposed() const {
        Mat4T a;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
                a.m[i][j] = m[j][i];
        return a;
    }
    // What glUniformMatrix4fv(..., GL_FALSE, ...) and a std140 mat4 expect.
    constexpr std::array<float, 16> to_column_major_float() const {
        std::array<float, 16> out{};
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
                out[static_cast<size_t>(j * 4 + i)] = static_cast<float>(m[i][j]);
        return out;
    }

    friend constexpr Mat4T operator*(const Mat4T& a, const Mat4T& b) {
        Mat4T c;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                T s{};
                for (int k = 0; k < 4; ++k)
                    s += a.m[i][k] * b.m[k][j];
                c.m[i][j] = s;
            }
        return c;
    }
    friend constexpr Vec4T<T> operator*(const Mat4T& a, Vec4T<T> v) {
        Vec4T<T> r;
        for (int i = 0; i < 4; ++i)
            r[i] = a.m[i][0] * v.x + a.m[i][1] * v.y + a.m[i][2] * v.z + a.m[i][3] * v.w;
        return r;
    }
    // A point (w = 1) through an affine transform.
    constexpr Vec3T<T> transform_point(Vec3T<T> p) const {
        return (*this * Vec4T<T>{p.x, p.y, p.z, 1}).xyz();
    }
    friend constexpr bool operator==(const Mat4T&, const Mat4T&) = default;
};

using Mat3 = Mat3T<double>;
using Mat4 = Mat4T<double>;

// The cofactor matrix: det(A) A^-T, columns c1 x c2, c2 x c0, c0 x c1. It
// takes normals through A (up to the determinant's factor) and stays finite
// when A is singular, where the inverse transpose does not exist.
template <class T>
constexpr Mat3T<T> cofactor(const Mat3T<T>& a) {
    const Vec3T<T> c0 = a.column(0), c1 = a.column(1), c2 = a.column(2);
    return Mat3T<T>::from_columns(cross(c1, c2), cross(c2, c0), cross(c0, c1));
}

template <class T>
T frobenius_norm(const Mat3T<T>& a) {
    T s{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            s += a.m[i][j] * a.m[i][j];
    return std::sqrt(s);
}

// ‖MᵀM − I‖_F: zero exactly for an orthogonal matrix (SPEC section 4).
template <class T>
T orthonormality_error(const Mat3T<T>& a) {
    return frobenius_norm(a.transposed() * a - Mat3T<T>::identity());
}

template <class T>
T max_abs_difference(const Mat3T<T>& a, const Mat3T<T>& b) {
    T d{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            d = std::fmax(d, std::fabs(a.m[i][j] - b.m[i][j]));
    return d;
}

template <class T>
bool is_finite(const Mat3T<T>& a) {
    for (const auto& r : a.m)
        for (T v : r)
            if (!std::isfinite(v)) return false;
    return true;
}

template <class To, class From>
constexpr Mat3T<To> cast(const Mat3T<From>& a) {
    Mat3T<To> b;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            b.m[i][j] = static_cast<To>(a.m[i][j]);
    return b;
}

}  // namespace attitude
