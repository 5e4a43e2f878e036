// A key orientation as it was authored. The methods that depend on the numbers
// and not only on the rotation (fixed-angle, axis-angle and exponential-map
// lerp) use a key in its authored form when it is theirs, and convert the
// others canonically (SPEC section 4, docs/conventions.md).
#pragma once

#include <string_view>
#include <variant>

#include "math/rotation.hpp"

namespace attitude {

// The matrix of direction cosines built from a nose direction and an up hint
// (the `look:` spec); kept apart from a plain matrix so it can be reported as
// what the user wrote.
struct DirectionCosines {
    Vec3 direction;
    Vec3 up_hint;
    Mat3 matrix;
};

enum class Representation { Fixed, Euler, AxisAngle, Quaternion, ExpMap, Matrix, Look };

std::string_view representation_name(Representation r);

class Orientation {
  public:
    using Form =
        std::variant<FixedAngles, EulerAngles, AxisAngle, Quat, ExpMap, Mat3, DirectionCosines>;

    Orientation() : form_(Quat::identity()) {}
    Orientation(Form form);  // NOLINT: every authored form is an orientation

    const Form& form() const { return form_; }
    Representation representation() const;

    // The rotation matrix: authored matrices exactly as given.
    const Mat3& matrix() const { return matrix_; }
    // The quaternion: authored quaternions normalised with their sign kept,
    // everything else canonical.
    Quat quat() const { return quat_; }

    FixedAngles fixed(AxisOrder order) const;  // authored numbers when they are in this order
    EulerAngles euler(AxisOrder order) const;
    AxisAngle axis_angle() const;  // authored, or canonical
    ExpMap exp_map() const;        // authored reduced to |v| <= pi, or canonical

  private:
    Form form_;
    Mat3 matrix_;
    Quat quat_;
};

}  // namespace attitude
