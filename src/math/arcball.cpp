#include "math/arcball.hpp"

#include <algorithm>
#include <cmath>

#include "math/rotation.hpp"

namespace attitude {

ArcballCircle arcball_circle_for(double x, double y, double width, double height) {
    return {x + 0.5 * width, y + 0.5 * height, std::max(1.0, 0.5 * std::min(width, height))};
}

Vec3 arcball_point(const ArcballCircle& ball, double mouse_x, double mouse_y) {
    const double r = ball.radius > 0 ? ball.radius : 1.0;
    // Screen y grows downward; the ball's y is up.
    const double x = (mouse_x - ball.centre_x) / r;
    const double y = (ball.centre_y - mouse_y) / r;
    if (!std::isfinite(x) || !std::isfinite(y)) return {0, 0, 1};
    const double rim2 = x * x + y * y;
    if (rim2 > 1.0) return unit_vector(Vec3{x, y, 0}).value_or(Vec3{0, 0, 1});  // Shoemake: the rim
    return {x, y, std::sqrt(1.0 - rim2)};
}

Quat arcball_rotation(Vec3 p0, Vec3 p1) {
    // p1 p0* with both pure: [0, p1][0, -p0] = [p1 . p0, -(p1 x p0)] (Eq 2.24)
    // = [p0 . p1, p0 x p1]. Writing it as the product keeps the derivation in
    // the code.
    return Quat::pure(p1) * conjugate(Quat::pure(p0));
}

Mat3 ball_to_world(const ViewBasis& basis) {
    return Mat3::from_columns(basis.u, basis.v, -basis.w);
}

Quat arcball_world_rotation(const ViewBasis& basis, Vec3 p0, Vec3 p1) {
    const Quat q = arcball_rotation(p0, p1);
    // Conjugating by the proper rotation B carries the axis: B q B* = [w, B v].
    const Vec3 axis = ball_to_world(basis) * q.vector();
    return {q.w, axis.x, axis.y, axis.z};
}

Quat snapped_to_step(Quat q, Radians step) {
    const AxisAngle aa = axis_angle_from_quat(q);  // canonical: angle in [0, pi]
    if (!(step.value > 0)) return canonical(normalized(q));
    const double snapped = std::round(aa.angle.value / step.value) * step.value;
    if (snapped == 0) return Quat::identity();
    return canonical(to_quat(AxisAngle{aa.axis, Radians(snapped)}));
}

}  // namespace attitude
