// Keyframe sequences: n >= 2 keys at strictly increasing times, sampled by
// every two-key method piecewise and by the orientation curves of SPEC
// section 9 (bezier-slerp, squad, rotation-spline, fixed-catmull-rom and
// glTF's three rotation samplers), with the angular velocity and angular
// acceleration of each curve in the world frame. docs/curves/ has a page
// per curve: its formula, its source, what it shows and its pitfall.
//
//   Keyframe, CubicTangents       one key; glTF CUBICSPLINE's tangents of one key
//   Curve, SequenceMethod         which curve (a piecewise method is Curve::Piecewise)
//   sequence_problem              why keys do not make a sequence, or ""
//   Sequence                      the keys with everything the curves precompute
//   Sequence::sample              one time: orientation, segment, angular velocity
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "math/interpolate.hpp"

namespace attitude {

struct Keyframe {
    double time = 0;
    Orientation key;
};

// glTF's CUBICSPLINE sampler stores an in-tangent and an out-tangent with
// each key: 4-vectors in quaternion units per second, not rotations.
struct CubicTangents {
    Quat in{0, 0, 0, 0}, out{0, 0, 0, 0};
};

enum class Curve {
    Piecewise,        // a two-key method (SequenceMethod::method) on each segment
    BezierSlerp,      // "bezier-slerp": Shoemake 1985, de Casteljau with slerp
    Squad,            // "squad": Shoemake 1987
    RotationSpline,   // "rotation-spline": R_i exp(theta_i(t)), C2 (McEnnan)
    FixedCatmullRom,  // "fixed-catmull-rom": per-angle cubic Hermite curves
    GltfStep,         // "gltf-step"
    GltfLinear,       // "gltf-linear"
    GltfCubicSpline,  // "gltf-cubicspline": needs CubicTangents
};

struct SequenceMethod {
    Curve curve = Curve::Piecewise;
    Method method = Method::Slerp;  // for Curve::Piecewise only
    friend bool operator==(const SequenceMethod&, const SequenceMethod&) = default;
};

inline constexpr std::array<Curve, 7> kCurves = {
    Curve::BezierSlerp, Curve::Squad,      Curve::RotationSpline, Curve::FixedCatmullRom,
    Curve::GltfStep,    Curve::GltfLinear, Curve::GltfCubicSpline};

// The id of a piecewise method is its method's ("slerp"); a curve's is the
// one listed with Curve.
std::string_view sequence_method_id(SequenceMethod m);
std::optional<SequenceMethod> parse_sequence_method(std::string_view id);

// How a sample's angular velocity and acceleration were found: from the
// curve's own formula, or by central differences in the segment's parameter
// u on the segment's formula (which extends past [0, 1], so a key's sample is
// the one-sided derivative of the segment that starts there): the 7-point
// stencils of sixth order, with steps 4e-3 (velocity) and 8e-3
// (acceleration) divided by the curve's speed in u (radians per unit u)
// where that is above 1; errors near 1e-12 and 1e-10 relative (measured
// against rotation-spline's analytic derivatives).
enum class Derivative { Analytic, CentralDifference };

struct SequenceSample {
    double time = 0;
    std::size_t segment = 0;  // keys segment and segment + 1
    double u = 0;             // (time - t_i) / (t_{i+1} - t_i)
    Interpolated result;
    Vec3 angular_velocity;      // world frame, radians per unit of the keys' time
    Vec3 angular_acceleration;  // world frame, radians per unit of time squared
    Derivative derivative = Derivative::Analytic;
};

// Why `keys` do not make a sequence ("needs at least two keys", "key 3: its
// time 1.5 is not after key 2's 1.5", "key 0: its time is not finite"), or
// "" when they do. Keys are counted from 0.
std::string sequence_problem(std::span<const Keyframe> keys);

class Sequence {
  public:
    // `keys` must pass sequence_problem; `tangents` is empty or has one entry
    // per key (for gltf-cubicspline). With QuatPath::LongWay every segment of
    // the quaternion curves goes the long way (consecutive quaternions are
    // put in opposite hemispheres, q_{i+1} . q_i <= 0); rotation-spline,
    // defined on rotation matrices through the principal logarithm, and
    // fixed-catmull-rom, on angles, do not depend on it.
    Sequence(std::vector<Keyframe> keys, InterpolationOptions options = {},
             std::vector<CubicTangents> tangents = {});

    const std::vector<Keyframe>& keys() const { return keys_; }
    const InterpolationOptions& options() const { return options_; }
    double start_time() const { return keys_.front().time; }
    double end_time() const { return keys_.back().time; }
    bool has_cubic_tangents() const { return !tangents_.empty(); }

    // The keys' unit quaternions with the signs of SPEC section 9.
    std::span<const Quat> quats() const { return quats_; }
    // rotation-spline's angular rate at each key, in the key's own (body)
    // frame: the solution of the continuity conditions.
    std::span<const Vec3> spline_body_rates() const { return spline_rates_; }
    // Newton iterations the rotation spline took (tests and benchmarks).
    int spline_iterations() const { return spline_iterations_; }

    // The segment holding `time`: i with t_i <= time < t_{i+1}, the last
    // segment at the last key; times outside the keys are clamped to them.
    std::size_t segment_at(double time) const;

    // The orientation alone at `time` (clamped), without the derivatives:
    // what a renderer needs each frame.
    Interpolated value(SequenceMethod m, double time) const;

    // The curve at `time` (clamped to [start_time, end_time]).
    // gltf-cubicspline without tangents samples with zero tangents.
    SequenceSample sample(SequenceMethod m, double time) const;
    // Segment i at parameter u in [0, 1] (clamped): at u = 1 the end of that
    // segment, so that both sides of an interior key can be compared.
    SequenceSample sample_segment(SequenceMethod m, std::size_t segment, double u) const;

  private:
    Interpolated segment_value(SequenceMethod m, std::size_t i, double u) const;
    void prepare_bezier();
    void prepare_squad();
    void prepare_rotation_spline();
    void prepare_fixed_angles();

    std::vector<Keyframe> keys_;
    InterpolationOptions options_;
    std::vector<CubicTangents> tangents_;
    std::vector<Quat> quats_;
    std::vector<Quat> bezier_a_, bezier_b_;  // Shoemake's inner control points
    std::vector<Quat> squad_s_;              // squad's s_i
    std::vector<Vec3> spline_theta_;       // per segment: log(R_i^-1 R_{i+1}) as a rotation vector
    std::vector<Vec3> spline_rates_;       // per key: body angular rate
    std::vector<Vec3> spline_end_slopes_;  // per segment: theta'(h) = J_r(Theta)^-1 w_{i+1}
    int spline_iterations_ = 0;
    std::vector<std::array<double, 3>> angles_;     // fixed angles, unwrapped (radians)
    std::vector<std::array<double, 3>> tangents3_;  // their Catmull-Rom tangents per unit time
};

}  // namespace attitude
