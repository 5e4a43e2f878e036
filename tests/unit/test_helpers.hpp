// Shared helpers for the unit tests: tolerant comparisons that print both
// values, and seeded random orientations.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "math/interpolate.hpp"
#include "math/rotation.hpp"

namespace attitude::test {

inline std::string str(const Mat3& m) {
    std::ostringstream s;
    s.precision(17);
    for (int i = 0; i < 3; ++i)
        s << "[" << m(i, 0) << ", " << m(i, 1) << ", " << m(i, 2) << "]";
    return s.str();
}
inline std::string str(Vec3 v) {
    std::ostringstream s;
    s.precision(17);
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}
inline std::string str(Quat q) {
    std::ostringstream s;
    s.precision(17);
    s << "[" << q.w << ", " << q.x << ", " << q.y << ", " << q.z << "]";
    return s.str();
}

inline ::testing::AssertionResult MatNear(const Mat3& a, const Mat3& b, double tol) {
    const double d = max_abs_difference(a, b);
    if (d <= tol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "max |a - b| = " << d << " > " << tol << "\n  a = " << str(a) << "\n  b = " << str(b);
}
inline ::testing::AssertionResult VecNear(Vec3 a, Vec3 b, double tol) {
    const double d =
        std::fmax(std::fabs(a.x - b.x), std::fmax(std::fabs(a.y - b.y), std::fabs(a.z - b.z)));
    if (d <= tol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "max |a - b| = " << d << " > " << tol << "\n  a = " << str(a) << "\n  b = " << str(b);
}
// The same rotation: q or -q.
inline ::testing::AssertionResult SameRotation(Quat a, Quat b, double tol) {
    const double d = std::fmin(norm(a - b), norm(a + b));
    if (d <= tol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "|a -+ b| = " << d << " > " << tol << "\n  a = " << str(a) << "\n  b = " << str(b);
}

class Random {
  public:
    explicit Random(std::uint64_t seed) : engine_(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(engine_);
    }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
    // Uniform on SO(3): a normalised 4D Gaussian.
    Quat rotation() {
        std::normal_distribution<double> n;
        Quat q{n(engine_), n(engine_), n(engine_), n(engine_)};
        return normalized(q);
    }
    Vec3 unit_vector() {
        std::normal_distribution<double> n;
        return normalized(Vec3{n(engine_), n(engine_), n(engine_)});
    }
    AxisOrder order() { return AxisOrder::all()[static_cast<size_t>(integer(0, 11))]; }
    // A random key in a random authored form.
    Orientation key() {
        switch (integer(0, 5)) {
            case 0:
                return Orientation(FixedAngles{order(), Radians(uniform(-3.1, 3.1)),
                                               Radians(uniform(-3.1, 3.1)),
                                               Radians(uniform(-3.1, 3.1))});
            case 1:
                return Orientation(EulerAngles{order(), Radians(uniform(-3.1, 3.1)),
                                               Radians(uniform(-3.1, 3.1)),
                                               Radians(uniform(-3.1, 3.1))});
            case 2:
                return Orientation(AxisAngle{unit_vector(), Radians(uniform(-6.0, 6.0))});
            case 3:
                return Orientation(rotation());
            case 4:
                return Orientation(ExpMap{uniform(0.0, 4.0) * unit_vector()});
            default:
                return Orientation(to_matrix(rotation()));
        }
    }
    std::mt19937_64& engine() { return engine_; }

  private:
    std::mt19937_64 engine_;
};

}  // namespace attitude::test
