// Taking a compound affine matrix apart (chapter section 2.1.6): translation,
// scale, and rotation as three angles in any order.
#pragma once

#include <optional>

#include "math/rotation.hpp"

namespace attitude {

struct AffineDecomposition {
    Vec3 translation;            // the last column (Eq 2.21)
    Vec3 scale;                  // per object axis, applied before the rotation
    bool uniform_scale = false;  // all three equal within 1e-9 relative
    Mat3 rotation;               // orthonormalised
    FixedAngles angles;          // rotation as fixed angles in the requested order
    // ‖RᵀR − I‖_F of the 3x3 part with the scale divided out, before
    // orthonormalising: zero for translate * rotate * scale, larger when the
    // matrix holds a shear (a scale after a rotation) that no
    // rotation-and-scale can represent.
    double shear_error = 0.0;
};

// M = T R S for column vectors: S (non-uniform scale) first, then R, then T.
// Then Mᵀ M has the squared scale factors on its diagonal, so the scale factors
// are the lengths of the columns of the 3x3 part. (The chapter says rows; rows
// give the scale factors only when the scale is uniform or applied after the
// rotation.) A negative determinant (a mirror) puts the sign on the z scale.
// Empty when the last row is not (0, 0, 0, 1), an element is not finite, or a
// column is zero.
std::optional<AffineDecomposition> decompose_affine(const Mat4& m,
                                                    AxisOrder order = AxisOrder::xyz());

// The inverse: translation(t) * rotation * scale(s).
Mat4 compose_affine(Vec3 translation, const Mat3& rotation, Vec3 scale);

}  // namespace attitude
