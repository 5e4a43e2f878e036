// The chapter's round-off experiment (section 2.1.8, Figures 2.11 to 2.13): a
// moon orbiting the earth, animated three ways, in float or in double, and
// measured against the exact orbit.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "math/mat.hpp"
#include "math/orthonormalize.hpp"

namespace attitude {

enum class OrbitApproach {
    TransformPoints,   // Figure 2.11: rotate the world-space points by a delta each frame
    UpdateMatrix,      // Figure 2.12: premultiply the object-to-world matrix by a delta each frame
    RebuildFromAngle,  // Figure 2.13: accumulate the angle, build the matrix anew each frame
};

struct OrbitSetup {
    double orbit_radius = 10.0;  // the moon's centre starts at (r, 0, 0)
    double moon_radius = 1.0;
    // A ring of points in the moon's own xz plane: not the orbit's plane, so
    // that errors in x and y break its planarity (a rotation about z leaves z
    // exact).
    int moon_points = 16;
    int frames_per_orbit = 360;
    long frames = 100000;
    int sample_every = 1000;                 // frames between measurements
    bool orthonormalize_each_frame = false;  // UpdateMatrix only: the chapter's cross-product fix
};

struct OrbitSample {
    long frame = 0;
    double drift = 0;           // max distance of a point from its exact position
    double coplanarity = 0;     // max distance of a point from the plane of the first three
    double orthonormality = 0;  // ‖MᵀM − I‖_F of the rotation in use (0 for TransformPoints)
};

namespace detail {
template <class T>
Mat3T<T> rotation_z(T angle) {
    const T c = std::cos(angle), s = std::sin(angle);
    return Mat3T<T>::from_rows({c, -s, 0}, {s, c, 0}, {0, 0, 1});
}

template <class T>
double coplanarity(const std::vector<Vec3T<T>>& p) {
    const Vec3T<double> a{double(p[0].x), double(p[0].y), double(p[0].z)};
    const auto d = [](Vec3T<T> v) { return Vec3T<double>{double(v.x), double(v.y), double(v.z)}; };
    const Vec3T<double> n = normalized(cross(d(p[1]) - a, d(p[2]) - a));
    double worst = 0;
    for (const auto& q : p)
        worst = std::fmax(worst, std::fabs(dot(d(q) - a, n)));
    return worst;
}
}  // namespace detail

// The state of a run after a given frame, for drawing it: where the moon's
// points are, the matrix in use, and the exact counterparts of both.
struct OrbitState {
    long frame = 0;
    OrbitSample sample;  // the measures at this frame, exactly as run_orbit reports them
    // run_orbit's ring of points, in world space, as computed and exact.
    std::vector<Vec3T<double>> ring, exact_ring;
    // The caller's extra object-space points (e.g. a model's vertices), carried
    // the same way as the ring: stepped every frame by TransformPoints, through
    // the matrix in use by the other two.
    std::vector<Vec3T<double>> points, exact_points;
    // The object-to-world transform in use (3x3 part and translation);
    // TransformPoints has none and leaves these at the identity and zero.
    Mat3T<double> rotation = Mat3T<double>::identity();
    Vec3T<double> translation{};
    // The exact orbit's transform at this frame: Rz(2 pi (frame mod
    // frames_per_orbit) / frames_per_orbit), and that times (r, 0, 0).
    Mat3T<double> exact_rotation = Mat3T<double>::identity();
    Vec3T<double> exact_translation{};
    bool has_matrix = false;  // false for TransformPoints
};

namespace detail {

// One run of the experiment, frame by frame. run_orbit and run_orbit_states
// both drive it, so their numbers are the same numbers.
template <class T>
class OrbitRun {
  public:
    using V = Vec3T<T>;

    OrbitRun(OrbitApproach approach, const OrbitSetup& s, const std::vector<Vec3T<double>>& extra)
        : approach_(approach),
          s_(s),
          offset_{T(s.orbit_radius), T(0), T(0)},
          delta_(T(2.0 * std::numbers::pi / s.frames_per_orbit)),
          step_(rotation_z(delta_)) {
        for (int k = 0; k < s.moon_points;
             ++k) {  // the moon around its own centre, in its xz plane
            const double a = 2.0 * std::numbers::pi * k / s.moon_points;
            object_.push_back(
                {T(s.moon_radius * std::cos(a)), T(0), T(s.moon_radius * std::sin(a))});
        }
        ring_count_ = object_.size();
        for (const auto& p : extra)
            object_.push_back({T(p.x), T(p.y), T(p.z)});
        world_.resize(object_.size());
        for (size_t k = 0; k < object_.size(); ++k)
            world_[k] = object_[k] + offset_;
    }

    // Frame `frame` (1, 2, ...); the world points are brought up to date only
    // where `need_points` asks, since the matrix approaches can compute them at
    // any time from the matrix.
    void advance(bool need_points) {
        switch (approach_) {
            case OrbitApproach::TransformPoints:
                for (auto& p : world_)
                    p = step_ * p;
                break;
            case OrbitApproach::UpdateMatrix:
                rotation_ = step_ * rotation_;
                translation_ = step_ * translation_;
                if (s_.orthonormalize_each_frame)
                    rotation_ = orthonormalized_cross(rotation_).value_or(rotation_);
                break;
            case OrbitApproach::RebuildFromAngle:
                angle_ = angle_ + delta_;
                rotation_ = rotation_z(angle_);
                translation_ = rotation_ * offset_;
                break;
        }
        if (need_points && approach_ != OrbitApproach::TransformPoints)
            for (size_t k = 0; k < object_.size(); ++k)
                world_[k] = rotation_ * object_[k] + translation_;
    }

    // The exact position of object point k at `frame`, in long double from the
    // frame number, so that its own error is far below float's and double's.
    Vec3T<long double> exact(size_t k, long frame, const Vec3T<double>* extra) const {
        long double ox, oy, oz;
        if (k < ring_count_) {
            const long double a = 2.0L * std::numbers::pi_v<long double> * k / s_.moon_points;
            ox = static_cast<long double>(s_.moon_radius) * std::cos(a);
            oy = 0;
            oz = static_cast<long double>(s_.moon_radius) * std::sin(a);
        } else {
            ox = static_cast<long double>(extra->x);
            oy = static_cast<long double>(extra->y);
            oz = static_cast<long double>(extra->z);
        }
        ox += static_cast<long double>(s_.orbit_radius);
        const long double angle = exact_angle(frame), c = std::cos(angle), sn = std::sin(angle);
        return {c * ox - sn * oy, sn * ox + c * oy, oz};
    }

    long double exact_angle(long frame) const {
        return 2.0L * std::numbers::pi_v<long double> *
               static_cast<long double>(frame % s_.frames_per_orbit) / s_.frames_per_orbit;
    }

    // The measures of OrbitSample over the ring, at `frame`; the ring's world
    // points must be up to date.
    OrbitSample measure(long frame) const {
        OrbitSample sample;
        sample.frame = frame;
        for (size_t k = 0; k < ring_count_; ++k) {
            const Vec3T<long double> e = exact(k, frame, nullptr);
            const long double dx = static_cast<long double>(world_[k].x) - e.x;
            const long double dy = static_cast<long double>(world_[k].y) - e.y;
            const long double dz = static_cast<long double>(world_[k].z) - e.z;
            sample.drift = std::fmax(sample.drift,
                                     static_cast<double>(std::sqrt(dx * dx + dy * dy + dz * dz)));
        }
        sample.coplanarity = coplanarity(std::vector<V>(
            world_.begin(), world_.begin() + static_cast<std::ptrdiff_t>(ring_count_)));
        if (approach_ != OrbitApproach::TransformPoints)
            sample.orthonormality = static_cast<double>(orthonormality_error(rotation_));
        return sample;
    }

    OrbitState state(long frame, const std::vector<Vec3T<double>>& extra) const {
        OrbitState st;
        st.frame = frame;
        st.sample = measure(frame);
        const auto d = [](auto v) { return Vec3T<double>{double(v.x), double(v.y), double(v.z)}; };
        for (size_t k = 0; k < object_.size(); ++k) {
            const Vec3T<double> e =
                d(exact(k, frame, k < ring_count_ ? nullptr : &extra[k - ring_count_]));
            (k < ring_count_ ? st.ring : st.points).push_back(d(world_[k]));
            (k < ring_count_ ? st.exact_ring : st.exact_points).push_back(e);
        }
        st.has_matrix = approach_ != OrbitApproach::TransformPoints;
        if (st.has_matrix) {
            st.rotation = cast<double>(rotation_);
            st.translation = d(translation_);
        }
        const long double angle = exact_angle(frame);
        st.exact_rotation = rotation_z(static_cast<double>(angle));
        st.exact_translation = st.exact_rotation * Vec3T<double>{s_.orbit_radius, 0, 0};
        return st;
    }

  private:
    OrbitApproach approach_;
    OrbitSetup s_;
    V offset_;
    T delta_;
    Mat3T<T> step_;
    std::vector<V> object_, world_;  // the ring first, then the extra points
    size_t ring_count_ = 0;
    Mat3T<T> rotation_ = Mat3T<T>::identity();  // the matrix's 3x3 part
    V translation_ = offset_;                   // and its translation column
    T angle_ = T(0);
};

}  // namespace detail

// Runs one approach in scalar type T. The exact reference is computed in long
// double from the frame number, so its own error is far below float's and
// double's.
template <class T>
std::vector<OrbitSample> run_orbit(OrbitApproach approach, const OrbitSetup& s) {
    detail::OrbitRun<T> run(approach, s, {});
    std::vector<OrbitSample> samples;
    for (long frame = 1; frame <= s.frames; ++frame) {
        const bool sample = frame % s.sample_every == 0 || frame == s.frames;
        run.advance(sample);
        if (sample) samples.push_back(run.measure(frame));
    }
    return samples;
}

// The same run, stopped to look at it after each frame in `at_frames`
// (ascending, each in [0, s.frames]; 0 is the moon's initial placement), with
// `extra_points` (object space, around the moon's centre) carried along. The
// samples are those run_orbit takes at the same frames.
template <class T>
std::vector<OrbitState> run_orbit_states(OrbitApproach approach, const OrbitSetup& s,
                                         const std::vector<Vec3T<double>>& extra_points,
                                         const std::vector<long>& at_frames) {
    detail::OrbitRun<T> run(approach, s, extra_points);
    std::vector<OrbitState> states;
    size_t next = 0;
    for (; next < at_frames.size() && at_frames[next] <= 0; ++next)
        states.push_back(run.state(0, extra_points));
    const long last = at_frames.empty() ? 0 : std::min(at_frames.back(), s.frames);
    for (long frame = 1; frame <= last; ++frame) {
        const bool wanted = next < at_frames.size() && at_frames[next] == frame;
        run.advance(wanted);
        for (; next < at_frames.size() && at_frames[next] == frame; ++next)
            states.push_back(run.state(frame, extra_points));
    }
    return states;
}

}  // namespace attitude
