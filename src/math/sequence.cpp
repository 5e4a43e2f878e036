// Map of this file
//   ids                       sequence_method_id, parse_sequence_method
//   quaternion helpers        Double, Bisect, log and exp of unit quaternions
//   rotation-spline algebra   J_r(theta), its derivative along a path, the Newton solve
//   Sequence                  the keys' signs, each curve's precomputation, sample()
#include "math/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace attitude {

std::string_view sequence_method_id(SequenceMethod m) {
    switch (m.curve) {
        case Curve::Piecewise:
            return method_id(m.method);
        case Curve::BezierSlerp:
            return "bezier-slerp";
        case Curve::Squad:
            return "squad";
        case Curve::RotationSpline:
            return "rotation-spline";
        case Curve::FixedCatmullRom:
            return "fixed-catmull-rom";
        case Curve::GltfStep:
            return "gltf-step";
        case Curve::GltfLinear:
            return "gltf-linear";
        case Curve::GltfCubicSpline:
            return "gltf-cubicspline";
    }
    return "";
}

std::optional<SequenceMethod> parse_sequence_method(std::string_view id) {
    if (const auto m = parse_method(id)) return SequenceMethod{Curve::Piecewise, *m};
    for (Curve c : kCurves)
        if (sequence_method_id({c, Method::Slerp}) == id) return SequenceMethod{c, Method::Slerp};
    return std::nullopt;
}

std::string sequence_problem(std::span<const Keyframe> keys) {
    if (keys.size() < 2)
        return "a sequence needs at least two keys, not " + std::to_string(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
        if (!std::isfinite(keys[i].time))
            return "key " + std::to_string(i) + ": its time is not a finite number";
        if (i > 0 && !(keys[i].time > keys[i - 1].time))
            return "key " + std::to_string(i) + ": its time is not after key " +
                   std::to_string(i - 1) + "'s (times must increase strictly)";
        // Times so close that their difference loses every digit would make
        // u meaningless; the difference must stay a normal number.
        if (i > 0 &&
            !(keys[i].time - keys[i - 1].time >= 1e-12 * std::max(1.0, std::fabs(keys[i].time))))
            return "key " + std::to_string(i) + ": its time is too close to key " +
                   std::to_string(i - 1) + "'s to tell the segment apart";
    }
    return "";
}

namespace {

// SPEC section 9: Double(p, q) = 2 (p . q) q - p reflects p through q on the
// unit sphere; Bisect(p, q) is the unit quaternion halfway between them.
Quat double_through(Quat p, Quat q) {
    return 2.0 * dot(p, q) * q - p;
}
Quat bisect(Quat p, Quat q, Quat fallback) {
    const Quat s = p + q;
    const double n = norm(s);
    return n < 1e-12 ? fallback : (1.0 / n) * s;
}

// log of a unit quaternion: the pure quaternion of half the rotation's angle
// about its axis, returned as that vector (its angle up to pi: up to a full
// turn when w < 0, which the long way gives).
Vec3 quat_log(Quat q) {
    const Vec3 v = q.vector();
    const double s = length(v);
    if (s == 0) return {0, 0, 0};
    return (std::atan2(s, q.w) / s) * v;
}

// exp of the pure quaternion [0, v]: [cos |v|, sin |v| v / |v|].
Quat quat_exp(Vec3 v) {
    const double a = length(v);
    const double k = a < 1e-4 ? 1.0 - a * a / 6.0 : std::sin(a) / a;  // next term a^4/120 < 1e-18
    return {std::cos(a), k * v.x, k * v.y, k * v.z};
}

Vec3 rotation_vector(Quat q) {
    return 2.0 * quat_log(q);
}

// ---- rotation-spline algebra ------------------------------------------------
// For R(t) = R_i exp([theta(t)]x) the body angular rate is J_r(theta) theta',
// J_r = I - A [theta]x + B [theta]x^2 with A = (1 - cos phi) / phi^2,
// B = (phi - sin phi) / phi^3, phi = |theta|. Below phi = 1 the closed forms
// lose digits to cancellation and the series (12 terms: the remainder is
// below 1e-26) are used instead.
struct SplineCoefficients {
    double a, b, da, db;  // A, B and their derivatives by phi
};

SplineCoefficients spline_coefficients(double phi) {
    if (phi < 1.0) {
        double a = 0, b = 0, da = 0, db = 0;
        double f2k = 2, f2k1 = 6;  // (2k)! and (2k+1)! for k = 1
        for (int k = 1; k <= 12; ++k) {
            const double sign = (k % 2 == 1) ? 1.0 : -1.0;
            const double p = std::pow(phi, 2 * k - 2);
            a += sign * p / f2k;
            b += sign * p / f2k1;
            if (k >= 2) {
                const double dp = (2.0 * k - 2.0) * std::pow(phi, 2 * k - 3);
                da += sign * dp / f2k;
                db += sign * dp / f2k1;
            }
            f2k *= (2.0 * k + 1.0) * (2.0 * k + 2.0);
            f2k1 *= (2.0 * k + 2.0) * (2.0 * k + 3.0);
        }
        return {a, b, da, db};
    }
    const double s = std::sin(phi), c = std::cos(phi);
    const double p2 = phi * phi, p3 = p2 * phi, p4 = p3 * phi;
    return {(1.0 - c) / p2, (phi - s) / p3, (phi * s - 2.0 * (1.0 - c)) / p3,
            ((1.0 - c) * phi - 3.0 * (phi - s)) / p4};
}

// J_r(theta) v.
Vec3 body_rate(Vec3 theta, Vec3 v) {
    const SplineCoefficients k = spline_coefficients(length(theta));
    const Vec3 tv = cross(theta, v);
    return v - k.a * tv + k.b * cross(theta, tv);
}

Mat3 jacobian_r(Vec3 theta) {
    return Mat3::from_columns(body_rate(theta, {1, 0, 0}), body_rate(theta, {0, 1, 0}),
                              body_rate(theta, {0, 0, 1}));
}

// d/dt (J_r(theta(t))) applied to v = theta'(t): the part of the body angular
// acceleration beyond J_r theta''. Quadratic in v:
// Q = -A' (theta x v) + B' theta x (theta x v) + B v x (theta x v), with
// A' = dA/dphi phi', phi' = theta . v / phi.
Vec3 rate_change(Vec3 theta, Vec3 v) {
    const double phi = length(theta);
    const SplineCoefficients k = spline_coefficients(phi);
    const Vec3 tv = cross(theta, v);
    // dA/dphi and dB/dphi are odd in phi, so dA/dphi / phi is finite at 0.
    const double dphi_over_phi_a = phi > 0 ? k.da / phi : -1.0 / 12.0;
    const double dphi_over_phi_b = phi > 0 ? k.db / phi : -1.0 / 60.0;
    const double tdv = dot(theta, v);
    return -(dphi_over_phi_a * tdv) * tv + (dphi_over_phi_b * tdv) * cross(theta, tv) +
           k.b * cross(v, tv);
}

Mat3 inverse(const Mat3& m) {
    const Vec3 c0 = m.column(0), c1 = m.column(1), c2 = m.column(2);
    const double det = dot(c0, cross(c1, c2));
    return (1.0 / det) * Mat3::from_rows(cross(c1, c2), cross(c2, c0), cross(c0, c1));
}

Mat3 scaled_identity(double s) {
    return s * Mat3::identity();
}

// Hermite basis on x in [0, 1] for p(0) = 0, p(1) = P, p'(0) = h m0,
// p'(1) = h m1, differentiated by local time s = x h.
struct HermiteSegment {
    Vec3 theta_end, m0, m1;  // P, and the slopes per unit time
    double h;

    Vec3 value(double x) const {
        const double x2 = x * x, x3 = x2 * x;
        return (x3 - 2 * x2 + x) * h * m0 + (-2 * x3 + 3 * x2) * theta_end + (x3 - x2) * h * m1;
    }
    Vec3 first(double x) const {
        const double x2 = x * x;
        return (1.0 / h) * ((3 * x2 - 4 * x + 1) * h * m0 + (-6 * x2 + 6 * x) * theta_end +
                            (3 * x2 - 2 * x) * h * m1);
    }
    Vec3 second(double x) const {
        return (1.0 / (h * h)) *
               ((6 * x - 4) * h * m0 + (-12 * x + 6) * theta_end + (6 * x - 2) * h * m1);
    }
};

}  // namespace

// ---- Sequence ----------------------------------------------------------------

Sequence::Sequence(std::vector<Keyframe> keys, InterpolationOptions options,
                   std::vector<CubicTangents> tangents)
    : keys_(std::move(keys)), options_(options), tangents_(std::move(tangents)) {
    // Signs (SPEC section 9): each quaternion on the side of the previous one
    // that the path asks for.
    quats_.reserve(keys_.size());
    for (std::size_t i = 0; i < keys_.size(); ++i) {
        Quat q = keys_[i].key.quat();
        if (i > 0) {
            const double d = dot(quats_.back(), q);
            if (options_.path == QuatPath::Shortest ? d < 0 : d > 0) q = -q;
        }
        quats_.push_back(q);
    }
    prepare_bezier();
    prepare_squad();
    prepare_rotation_spline();
    prepare_fixed_angles();
}

void Sequence::prepare_bezier() {
    const std::size_t n = quats_.size();
    bezier_a_.resize(n);
    bezier_b_.resize(n);
    const auto& q = quats_;
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const Quat a_prime = bisect(double_through(q[i - 1], q[i]), q[i + 1], q[i]);
        bezier_a_[i] = slerp_as_given(q[i], a_prime, 1.0 / 3.0);
        bezier_b_[i] = double_through(bezier_a_[i], q[i]);
    }
    bezier_a_[0] = slerp_as_given(q[0], q[1], 1.0 / 3.0);
    bezier_b_[n - 1] = slerp_as_given(q[n - 1], q[n - 2], 1.0 / 3.0);
}

void Sequence::prepare_squad() {
    const std::size_t n = quats_.size();
    const auto& q = quats_;
    squad_s_.assign(q.begin(), q.end());  // s_0 = q_0, s_{n-1} = q_{n-1}
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const Quat inv = conjugate(q[i]);
        const Vec3 sum = quat_log(inv * q[i + 1]) + quat_log(inv * q[i - 1]);
        squad_s_[i] = q[i] * quat_exp(-0.25 * sum);
    }
}

// McEnnan's C2 rotation spline. Segment k is R_k exp([theta_k(s)]x), theta_k
// the cubic Hermite curve from 0 to Theta_k = log(R_k^-1 R_{k+1}) with slopes
// w_k (the body rate at key k, since J_r(0) = I) and J_r(Theta_k)^-1 w_{k+1}
// (so that the body rate at its end is w_{k+1}: the rate is continuous by
// construction). The end rates are Theta_0 / h_0 and Theta_{n-2} / h_{n-2};
// the interior ones make the body angular acceleration continuous:
//   J_r(Theta_{k-1}) theta''_{k-1}(h_{k-1}) + Q(Theta_{k-1}, theta'_{k-1}(h_{k-1})) = theta''_k(0)
// (at theta = 0 the acceleration is theta'' alone). Written out this is
//   (2/h_{k-1}) J_{k-1} w_{k-1} + (4/h_{k-1} + 4/h_k) w_k + (2/h_k) J_k^-1 w_{k+1}
//     + Q(Theta_{k-1}, J_{k-1}^-1 w_k) = 6 Theta_{k-1}/h_{k-1}^2 + 6 Theta_k/h_k^2,
// block tridiagonal and quadratic in w_k only through Q: Newton's method with
// the exact Jacobian (Q is a quadratic form, so its derivative is a central
// difference with no truncation), each step a block Thomas solve.
void Sequence::prepare_rotation_spline() {
    const std::size_t n = quats_.size(), segments = n - 1;
    spline_theta_.resize(segments);
    std::vector<double> h(segments);
    std::vector<Mat3> j(segments), j_inv(segments);
    for (std::size_t k = 0; k < segments; ++k) {
        // The principal logarithm (angle up to pi) whatever the path: the
        // spline is defined on rotation matrices, where the long way of the
        // quaternion curves has no meaning (SPEC section 9).
        const Quat relative = conjugate(quats_[k]) * quats_[k + 1];
        spline_theta_[k] = rotation_vector(relative.w < 0 ? -relative : relative);
        h[k] = keys_[k + 1].time - keys_[k].time;
        j[k] = jacobian_r(spline_theta_[k]);
        j_inv[k] = inverse(j[k]);
    }
    spline_rates_.assign(n, Vec3{0, 0, 0});
    spline_rates_.front() = (1.0 / h.front()) * spline_theta_.front();
    spline_rates_.back() = (1.0 / h.back()) * spline_theta_.back();
    spline_iterations_ = 0;
    const auto end_slopes = [&] {
        spline_end_slopes_.resize(segments);
        for (std::size_t k = 0; k < segments; ++k)
            spline_end_slopes_[k] = j_inv[k] * spline_rates_[k + 1];
    };
    if (n < 3) return end_slopes();
    const std::size_t m = n - 2;  // unknowns w_1 .. w_{n-2}
    auto& w = spline_rates_;
    const auto residual = [&](std::size_t k) {  // k = 1 .. n-2
        return (2.0 / h[k - 1]) * (j[k - 1] * w[k - 1]) + (4.0 / h[k - 1] + 4.0 / h[k]) * w[k] +
               (2.0 / h[k]) * (j_inv[k] * w[k + 1]) +
               rate_change(spline_theta_[k - 1], j_inv[k - 1] * w[k]) -
               (6.0 / (h[k - 1] * h[k - 1])) * spline_theta_[k - 1] -
               (6.0 / (h[k] * h[k])) * spline_theta_[k];
    };
    std::vector<Mat3> lower(m), diag(m), upper(m);
    std::vector<Vec3> rhs(m);
    for (int iteration = 1; iteration <= 60; ++iteration) {
        spline_iterations_ = iteration;
        for (std::size_t r = 0; r < m; ++r) {
            const std::size_t k = r + 1;
            lower[r] = (2.0 / h[k - 1]) * j[k - 1];
            upper[r] = (2.0 / h[k]) * j_inv[k];
            const Vec3 v = j_inv[k - 1] * w[k];
            const Vec3 theta = spline_theta_[k - 1];
            const Mat3 dq = Mat3::from_columns(0.5 * (rate_change(theta, v + Vec3{1, 0, 0}) -
                                                      rate_change(theta, v - Vec3{1, 0, 0})),
                                               0.5 * (rate_change(theta, v + Vec3{0, 1, 0}) -
                                                      rate_change(theta, v - Vec3{0, 1, 0})),
                                               0.5 * (rate_change(theta, v + Vec3{0, 0, 1}) -
                                                      rate_change(theta, v - Vec3{0, 0, 1})));
            diag[r] = scaled_identity(4.0 / h[k - 1] + 4.0 / h[k]) + dq * j_inv[k - 1];
            rhs[r] = -residual(k);
        }
        // Block Thomas: eliminate below the diagonal, then substitute back.
        for (std::size_t r = 1; r < m; ++r) {
            const Mat3 factor = lower[r] * inverse(diag[r - 1]);
            diag[r] = diag[r] - factor * upper[r - 1];
            rhs[r] = rhs[r] - factor * rhs[r - 1];
        }
        std::vector<Vec3> step(m);
        step[m - 1] = inverse(diag[m - 1]) * rhs[m - 1];
        for (std::size_t r = m - 1; r-- > 0;)
            step[r] = inverse(diag[r]) * (rhs[r] - upper[r] * step[r + 1]);
        double change = 0, size = 0;
        for (std::size_t r = 0; r < m; ++r) {
            w[r + 1] += step[r];
            change = std::max(change, length(step[r]));
            size = std::max(size, length(w[r + 1]));
        }
        if (!(change > 1e-15 * (1.0 + size)))
            break;  // converged (or not a number: stop either way)
    }
    end_slopes();
}

void Sequence::prepare_fixed_angles() {
    const std::size_t n = keys_.size();
    angles_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const FixedAngles f = keys_[i].key.fixed(options_.order);
        angles_[i] = {f.a.value, f.b.value, f.c.value};
        if (i == 0) continue;
        // Unwrapped: each angle within half a turn of the previous key's.
        constexpr double turn = 2.0 * std::numbers::pi;
        for (int c = 0; c < 3; ++c)
            angles_[i][c] += turn * std::round((angles_[i - 1][c] - angles_[i][c]) / turn);
    }
    tangents3_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t lo = i == 0 ? 0 : i - 1, hi = i + 1 == n ? n - 1 : i + 1;
        for (int c = 0; c < 3; ++c)
            tangents3_[i][c] =
                (angles_[hi][c] - angles_[lo][c]) / (keys_[hi].time - keys_[lo].time);
    }
}

std::size_t Sequence::segment_at(double time) const {
    const auto it = std::upper_bound(keys_.begin(), keys_.end(), time,
                                     [](double t, const Keyframe& k) { return t < k.time; });
    const std::size_t after = static_cast<std::size_t>(it - keys_.begin());
    return std::clamp<std::size_t>(after == 0 ? 0 : after - 1, 0, keys_.size() - 2);
}

Interpolated Sequence::segment_value(SequenceMethod m, std::size_t i, double u) const {
    const auto of_quat = [](Quat q) { return Interpolated{to_matrix(q), q, true}; };
    const Quat q0 = quats_[i], q1 = quats_[i + 1];
    switch (m.curve) {
        case Curve::Piecewise:
            return interpolate(m.method, keys_[i].key, keys_[i + 1].key, u, options_);
        case Curve::BezierSlerp: {
            // de Casteljau on (q_i, a_i, b_{i+1}, q_{i+1}) with slerp.
            const Quat p01 = slerp_as_given(q0, bezier_a_[i], u),
                       p12 = slerp_as_given(bezier_a_[i], bezier_b_[i + 1], u),
                       p23 = slerp_as_given(bezier_b_[i + 1], q1, u);
            return of_quat(
                slerp_as_given(slerp_as_given(p01, p12, u), slerp_as_given(p12, p23, u), u));
        }
        case Curve::Squad:
            return of_quat(slerp_as_given(slerp_as_given(q0, q1, u),
                                          slerp_as_given(squad_s_[i], squad_s_[i + 1], u),
                                          2.0 * u * (1.0 - u)));
        case Curve::RotationSpline: {
            const HermiteSegment seg{spline_theta_[i], spline_rates_[i], spline_end_slopes_[i],
                                     keys_[i + 1].time - keys_[i].time};
            return of_quat(q0 * quat_exp(0.5 * seg.value(u)));
        }
        case Curve::FixedCatmullRom: {
            const double h = keys_[i + 1].time - keys_[i].time;
            const double u2 = u * u, u3 = u2 * u;
            const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
                         h11 = u3 - u2;
            std::array<double, 3> a{};
            for (int c = 0; c < 3; ++c)
                a[c] = h00 * angles_[i][c] + h10 * h * tangents3_[i][c] + h01 * angles_[i + 1][c] +
                       h11 * h * tangents3_[i + 1][c];
            return of_quat(canonical(
                to_quat(FixedAngles{options_.order, Radians(a[0]), Radians(a[1]), Radians(a[2])})));
        }
        case Curve::GltfStep: {
            // The value of the key the segment starts at (the last key's at the end).
            const Quat q =
                u >= 1.0 && i + 2 == keys_.size() ? keys_[i + 1].key.quat() : keys_[i].key.quat();
            return of_quat(q);
        }
        case Curve::GltfLinear:
            return of_quat(slerp(keys_[i].key.quat(), keys_[i + 1].key.quat(), u));
        case Curve::GltfCubicSpline: {
            // glTF 2.0, Appendix C: Hermite on the stored 4-vectors with the
            // tangents scaled by the segment's duration, then normalised.
            const double h = keys_[i + 1].time - keys_[i].time;
            const double u2 = u * u, u3 = u2 * u;
            const Quat out = tangents_.empty() ? Quat{0, 0, 0, 0} : tangents_[i].out;
            const Quat in = tangents_.empty() ? Quat{0, 0, 0, 0} : tangents_[i + 1].in;
            const Quat v = (2 * u3 - 3 * u2 + 1) * keys_[i].key.quat() +
                           ((u3 - 2 * u2 + u) * h) * out +
                           (-2 * u3 + 3 * u2) * keys_[i + 1].key.quat() + ((u3 - u2) * h) * in;
            const double len = norm(v);
            return of_quat(len > 0 ? (1.0 / len) * v : keys_[i].key.quat());
        }
    }
    return of_quat(q0);
}

Interpolated Sequence::value(SequenceMethod m, double time) const {
    time = std::clamp(time, start_time(), end_time());
    const std::size_t i = segment_at(time);
    const double u =
        time == end_time() ? 1.0 : (time - keys_[i].time) / (keys_[i + 1].time - keys_[i].time);
    return segment_value(m, i, u);
}

SequenceSample Sequence::sample(SequenceMethod m, double time) const {
    time = std::clamp(time, start_time(), end_time());
    const std::size_t i = segment_at(time);
    const double u =
        time == end_time() ? 1.0 : (time - keys_[i].time) / (keys_[i + 1].time - keys_[i].time);
    SequenceSample s = sample_segment(m, i, u);
    s.time = time;
    return s;
}

SequenceSample Sequence::sample_segment(SequenceMethod m, std::size_t segment, double u) const {
    SequenceSample s;
    s.segment = std::min(segment, keys_.size() - 2);
    const std::size_t i = s.segment;
    const double h = keys_[i + 1].time - keys_[i].time;
    s.u = std::clamp(u, 0.0, 1.0);
    s.time = keys_[i].time + s.u * h;
    s.result = segment_value(m, i, s.u);

    if (m.curve == Curve::GltfStep) {  // constant on each segment
        s.derivative = Derivative::Analytic;
        return s;
    }
    const bool slerp_segment =
        m.curve == Curve::GltfLinear || (m.curve == Curve::Piecewise && m.method == Method::Slerp);
    if (slerp_segment) {
        // Slerp turns at a constant rate about a fixed world axis: the
        // rotation vector of q1 q0^-1 over the duration. (A full turn between
        // equal keys, the long way, has no axis of its own: differences below.)
        const Quat q0 = keys_[i].key.quat();
        Quat q1 = keys_[i + 1].key.quat();
        const QuatPath path = m.curve == Curve::GltfLinear ? QuatPath::Shortest : options_.path;
        const double d = dot(q0, q1);
        if (path == QuatPath::Shortest ? d < 0 : d > 0) q1 = -q1;
        const Quat relative = q1 * conjugate(q0);
        const double angle =
            2.0 * std::atan2(length(relative.vector()), relative.w);  // up to a full turn
        if (angle < 2.0 * std::numbers::pi - 1e-6) {
            const Vec3 rv = rotation_vector(relative);
            s.angular_velocity = (1.0 / h) * rv;
            s.derivative = Derivative::Analytic;
            return s;
        }
    }
    if (m.curve == Curve::RotationSpline) {
        const HermiteSegment seg{spline_theta_[i], spline_rates_[i], spline_end_slopes_[i], h};
        const Vec3 theta = seg.value(s.u), v = seg.first(s.u), a = seg.second(s.u);
        const Vec3 body_velocity = body_rate(theta, v);
        const Vec3 body_acceleration = body_rate(theta, a) + rate_change(theta, v);
        const Mat3 r = to_matrix(s.result.quat);
        s.angular_velocity = r * body_velocity;  // d/dt (R w_b) = R (w_b x w_b + a_b) = R a_b
        s.angular_acceleration = r * body_acceleration;
        s.derivative = Derivative::Analytic;
        return s;
    }
    // Central differences on the segment's own formula: the 7-point stencils
    // of sixth order (see Derivative).
    const Quat q = s.result.quat;
    const auto near = [&](double du) {
        const Quat p = segment_value(m, i, s.u + du).quat;
        return dot(p, q) < 0 ? -p : p;
    };
    // The steps shrink with the curve's speed in u, so that the neglected
    // terms (h^6 times the seventh and eighth derivatives, which grow as the
    // speed's powers) stay small for fast segments too.
    const double speed = 2.0 * norm((1.0 / 2e-6) * (near(1e-6) - near(-1e-6)));
    const double scale = 1.0 / std::max(1.0, speed);
    const double d1 = 4e-3 * scale, d2 = 8e-3 * scale;
    Quat velocity{0, 0, 0, 0}, acceleration{0, 0, 0, 0};
    {  // f'(0) = (45 (f1 - f-1) - 9 (f2 - f-2) + (f3 - f-3)) / (60 h)
        const double w1[3] = {45.0, -9.0, 1.0};
        for (int k = 1; k <= 3; ++k)
            velocity = velocity + w1[k - 1] * (near(k * d1) - near(-k * d1));
        velocity = (1.0 / (60.0 * d1 * h)) * velocity;
        // f''(0) = (-490 f0 + 270 (f1 + f-1) - 27 (f2 + f-2) + 2 (f3 + f-3)) / (180 h^2)
        const double w2[3] = {270.0, -27.0, 2.0};
        acceleration = -490.0 * q;
        for (int k = 1; k <= 3; ++k)
            acceleration = acceleration + w2[k - 1] * (near(k * d2) + near(-k * d2));
        acceleration = (1.0 / (180.0 * d2 * d2 * h * h)) * acceleration;
    }
    // dq/dt = (1/2) w q (world frame), so w = 2 q' q*; and the vector part of
    // q'' q* is (1/2) alpha, its scalar part -|w|^2 / 4.
    s.angular_velocity = 2.0 * (velocity * conjugate(q)).vector();
    s.angular_acceleration = 2.0 * (acceleration * conjugate(q)).vector();
    s.derivative = Derivative::CentralDifference;
    return s;
}

}  // namespace attitude
