#include "math/decompose.hpp"

#include <cmath>

#include "math/orthonormalize.hpp"

namespace attitude {

std::optional<AffineDecomposition> decompose_affine(const Mat4& m, AxisOrder order) {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (!std::isfinite(m(i, j))) return std::nullopt;
    if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1) return std::nullopt;

    AffineDecomposition d;
    d.translation = m.translation_part();
    const Mat3 a = m.upper3x3();
    for (int j = 0; j < 3; ++j) {
        d.scale[j] = length(a.column(j));
        if (!(d.scale[j] > 0)) return std::nullopt;
    }
    if (a.determinant() < 0) d.scale.z = -d.scale.z;
    const double smax =
        std::fmax(std::fabs(d.scale.x), std::fmax(std::fabs(d.scale.y), std::fabs(d.scale.z)));
    d.uniform_scale = std::fabs(d.scale.x - d.scale.y) <= 1e-9 * smax &&
                      std::fabs(d.scale.y - d.scale.z) <= 1e-9 * smax;

    const Mat3 r = Mat3::from_columns(a.column(0) / d.scale.x, a.column(1) / d.scale.y,
                                      a.column(2) / d.scale.z);
    d.shear_error = orthonormality_error(r);
    d.rotation = orthonormalized_cross(r).value_or(r);
    d.angles = fixed_from_matrix(d.rotation, order);
    return d;
}

Mat4 compose_affine(Vec3 translation, const Mat3& rotation, Vec3 scale) {
    Mat3 s = Mat3::identity();
    s(0, 0) = scale.x;
    s(1, 1) = scale.y;
    s(2, 2) = scale.z;
    return Mat4::affine(rotation * s, translation);
}

}  // namespace attitude
