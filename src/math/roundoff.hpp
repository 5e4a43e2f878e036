// The chapter's round-off experiment (section 2.1.8, Figures 2.11 to 2.13): a
// moon orbiting the earth, animated three ways, in float or in double, and
// measured against the exact orbit.
#pragma once

#include <cmath>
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
    double orbit_radius = 10.0;       // the moon's centre starts at (r, 0, 0)
    double moon_radius = 1.0;
    // A ring of points in the moon's own xz plane: not the orbit's plane, so
    // that errors in x and y break its planarity (a rotation about z leaves z
    // exact).
    int moon_points = 16;
    int frames_per_orbit = 360;
    long frames = 100000;
    int sample_every = 1000;          // frames between measurements
    bool orthonormalize_each_frame = false;  // UpdateMatrix only: the chapter's cross-product fix
};

struct OrbitSample {
    long frame = 0;
    double drift = 0;            // max distance of a point from its exact position
    double coplanarity = 0;      // max distance of a point from the plane of the first three
    double orthonormality = 0;   // ‖MᵀM − I‖_F of the rotation in use (0 for TransformPoints)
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
    for (const auto& q : p) worst = std::fmax(worst, std::fabs(dot(d(q) - a, n)));
    return worst;
}
}  // namespace detail

// Runs one approach in scalar type T. The exact reference is computed in long
// double from the frame number, so its own error is far below float's and
// double's.
template <class T>
std::vector<OrbitSample> run_orbit(OrbitApproach approach, const OrbitSetup& s) {
    using V = Vec3T<T>;
    std::vector<V> object;  // the moon around its own centre, in its xz plane
    for (int k = 0; k < s.moon_points; ++k) {
        const double a = 2.0 * std::numbers::pi * k / s.moon_points;
        object.push_back({T(s.moon_radius * std::cos(a)), T(0), T(s.moon_radius * std::sin(a))});
    }
    const V offset{T(s.orbit_radius), T(0), T(0)};
    const T delta = T(2.0 * std::numbers::pi / s.frames_per_orbit);
    const Mat3T<T> step = detail::rotation_z(delta);

    std::vector<V> world(object.size());
    for (size_t k = 0; k < object.size(); ++k) world[k] = object[k] + offset;
    Mat3T<T> rotation = Mat3T<T>::identity();  // the matrix's 3x3 part
    V translation = offset;                    // and its translation column
    T angle = T(0);

    std::vector<OrbitSample> samples;
    for (long frame = 1; frame <= s.frames; ++frame) {
        switch (approach) {
            case OrbitApproach::TransformPoints:
                for (auto& p : world) p = step * p;
                break;
            case OrbitApproach::UpdateMatrix:
                rotation = step * rotation;
                translation = step * translation;
                if (s.orthonormalize_each_frame)
                    rotation = orthonormalized_cross(rotation).value_or(rotation);
                for (size_t k = 0; k < object.size(); ++k) world[k] = rotation * object[k] + translation;
                break;
            case OrbitApproach::RebuildFromAngle:
                angle = angle + delta;
                rotation = detail::rotation_z(angle);
                translation = rotation * offset;
                for (size_t k = 0; k < object.size(); ++k) world[k] = rotation * object[k] + translation;
                break;
        }
        if (frame % s.sample_every != 0 && frame != s.frames) continue;

        OrbitSample sample;
        sample.frame = frame;
        const long double exact_angle =
            2.0L * std::numbers::pi_v<long double> * static_cast<long double>(frame % s.frames_per_orbit) /
            s.frames_per_orbit;
        const long double c = std::cos(exact_angle), sn = std::sin(exact_angle);
        for (size_t k = 0; k < object.size(); ++k) {
            const long double ox = static_cast<long double>(s.moon_radius) *
                                       std::cos(2.0L * std::numbers::pi_v<long double> * k / s.moon_points) +
                                   static_cast<long double>(s.orbit_radius);
            const long double oz = static_cast<long double>(s.moon_radius) *
                                   std::sin(2.0L * std::numbers::pi_v<long double> * k / s.moon_points);
            const long double ex = c * ox, ey = sn * ox;
            const long double dx = static_cast<long double>(world[k].x) - ex;
            const long double dy = static_cast<long double>(world[k].y) - ey;
            const long double dz = static_cast<long double>(world[k].z) - oz;
            sample.drift = std::fmax(sample.drift, static_cast<double>(std::sqrt(dx * dx + dy * dy + dz * dz)));
        }
        sample.coplanarity = detail::coplanarity(world);
        if (approach != OrbitApproach::TransformPoints)
            sample.orthonormality = static_cast<double>(orthonormality_error(rotation));
        samples.push_back(sample);
    }
    return samples;
}

}  // namespace attitude
