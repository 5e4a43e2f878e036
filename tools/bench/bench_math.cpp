// Micro-benchmarks of the orientation math library, with GLM's equivalents
// beside ours on the same inputs, and after the run a table of the pairs
// (README.md in this folder).
//
// Every benchmark times one call per iteration. Its inputs come from arrays of
// kKeys pre-generated, seeded random rotations that it cycles through, so that
// the compiler can neither constant-fold a call nor hoist it out of the loop;
// every result goes through benchmark::DoNotOptimize.

// glm/gtx/euler_angles.hpp is an experimental (gtx) extension.
#define GLM_ENABLE_EXPERIMENTAL
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <glm/ext/quaternion_exponential.hpp>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/euler_angles.hpp>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "math/interpolate.hpp"
#include "math/orientation.hpp"
#include "math/rotation.hpp"

namespace {

using namespace attitude;

constexpr std::size_t kKeys = 1024;  // a power of two, so cycling is a mask
constexpr std::size_t kMask = kKeys - 1;
constexpr std::uint64_t kSeed = 20261213;

// ---- inputs ---------------------------------------------------------------

// The same kKeys rotations in every form, ours and GLM's. Key i and key i + 1
// (cyclically) are the two keys of the i-th interpolation, at t[i].
struct Inputs {
    std::vector<Quat> quat;  // unit, uniform on the sphere, either sign
    std::vector<Mat3> matrix;
    std::vector<Mat3> blended;       // matrix_lerp of neighbours: what nearest_rotation is given
    std::vector<FixedAngles> fixed;  // fixed xyz
    std::vector<EulerAngles> euler;  // Euler xyz
    std::vector<AxisAngle> axis_angle;
    std::vector<ExpMap> exp_map;
    std::vector<Vec3> direction;  // look_rotation's nose direction, length in [0.5, 2]
    std::vector<double> t;        // in [0, 1]
    std::map<Method, std::vector<Orientation>> keys;  // authored in the method's own form

    std::vector<glm::dquat> g_quat;
    std::vector<glm::dmat3> g_matrix;
    std::vector<glm::dmat4> g_matrix4;  // GLM's Euler extraction takes a 4x4
    std::vector<glm::dvec3> g_fixed;    // (a, b, c) of fixed xyz
    std::vector<glm::dvec3> g_euler;    // (a, b, c) of Euler xyz
    std::vector<glm::dvec3> g_axis;
    std::vector<double> g_angle;
    std::vector<glm::dvec3> g_exp;
    std::vector<glm::dvec3> g_direction;
};

glm::dvec3 to_glm(Vec3 v) {
    return {v.x, v.y, v.z};
}
glm::dquat to_glm(Quat q) {
    return {q.w, q.x, q.y, q.z};
}  // GLM's constructor is (w, x, y, z)
glm::dmat3 to_glm(const Mat3& m) {
    glm::dmat3 g;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            g[c][r] = m(r, c);  // GLM is column-major: g[column][row]
    return g;
}
Mat3 from_glm(const glm::dmat3& g) {
    Mat3 m;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            m(r, c) = g[c][r];
    return m;
}
Quat from_glm(const glm::dquat& q) {
    return {q.w, q.x, q.y, q.z};
}

Quat random_unit_quat(std::mt19937_64& rng) {
    // Shoemake's uniform sampling of SO(3); the sign comes out either way.
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    constexpr double two_pi = 2.0 * std::numbers::pi;
    return {b * std::cos(two_pi * u3), a * std::sin(two_pi * u2), a * std::cos(two_pi * u2),
            b * std::sin(two_pi * u3)};
}

Inputs make_inputs() {
    std::mt19937_64 rng(kSeed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Inputs in;
    for (std::size_t i = 0; i < kKeys; ++i) {
        const Quat q = random_unit_quat(rng);
        in.quat.push_back(q);
        in.matrix.push_back(to_matrix(q));
        in.fixed.push_back(fixed_from_matrix(in.matrix.back(), AxisOrder::xyz()));
        in.euler.push_back(euler_from_matrix(in.matrix.back(), AxisOrder::xyz()));
        in.axis_angle.push_back(axis_angle_from_quat(q));
        in.exp_map.push_back(exp_from_quat(q));
        const Quat d = random_unit_quat(rng);
        in.direction.push_back((0.5 + 1.5 * unit(rng)) * normalized(d.vector()));
        in.t.push_back(unit(rng));
    }
    for (std::size_t i = 0; i < kKeys; ++i)
        in.blended.push_back(matrix_lerp(in.matrix[i], in.matrix[(i + 1) & kMask], in.t[i]));

    for (Method m : kAllMethods) {
        std::vector<Orientation>& keys = in.keys[m];
        for (std::size_t i = 0; i < kKeys; ++i) {
            switch (m) {
                case Method::MatrixLerp:
                case Method::MatrixLerpOrtho:
                    keys.emplace_back(in.matrix[i]);
                    break;
                case Method::FixedLerp:
                    keys.emplace_back(in.fixed[i]);
                    break;
                case Method::EulerLerp:
                    keys.emplace_back(in.euler[i]);
                    break;
                case Method::AxisAngleLerp:
                    keys.emplace_back(in.axis_angle[i]);
                    break;
                case Method::Slerp:
                case Method::Nlerp:
                    keys.emplace_back(in.quat[i]);
                    break;
                case Method::ExpMapLerp:
                    keys.emplace_back(in.exp_map[i]);
                    break;
            }
        }
    }

    for (std::size_t i = 0; i < kKeys; ++i) {
        in.g_quat.push_back(to_glm(in.quat[i]));
        in.g_matrix.push_back(to_glm(in.matrix[i]));
        in.g_matrix4.push_back(glm::dmat4(in.g_matrix.back()));
        const FixedAngles& f = in.fixed[i];
        in.g_fixed.emplace_back(f.a.value, f.b.value, f.c.value);
        const EulerAngles& e = in.euler[i];
        in.g_euler.emplace_back(e.a.value, e.b.value, e.c.value);
        in.g_axis.push_back(to_glm(in.axis_angle[i].axis));
        in.g_angle.push_back(in.axis_angle[i].angle.value);
        in.g_exp.push_back(to_glm(in.exp_map[i].v));
        in.g_direction.push_back(to_glm(in.direction[i]));
    }
    return in;
}

const Inputs& inputs() {
    static const Inputs in = make_inputs();
    return in;
}

constexpr std::size_t next(std::size_t i) {
    return (i + 1) & kMask;
}

// ---- the calls, ours and GLM's ---------------------------------------------
// One function per benchmark, given the inputs and the index of this call's;
// the agreement check after the run calls the same functions.

struct GlmAxisAngle {
    glm::dvec3 axis;
    double angle;
};
struct GlmSlerpMatrix {
    glm::dmat3 matrix;
    glm::dquat quat;
};

const glm::dvec3 kGlmUp{0.0, 1.0, 0.0};
const glm::dvec3 kGlmOrigin{0.0, 0.0, 0.0};

Interpolated ours_interpolate(const Inputs& in, const std::vector<Orientation>& keys, Method m,
                              std::size_t i) {
    return interpolate(m, keys[i], keys[next(i)], in.t[i]);
}

Quat ours_slerp(const Inputs& in, std::size_t i) {
    return slerp(in.quat[i], in.quat[next(i)], in.t[i]);
}
glm::dquat glm_slerp(const Inputs& in, std::size_t i) {
    return glm::slerp(in.g_quat[i], in.g_quat[next(i)], in.t[i]);
}
GlmSlerpMatrix glm_slerp_mat3_cast(const Inputs& in, std::size_t i) {
    const glm::dquat q = glm_slerp(in, i);
    return {glm::mat3_cast(q), q};
}
ExpMap ours_expmap_lerp(const Inputs& in, std::size_t i) {
    return expmap_lerp(in.exp_map[i], in.exp_map[next(i)], in.t[i]);
}
glm::dvec3 glm_mix_dvec3(const Inputs& in, std::size_t i) {
    return glm::mix(in.g_exp[i], in.g_exp[next(i)], in.t[i]);
}

Mat3 ours_to_matrix_fixed(const Inputs& in, std::size_t i) {
    return to_matrix(in.fixed[i]);
}
glm::dmat4 glm_euler_angle_zyx(const Inputs& in, std::size_t i) {
    // Fixed xyz (a, b, c) is Rz(c) Ry(b) Rx(a), GLM's eulerAngleZYX(c, b, a).
    const glm::dvec3 f = in.g_fixed[i];
    return glm::eulerAngleZYX(f.z, f.y, f.x);
}
Mat3 ours_to_matrix_euler(const Inputs& in, std::size_t i) {
    return to_matrix(in.euler[i]);
}
glm::dmat4 glm_euler_angle_xyz(const Inputs& in, std::size_t i) {
    // Euler xyz (a, b, c) is Rx(a) Ry(b) Rz(c), GLM's eulerAngleXYZ(a, b, c).
    const glm::dvec3 e = in.g_euler[i];
    return glm::eulerAngleXYZ(e.x, e.y, e.z);
}
Mat3 ours_to_matrix_quat(const Inputs& in, std::size_t i) {
    return to_matrix(in.quat[i]);
}
glm::dmat3 glm_mat3_cast(const Inputs& in, std::size_t i) {
    return glm::mat3_cast(in.g_quat[i]);
}
Mat3 ours_to_matrix_axis_angle(const Inputs& in, std::size_t i) {
    return to_matrix(in.axis_angle[i]);
}
glm::dmat4 glm_rotate(const Inputs& in, std::size_t i) {
    return glm::rotate(glm::dmat4(1.0), in.g_angle[i], in.g_axis[i]);
}
Mat3 ours_to_matrix_exp(const Inputs& in, std::size_t i) {
    return to_matrix(in.exp_map[i]);
}
glm::dmat3 glm_mat3_cast_exp(const Inputs& in, std::size_t i) {
    // GLM's exp takes the half-angle vector: exp([0, v/2]) = [cos|v|/2, sin(|v|/2) v/|v|].
    return glm::mat3_cast(glm::exp(glm::dquat(0.0, 0.5 * in.g_exp[i])));
}
Quat ours_to_quat_axis_angle(const Inputs& in, std::size_t i) {
    return to_quat(in.axis_angle[i]);
}
glm::dquat glm_angle_axis(const Inputs& in, std::size_t i) {
    return glm::angleAxis(in.g_angle[i], in.g_axis[i]);
}

Quat ours_quat_from_matrix(const Inputs& in, std::size_t i) {
    return quat_from_matrix(in.matrix[i]);
}
glm::dquat glm_quat_cast(const Inputs& in, std::size_t i) {
    return glm::quat_cast(in.g_matrix[i]);
}
FixedAngles ours_fixed_from_matrix(const Inputs& in, std::size_t i) {
    return fixed_from_matrix(in.matrix[i], AxisOrder::xyz());
}
glm::dvec3 glm_extract_zyx(const Inputs& in, std::size_t i) {
    glm::dvec3 r;
    glm::extractEulerAngleZYX(in.g_matrix4[i], r.x, r.y, r.z);
    return r;
}
EulerAngles ours_euler_from_matrix(const Inputs& in, std::size_t i) {
    return euler_from_matrix(in.matrix[i], AxisOrder::xyz());
}
glm::dvec3 glm_extract_xyz(const Inputs& in, std::size_t i) {
    glm::dvec3 r;
    glm::extractEulerAngleXYZ(in.g_matrix4[i], r.x, r.y, r.z);
    return r;
}
AxisAngle ours_axis_angle_from_quat(const Inputs& in, std::size_t i) {
    return axis_angle_from_quat(in.quat[i]);
}
GlmAxisAngle glm_axis_angle(const Inputs& in, std::size_t i) {
    const glm::dquat q = in.g_quat[i];
    return {glm::axis(q), glm::angle(q)};
}
ExpMap ours_exp_from_quat(const Inputs& in, std::size_t i) {
    return exp_from_quat(in.quat[i]);
}
glm::dvec3 glm_log(const Inputs& in, std::size_t i) {
    // log of a unit quaternion is [0, (theta/2) A]: twice its vector part is the exponential map.
    const glm::dquat l = glm::log(in.g_quat[i]);
    return 2.0 * glm::dvec3(l.x, l.y, l.z);
}
NearestRotation ours_nearest_rotation(const Inputs& in, std::size_t i) {
    return nearest_rotation(in.blended[i]);
}
std::optional<Mat3> ours_look_rotation(const Inputs& in, std::size_t i) {
    return look_rotation(in.direction[i]);
}
glm::dmat4 glm_look_at_lh(const Inputs& in, std::size_t i) {
    // A view matrix: its 3x3 part is the transpose (inverse) of look_rotation's, with the same
    // columns u = up x d, v = d x u, w = d.
    return glm::lookAtLH(kGlmOrigin, in.g_direction[i], kGlmUp);
}

// ---- registration -----------------------------------------------------------

// The timing loop: one call per iteration, on input i, cycling. Taking the
// call as a template argument (a function or a lambda's type) keeps it a
// direct call that the compiler may inline, as it would in real code; GLM is
// all inline, ours stops at the library's (non-LTO) function boundary.
template <class Call>
void add(const std::string& name, Call call) {
    benchmark::RegisterBenchmark(name.c_str(), [call](benchmark::State& state) {
        const Inputs& in = inputs();
        std::size_t i = 0;
        for ([[maybe_unused]] auto _ : state) {
            auto result = call(in, i);
            benchmark::DoNotOptimize(result);
            i = next(i);
        }
    });
}
template <auto Fn>
void add(const std::string& name) {
    add(name, [](const Inputs& in, std::size_t i) { return Fn(in, i); });
}

// ---- agreement of each pair -------------------------------------------------
// Not a test (tests/unit/test_glm_agreement.cpp is); only a guard that each pair in
// the table computes the same thing. Compared as rotation matrices where the
// two may legitimately pick different numbers for one rotation (q or -q,
// Euler angles at gimbal lock, an angle above pi).

double max_abs_diff(const Mat3& a, const Mat3& b) {
    return max_abs_difference(a, b);
}
double max_abs_diff(Quat a, Quat b) {
    if (dot(a, b) < 0) b = -b;
    return std::max(
        {std::fabs(a.w - b.w), std::fabs(a.x - b.x), std::fabs(a.y - b.y), std::fabs(a.z - b.z)});
}
double max_abs_diff(Vec3 a, Vec3 b) {
    return std::max({std::fabs(a.x - b.x), std::fabs(a.y - b.y), std::fabs(a.z - b.z)});
}
Vec3 from_glm(glm::dvec3 v) {
    return {v.x, v.y, v.z};
}
Mat3 upper3x3(const glm::dmat4& m) {
    return from_glm(glm::dmat3(m));
}
Mat3 fixed_xyz_matrix(double a, double b, double c) {
    return to_matrix(FixedAngles{AxisOrder::xyz(), Radians(a), Radians(b), Radians(c)});
}
Mat3 euler_xyz_matrix(double a, double b, double c) {
    return to_matrix(EulerAngles{AxisOrder::xyz(), Radians(a), Radians(b), Radians(c)});
}

struct Pair {
    std::string label;
    std::string ours;  // benchmark names
    std::string theirs;
    std::function<double()> max_diff;  // over all kKeys inputs
    std::string note = {};             // printed under the table
};

// Registers both benchmarks (ours only when it is not registered elsewhere)
// and returns the pair.
template <auto Ours, auto Theirs, class Diff>
Pair make_pair(std::string label, std::string ours, std::string theirs, Diff diff,
               bool add_ours = true) {
    if (add_ours) add<Ours>(ours);
    add<Theirs>(theirs);
    return {std::move(label), std::move(ours), std::move(theirs), [diff] {
                const Inputs& in = inputs();
                double d = 0.0;
                for (std::size_t i = 0; i < kKeys; ++i) {
                    if constexpr (std::is_invocable_v<Diff, decltype(Ours(in, i)),
                                                      decltype(Theirs(in, i)), const Inputs&,
                                                      std::size_t>)
                        d = std::max(d, diff(Ours(in, i), Theirs(in, i), in, i));
                    else
                        d = std::max(d, diff(Ours(in, i), Theirs(in, i)));
                }
                return d;
            }};
}

Interpolated ours_interpolate_slerp(const Inputs& in, std::size_t i) {
    return ours_interpolate(in, in.keys.at(Method::Slerp), Method::Slerp, i);
}

std::vector<Pair> register_benchmarks() {
    const Inputs& in = inputs();
    for (Method m : kAllMethods) {
        const std::vector<Orientation>* keys = &in.keys.at(m);
        add("ours/interpolate/" + std::string(method_id(m)),
            [m, keys](const Inputs& inp, std::size_t i) {
                return ours_interpolate(inp, *keys, m, i);
            });
    }
    add("ours/nlerp", [](const Inputs& inp, std::size_t i) {
        return nlerp(inp.quat[i], inp.quat[next(i)], inp.t[i]);
    });
    add("ours/axis_angle_lerp", [](const Inputs& inp, std::size_t i) {
        return axis_angle_lerp(inp.axis_angle[i], inp.axis_angle[next(i)], inp.t[i]);
    });
    add("ours/matrix_lerp", [](const Inputs& inp, std::size_t i) {
        return matrix_lerp(inp.matrix[i], inp.matrix[next(i)], inp.t[i]);
    });
    add("ours/fixed_lerp", [](const Inputs& inp, std::size_t i) {
        return fixed_lerp(inp.fixed[i], inp.fixed[next(i)], inp.t[i]);
    });
    add("ours/euler_lerp", [](const Inputs& inp, std::size_t i) {
        return euler_lerp(inp.euler[i], inp.euler[next(i)], inp.t[i]);
    });
    add<ours_nearest_rotation>("ours/nearest_rotation");

    std::vector<Pair> pairs;
    // GLM's nearest to interpolate(slerp): slerp, then the matrix. Ours is registered above.
    pairs.push_back(make_pair<ours_interpolate_slerp, glm_slerp_mat3_cast>(
        "interpolate(slerp) ~ slerp+mat3_cast", "ours/interpolate/slerp", "glm/slerp_mat3_cast",
        [](const Interpolated& r, const GlmSlerpMatrix& g) {
            return std::max(max_abs_diff(r.matrix, from_glm(g.matrix)),
                            max_abs_diff(r.quat, from_glm(g.quat)));
        },
        false));
    pairs.push_back(make_pair<ours_slerp, glm_slerp>(
        "slerp ~ glm::slerp", "ours/slerp", "glm/slerp",
        [](Quat a, glm::dquat b) { return max_abs_diff(a, from_glm(b)); }));
    pairs.push_back(make_pair<ours_expmap_lerp, glm_mix_dvec3>(
        "expmap_lerp ~ glm::mix(dvec3)", "ours/expmap_lerp", "glm/mix_dvec3",
        [](const ExpMap& a, glm::dvec3 b) { return max_abs_diff(a.v, from_glm(b)); }));
    const auto mat_vs_mat4 = [](const Mat3& a, const glm::dmat4& b) {
        return max_abs_diff(a, upper3x3(b));
    };
    const auto mat_vs_mat3 = [](const Mat3& a, const glm::dmat3& b) {
        return max_abs_diff(a, from_glm(b));
    };
    const auto quat_vs_quat = [](Quat a, glm::dquat b) { return max_abs_diff(a, from_glm(b)); };
    pairs.push_back(make_pair<ours_to_matrix_fixed, glm_euler_angle_zyx>(
        "to_matrix(Fixed xyz) ~ eulerAngleZYX", "ours/to_matrix/FixedAngles_xyz",
        "glm/eulerAngleZYX", mat_vs_mat4));
    pairs.push_back(make_pair<ours_to_matrix_euler, glm_euler_angle_xyz>(
        "to_matrix(Euler xyz) ~ eulerAngleXYZ", "ours/to_matrix/EulerAngles_xyz",
        "glm/eulerAngleXYZ", mat_vs_mat4));
    pairs.push_back(make_pair<ours_to_matrix_quat, glm_mat3_cast>(
        "to_matrix(Quat) ~ mat3_cast", "ours/to_matrix/Quat", "glm/mat3_cast", mat_vs_mat3));
    pairs.push_back(make_pair<ours_to_matrix_axis_angle, glm_rotate>(
        "to_matrix(AxisAngle) ~ rotate", "ours/to_matrix/AxisAngle", "glm/rotate", mat_vs_mat4));
    pairs.push_back(make_pair<ours_to_matrix_exp, glm_mat3_cast_exp>(
        "to_matrix(ExpMap) ~ mat3_cast(exp)", "ours/to_matrix/ExpMap", "glm/mat3_cast_exp",
        mat_vs_mat3));
    pairs.push_back(make_pair<ours_to_quat_axis_angle, glm_angle_axis>(
        "to_quat(AxisAngle) ~ angleAxis", "ours/to_quat/AxisAngle", "glm/angleAxis", quat_vs_quat));
    pairs.push_back(make_pair<ours_quat_from_matrix, glm_quat_cast>(
        "quat_from_matrix ~ quat_cast", "ours/quat_from_matrix", "glm/quat_cast", quat_vs_quat));
    pairs.push_back(make_pair<ours_fixed_from_matrix, glm_extract_zyx>(
        "fixed_from_matrix(xyz) ~ extractZYX", "ours/fixed_from_matrix/xyz",
        "glm/extractEulerAngleZYX", [](const FixedAngles& f, glm::dvec3 g) {  // g is (c, b, a)
            return max_abs_diff(fixed_xyz_matrix(f.a.value, f.b.value, f.c.value),
                                fixed_xyz_matrix(g.z, g.y, g.x));
        }));
    pairs.push_back(make_pair<ours_euler_from_matrix, glm_extract_xyz>(
        "euler_from_matrix(xyz) ~ extractXYZ", "ours/euler_from_matrix/xyz",
        "glm/extractEulerAngleXYZ", [](const EulerAngles& e, glm::dvec3 g) {
            return max_abs_diff(euler_xyz_matrix(e.a.value, e.b.value, e.c.value),
                                euler_xyz_matrix(g.x, g.y, g.z));
        }));
    pairs.push_back(make_pair<ours_axis_angle_from_quat, glm_axis_angle>(
        "axis_angle_from_quat ~ axis+angle", "ours/axis_angle_from_quat", "glm/axis_angle",
        [](const AxisAngle& a, const GlmAxisAngle& g, const Inputs& inp, std::size_t i) {
            // GLM 0.9.9.8's glm::angle(q) returns 2 asin|v| when |w| > cos(1/2), which is wrong for
            // w < 0 (it should be 2 pi minus that): those inputs are left out of the comparison.
            if (inp.quat[i].w < -std::cos(0.5)) return 0.0;
            return max_abs_diff(to_matrix(a),
                                to_matrix(AxisAngle{from_glm(g.axis), Radians(g.angle)}));
        }));
    pairs.back().note =
        "glm::angle (0.9.9.8) is wrong for w < -cos(1/2); those inputs are left out of max|diff|";
    pairs.push_back(make_pair<ours_exp_from_quat, glm_log>(
        "exp_from_quat ~ 2 log", "ours/exp_from_quat", "glm/log",
        [](const ExpMap& a, glm::dvec3 g) {
            return max_abs_diff(to_matrix(a), to_matrix(ExpMap{from_glm(g)}));
        }));
    pairs.push_back(make_pair<ours_look_rotation, glm_look_at_lh>(
        "look_rotation ~ lookAtLH", "ours/look_rotation", "glm/lookAtLH",
        [](const std::optional<Mat3>& r, const glm::dmat4& g) {
            return r ? max_abs_diff(*r, upper3x3(g).transposed()) : HUGE_VAL;
        }));
    return pairs;
}

// ---- the reporter -------------------------------------------------------------

// The console output as usual, and beside it each run's real time per
// iteration, kept for the table of pairs.
class CollectingReporter : public benchmark::ConsoleReporter {
  public:
    using benchmark::ConsoleReporter::ConsoleReporter;

    struct Times {
        std::vector<double> iteration_ns;  // one per repetition reported
        std::optional<double> median_ns;   // benchmark's _median aggregate
        int repetitions = 0;
    };

    void ReportRuns(const std::vector<Run>& runs) override {
        benchmark::ConsoleReporter::ReportRuns(runs);
        for (const Run& run : runs) {
            if (run.error_occurred) continue;
            const double ns =
                run.GetAdjustedRealTime() * (1e9 / benchmark::GetTimeUnitMultiplier(run.time_unit));
            Times& times = times_[run.run_name.str()];
            times.repetitions = std::max(times.repetitions, static_cast<int>(run.repetitions));
            if (run.run_type == Run::RT_Iteration)
                times.iteration_ns.push_back(ns);
            else if (run.aggregate_name == "median" && run.aggregate_unit == benchmark::kTime)
                times.median_ns = ns;
        }
    }

    // The median when benchmark computed one (repetitions > 1), else the one run.
    std::optional<double> ns_per_call(const std::string& name, int* repetitions) const {
        const auto it = times_.find(name);
        if (it == times_.end()) return std::nullopt;
        const Times& t = it->second;
        *repetitions = t.repetitions;
        if (t.median_ns) return t.median_ns;
        if (t.iteration_ns.empty()) return std::nullopt;
        std::vector<double> v = t.iteration_ns;
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    }

  private:
    std::map<std::string, Times> times_;
};

void print_pairs(const CollectingReporter& reporter, const std::vector<Pair>& pairs) {
    std::ostream& out = reporter.GetOutputStream();
    char line[256];
    bool header = false;
    int max_reps = 0;
    std::vector<std::string> notes;
    for (const Pair& p : pairs) {
        int reps_ours = 0, reps_glm = 0;
        const auto ours = reporter.ns_per_call(p.ours, &reps_ours);
        const auto glm_ns = reporter.ns_per_call(p.theirs, &reps_glm);
        if (!ours || !glm_ns) continue;  // only pairs measured in this run
        if (!header) {
            std::snprintf(line, sizeof line, "\n%-40s %12s %12s %9s %9s\n",
                          "ours vs GLM (ns per call)", "ours", "GLM", "ours/GLM", "max|diff|");
            out << line << std::string(86, '-') << '\n';
            header = true;
        }
        max_reps = std::max({max_reps, reps_ours, reps_glm});
        const double diff = p.max_diff();
        std::snprintf(line, sizeof line, "%-40s %12.2f %12.2f %9.2f %9.1e%s\n", p.label.c_str(),
                      *ours, *glm_ns, *ours / *glm_ns, diff, diff > 1e-9 ? "  DISAGREE" : "");
        out << line;
        if (!p.note.empty()) notes.push_back(p.label + ": " + p.note);
    }
    if (!header) {
        out << "\nNo ours/GLM pair was measured in this run (see --benchmark_filter).\n";
        return;
    }
    out << (max_reps > 1 ? "Times are the medians of the " + std::to_string(max_reps) +
                               " repetitions (real time)."
                         : std::string("Times are from a single run (real time); "
                                       "--benchmark_repetitions=5 gives medians."))
        << '\n'
        << "max|diff| is the largest difference between the two results over all " << kKeys
        << " inputs (as rotation matrices where the numbers may differ for one rotation).\n";
    for (const std::string& n : notes)
        out << "  " << n << '\n';
    out << "Note: the ratios are from this one run, and these machines are noisy; rerun before "
           "reading much into "
           "a difference of less than ~15%.\n";
    out.flush();
}

// The value of --NAME=VALUE among the arguments, before benchmark consumes them.
std::optional<std::string_view> flag_value(int argc, char** argv, std::string_view name) {
    for (int k = 1; k < argc; ++k) {
        const std::string_view arg(argv[k]);
        if (arg.size() > name.size() + 3 && arg.substr(0, 2) == "--" &&
            arg.substr(2, name.size()) == name && arg[name.size() + 2] == '=')
            return arg.substr(name.size() + 3);
    }
    return std::nullopt;
}

benchmark::ConsoleReporter::OutputOptions output_options(int argc, char** argv) {
    bool color = isatty(STDOUT_FILENO) != 0;
    if (const auto v = flag_value(argc, argv, "benchmark_color")) {
        if (*v == "true" || *v == "yes" || *v == "1" || *v == "on")
            color = true;
        else if (*v == "false" || *v == "no" || *v == "0" || *v == "off")
            color = false;
    }
    bool tabular = false;
    if (const auto v = flag_value(argc, argv, "benchmark_counters_tabular"))
        tabular = *v == "true" || *v == "yes" || *v == "1" || *v == "on";
    int options = benchmark::ConsoleReporter::OO_None;
    if (color) options |= benchmark::ConsoleReporter::OO_Color;
    if (tabular) options |= benchmark::ConsoleReporter::OO_Tabular;
    return static_cast<benchmark::ConsoleReporter::OutputOptions>(options);
}

}  // namespace

int main(int argc, char** argv) {
    const auto options = output_options(argc, argv);
    if (const auto format = flag_value(argc, argv, "benchmark_format");
        format && *format != "console")
        std::cerr << "attitude_bench_math: --benchmark_format is ignored (the console reporter "
                     "collects the "
                     "pairs); use --benchmark_out=FILE --benchmark_out_format=json for "
                     "machine-readable output\n";
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

    const std::vector<Pair> pairs = register_benchmarks();
    CollectingReporter reporter(options);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    print_pairs(reporter, pairs);
    benchmark::Shutdown();
    return 0;
}
