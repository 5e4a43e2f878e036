#include "math/rotation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace attitude {

namespace {

constexpr int index(Axis a) {
    return static_cast<int>(a);
}

// +1 when (i, j) is a cyclic pair (x then y, y then z, z then x), -1 otherwise.
// Extraction formulas for the other orders are the xyz (or xyx) ones with the
// axes renamed and this sign applied to the entries that change sign under an
// odd permutation.
constexpr double parity(int i, int j) {
    return ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
}

constexpr double kGimbalEpsilon = 1e-10;  // docs/conventions.md

// atan2 in (-pi, pi]: atan2(-0.0, x < 0) is -pi, which is the same angle as pi
// but outside the stated principal range, and would make fixed-angle lerp go
// the other way round.
Radians principal_atan2(double y, double x) {
    const double a = std::atan2(y, x);
    return Radians(a == -std::numbers::pi ? std::numbers::pi : a);
}

}  // namespace

std::optional<AxisOrder> AxisOrder::parse(std::string_view name) {
    if (name.size() != 3) return std::nullopt;
    AxisOrder order;
    for (size_t k = 0; k < 3; ++k) {
        const char ch = name[k];
        if (ch == 'x' || ch == 'X')
            order.axes[k] = Axis::X;
        else if (ch == 'y' || ch == 'Y')
            order.axes[k] = Axis::Y;
        else if (ch == 'z' || ch == 'Z')
            order.axes[k] = Axis::Z;
        else
            return std::nullopt;
    }
    if (order.axes[0] == order.axes[1] || order.axes[1] == order.axes[2]) return std::nullopt;
    return order;
}

const std::array<AxisOrder, 12>& AxisOrder::all() {
    static const std::array<AxisOrder, 12> orders = [] {
        std::array<AxisOrder, 12> out{};
        const char* names[] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
                               "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"};
        for (size_t k = 0; k < 12; ++k)
            out[k] = *parse(names[k]);
        return out;
    }();
    return orders;
}

std::string AxisOrder::name() const {
    std::string s(3, 'x');
    for (size_t k = 0; k < 3; ++k)
        s[k] = "xyz"[index(axes[k])];
    return s;
}

Mat3 rotation_about(Axis axis, Radians angle) {
    const double c = std::cos(angle.value), s = std::sin(angle.value);
    switch (axis) {
        case Axis::X:
            return Mat3::from_rows({1, 0, 0}, {0, c, -s}, {0, s, c});  // Eq 2.13
        case Axis::Y:
            return Mat3::from_rows({c, 0, s}, {0, 1, 0}, {-s, 0, c});  // Eq 2.14
        case Axis::Z:
            return Mat3::from_rows({c, -s, 0}, {s, c, 0}, {0, 0, 1});  // Eq 2.15
    }
    return Mat3::identity();
}

Mat3 to_matrix(const FixedAngles& f) {
    // Column vectors are premultiplied, so the first rotation is rightmost.
    return rotation_about(f.order.axes[2], f.c) * rotation_about(f.order.axes[1], f.b) *
           rotation_about(f.order.axes[0], f.a);
}

Mat3 to_matrix(const EulerAngles& e) {
    // Eq 2.23: about local axes the first rotation is leftmost.
    return rotation_about(e.order.axes[0], e.a) * rotation_about(e.order.axes[1], e.b) *
           rotation_about(e.order.axes[2], e.c);
}

Mat3 to_matrix(Quat q) {
    // Dividing by |q|² makes this exact for any non-zero multiple of a unit q.
    const double s = 2.0 / dot(q, q);
    const double xx = s * q.x * q.x, yy = s * q.y * q.y, zz = s * q.z * q.z;
    const double xy = s * q.x * q.y, xz = s * q.x * q.z, yz = s * q.y * q.z;
    const double wx = s * q.w * q.x, wy = s * q.w * q.y, wz = s * q.w * q.z;
    return Mat3::from_rows({1 - yy - zz, xy - wz, xz + wy}, {xy + wz, 1 - xx - zz, yz - wx},
                           {xz - wy, yz + wx, 1 - xx - yy});
}

Mat3 to_matrix(const AxisAngle& aa) {
    return to_matrix(to_quat(aa));
}
Mat3 to_matrix(const ExpMap& e) {
    return to_matrix(to_quat(e));
}

Quat to_quat(const AxisAngle& aa) {
    const Vec3 a = normalized(aa.axis);
    const double h = 0.5 * aa.angle.value;
    const double s = std::sin(h);
    return {std::cos(h), s * a.x, s * a.y, s * a.z};  // Eq 2.29
}

Quat to_quat(const ExpMap& e) {
    const double theta = length(e.v);
    const double h = 0.5 * theta;
    // sin(theta/2) / theta, by its series below 1e-4 where the quotient loses
    // digits; the series' next term is below 1e-20.
    const double k = (h < 5e-5) ? 0.5 * (1.0 - h * h / 6.0) : std::sin(h) / theta;
    return {std::cos(h), k * e.v.x, k * e.v.y, k * e.v.z};
}

namespace {
Quat axis_quat(Axis axis, Radians angle) {
    Vec3 a{};
    a[index(axis)] = 1.0;
    return to_quat(AxisAngle{a, angle});
}
}  // namespace

Quat to_quat(const FixedAngles& f) {
    return axis_quat(f.order.axes[2], f.c) * axis_quat(f.order.axes[1], f.b) *
           axis_quat(f.order.axes[0], f.a);
}

Quat to_quat(const EulerAngles& e) {
    return to_quat(to_fixed(e));
}

FixedAngles to_fixed(const EulerAngles& e) {
    return {e.order.reversed(), e.c, e.b, e.a};
}
EulerAngles to_euler(const FixedAngles& f) {
    return {f.order.reversed(), f.c, f.b, f.a};
}

Quat quat_from_matrix(const Mat3& m) {
    // Shepperd (1978): compute the largest of 4w², 4x², 4y², 4z² from the
    // diagonal, so the square root is never of a small, cancellation-prone
    // number, then the rest from the off-diagonal sums and differences.
    const double tr = m.trace();
    Quat q;
    if (tr >= m(0, 0) && tr >= m(1, 1) && tr >= m(2, 2)) {
        const double r = std::sqrt(1.0 + tr);
        const double k = 0.5 / r;
        q = {0.5 * r, (m(2, 1) - m(1, 2)) * k, (m(0, 2) - m(2, 0)) * k, (m(1, 0) - m(0, 1)) * k};
    } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
        const double r = std::sqrt(1.0 + m(0, 0) - m(1, 1) - m(2, 2));
        const double k = 0.5 / r;
        q = {(m(2, 1) - m(1, 2)) * k, 0.5 * r, (m(0, 1) + m(1, 0)) * k, (m(0, 2) + m(2, 0)) * k};
    } else if (m(1, 1) >= m(2, 2)) {
        const double r = std::sqrt(1.0 - m(0, 0) + m(1, 1) - m(2, 2));
        const double k = 0.5 / r;
        q = {(m(0, 2) - m(2, 0)) * k, (m(0, 1) + m(1, 0)) * k, 0.5 * r, (m(1, 2) + m(2, 1)) * k};
    } else {
        const double r = std::sqrt(1.0 - m(0, 0) - m(1, 1) + m(2, 2));
        const double k = 0.5 / r;
        q = {(m(1, 0) - m(0, 1)) * k, (m(0, 2) + m(2, 0)) * k, (m(1, 2) + m(2, 1)) * k, 0.5 * r};
    }
    return canonical(normalized(q));
}

FixedAngles fixed_from_matrix(const Mat3& m, AxisOrder order) {
    const int i = index(order.axes[0]);
    const int j = index(order.axes[1]);
    const double s = parity(i, j);
    FixedAngles f{order, {}, {}, {}};
    if (!order.repeats_first_axis()) {
        // M = R_k(c) R_j(b) R_i(a); for xyz: M20 = -sin b, M21 = cos b sin a,
        // M22 = cos b cos a, M10 = cos b sin c, M00 = cos b cos c.
        const int k = index(order.axes[2]);
        const double cos_b = std::hypot(m(i, i), m(j, i));
        f.b = Radians(std::atan2(-s * m(k, i), cos_b));
        if (cos_b > kGimbalEpsilon) {
            f.a = principal_atan2(s * m(k, j), m(k, k));
            f.c = principal_atan2(s * m(j, i), m(i, i));
            return f;
        }
    } else {
        // M = R_i(c) R_j(b) R_i(a) with k the third axis; for xyx: M00 = cos b,
        // M01 = sin b sin a, M02 = sin b cos a, M10 = sin b sin c,
        // M20 = -sin b cos c.
        const int k = 3 - i - j;
        const double sin_b = std::hypot(m(i, j), m(i, k));
        f.b = Radians(std::atan2(sin_b, m(i, i)));
        if (sin_b > kGimbalEpsilon) {
            f.a = principal_atan2(m(i, j), s * m(i, k));
            f.c = principal_atan2(m(j, i), -s * m(k, i));
            return f;
        }
    }
    // Gimbal lock: the first and last axes coincide, only a combination of a
    // and c is defined. With c = 0, M = R_j(b) R_i(a), whose row j is row j of
    // R_i(a).
    const int k = 3 - i - j;
    f.a = principal_atan2(-s * m(j, k), m(j, j));
    f.c = Radians(0.0);
    return f;
}

EulerAngles euler_from_matrix(const Mat3& m, AxisOrder order) {
    return to_euler(fixed_from_matrix(m, order.reversed()));
}

AxisAngle axis_angle_from_quat(Quat q) {
    q = canonical(normalized(q));
    const Vec3 v = q.vector();
    const double s = length(v);
    if (s == 0.0) return {{1, 0, 0}, Radians(0.0)};
    return {v / s, Radians(2.0 * std::atan2(s, q.w))};
}

ExpMap exp_from_quat(Quat q) {
    const AxisAngle aa = axis_angle_from_quat(q);
    return {aa.angle.value * aa.axis};
}

ExpMap reduced(const ExpMap& e) {
    const double theta = length(e.v);
    if (theta <= std::numbers::pi) return e;
    constexpr double two_pi = 2.0 * std::numbers::pi;
    // theta - 2 pi n in (-pi, pi]: the same rotation about the same axis.
    const double r = theta - two_pi * std::floor((theta + std::numbers::pi) / two_pi);
    return {(r / theta) * e.v};
}

std::optional<Mat3> look_rotation(Vec3 direction, Vec3 up_hint) {
    const auto d = unit_vector(direction), up = unit_vector(up_hint);
    if (!d || !up) return std::nullopt;
    const Vec3 w = *d;
    const Vec3 u_raw = cross(*up, w);
    const double ulen = length(u_raw);
    if (ulen < 1e-9) return std::nullopt;
    const Vec3 u = u_raw / ulen;
    const Vec3 v = cross(w, u);
    return Mat3::from_columns(u, v, w);
}

namespace {

// Cyclic Jacobi eigenvalue iteration for a symmetric 4x4 matrix: a few sweeps
// reach double precision, and it is deterministic, which golden renders need.
struct Eigen4 {
    std::array<double, 4> values;
    std::array<std::array<double, 4>, 4> vectors;  // vectors[k] is the k-th eigenvector
};

Eigen4 jacobi_eigen(std::array<std::array<double, 4>, 4> a) {
    std::array<std::array<double, 4>, 4> v{};
    for (int i = 0; i < 4; ++i)
        v[i][i] = 1.0;
    for (int sweep = 0; sweep < 60; ++sweep) {
        double off = 0.0, diag = 0.0;
        for (int p = 0; p < 4; ++p) {
            diag += a[p][p] * a[p][p];
            for (int q = p + 1; q < 4; ++q)
                off += a[p][q] * a[p][q];
        }
        if (off <= 1e-32 * diag || off == 0.0) break;
        for (int p = 0; p < 3; ++p) {
            for (int q = p + 1; q < 4; ++q) {
                if (a[p][q] == 0.0) continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t =
                    (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 4; ++k) {  // columns p, q
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 4; ++k) {  // rows p, q
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 4; ++k) {
                    const double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
        }
    }
    Eigen4 out{};
    for (int k = 0; k < 4; ++k) {
        out.values[k] = a[k][k];
        for (int i = 0; i < 4; ++i)
            out.vectors[k][i] = v[i][k];
    }
    return out;
}

}  // namespace

NearestRotation nearest_rotation(const Mat3& m) {
    // trace(R(q)ᵀ M) = qᵀ B q for unit q = (w, x, y, z), with B read off the
    // quaternion form of R (the matrix in to_matrix(Quat)).
    const double m00 = m(0, 0), m01 = m(0, 1), m02 = m(0, 2);
    const double m10 = m(1, 0), m11 = m(1, 1), m12 = m(1, 2);
    const double m20 = m(2, 0), m21 = m(2, 1), m22 = m(2, 2);
    const std::array<std::array<double, 4>, 4> b = {{
        {m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01},
        {m21 - m12, m00 - m11 - m22, m01 + m10, m02 + m20},
        {m02 - m20, m01 + m10, -m00 + m11 - m22, m12 + m21},
        {m10 - m01, m02 + m20, m12 + m21, -m00 - m11 + m22},
    }};
    const Eigen4 e = jacobi_eigen(b);
    const double top = *std::max_element(e.values.begin(), e.values.end());
    double scale = 0.0;
    for (double lam : e.values)
        scale = std::max(scale, std::fabs(lam));
    const double tie = 1e-9 * std::max(scale, 1e-300);

    // Among the eigenvectors of the top eigenvalue (several when there is a
    // tie), project the identity quaternion onto their span: the nearest of the
    // equally near rotations to the identity.
    Quat projection{0, 0, 0, 0};
    int count = 0;
    int first = -1;
    for (int k = 0; k < 4; ++k) {
        if (top - e.values[k] > tie) continue;
        if (first < 0) first = k;
        ++count;
        const auto& vk = e.vectors[k];
        const double c = vk[0];
        projection = projection + c * Quat{vk[0], vk[1], vk[2], vk[3]};
    }
    const auto& vf = e.vectors[first];
    Quat q{vf[0], vf[1], vf[2], vf[3]};
    if (count > 1 && norm(projection) > 1e-6) q = projection;
    return {canonical(normalized(q)), count == 1};
}

bool is_rotation(const Mat3& m, double tolerance) {
    if (!is_finite(m)) return false;
    const Mat3 e = m.transposed() * m - Mat3::identity();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::fabs(e(i, j)) > tolerance) return false;
    return std::fabs(m.determinant() - 1.0) <= tolerance;
}

}  // namespace attitude
