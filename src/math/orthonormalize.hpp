// Restoring a rigid transform whose 3x3 part has drifted (chapter section
// 2.1.8, "Orthonormalization").
#pragma once

#include <cmath>
#include <optional>

#include "math/mat.hpp"

namespace attitude {

// The chapter's cross-product method on the columns (the images of the x, y and
// z axes): c0' = c0/|c0|, c2' = c0' x c1 normalised, c1' = c2' x c0'. The result
// is a rotation near the input, not the nearest one: the error is moved into the
// later columns. Empty when c0 or c0' x c1 is shorter than epsilon.
//
// The chapter's wording takes the cross products as (second x first) and
// (third x first); the first of those flips the third axis and, through it, the
// second, giving a rotation 180 degrees away about the first axis. The order
// here is the one that returns the identity for the identity.
template <class T>
std::optional<Mat3T<T>> orthonormalized_cross(const Mat3T<T>& m, T epsilon = T(1e-9)) {
    const Vec3T<T> c0 = m.column(0), c1 = m.column(1);
    const T l0 = length(c0);
    if (!(l0 > epsilon)) return std::nullopt;
    const Vec3T<T> x = c0 / l0;
    const Vec3T<T> zr = cross(x, c1);
    const T lz = length(zr);
    if (!(lz > epsilon)) return std::nullopt;
    const Vec3T<T> z = zr / lz;
    return Mat3T<T>::from_columns(x, cross(z, x), z);
}

enum class GramSchmidt { Normalize, OrthogonalizeOnly };

// Gram-Schmidt on the columns in the order 0, 1, 2: each column loses its
// projections onto the ones before it. OrthogonalizeOnly skips the final
// normalisation, as the chapter suggests for a matrix known to hold a
// non-uniform scale applied before any rotation: the columns keep (nearly)
// their scale factors as lengths. A column that becomes zero stays zero.
template <class T>
Mat3T<T> gram_schmidt(const Mat3T<T>& m, GramSchmidt mode = GramSchmidt::Normalize) {
    Vec3T<T> c[3] = {m.column(0), m.column(1), m.column(2)};
    Vec3T<T> done[3];
    for (int k = 0; k < 3; ++k) {
        Vec3T<T> v = c[k];
        for (int j = 0; j < k; ++j) {
            const T dd = dot(done[j], done[j]);
            if (dd > T(0)) v = v - (dot(v, done[j]) / dd) * done[j];
        }
        done[k] = v;
    }
    if (mode == GramSchmidt::Normalize)
        for (auto& v : done)
            if (const T l = length(v); l > T(0)) v = v / l;
    return Mat3T<T>::from_columns(done[0], done[1], done[2]);
}

}  // namespace attitude
