// Angles with their unit in the type, so that a degrees-for-radians mix-up does
// not compile. People type degrees (command line, scenario files, UI); the code
// computes in radians (SPEC section 1).
#pragma once

#include <numbers>

namespace attitude {

struct Degrees;

struct Radians {
    double value = 0.0;
    constexpr Radians() = default;
    constexpr explicit Radians(double v) : value(v) {}
    constexpr Radians(Degrees d);  // NOLINT: converting is always exact in intent
    friend constexpr Radians operator+(Radians a, Radians b) { return Radians(a.value + b.value); }
    friend constexpr Radians operator-(Radians a, Radians b) { return Radians(a.value - b.value); }
    friend constexpr Radians operator-(Radians a) { return Radians(-a.value); }
    friend constexpr Radians operator*(double s, Radians a) { return Radians(s * a.value); }
    friend constexpr bool operator==(Radians, Radians) = default;
};

struct Degrees {
    double value = 0.0;
    constexpr Degrees() = default;
    constexpr explicit Degrees(double v) : value(v) {}
    constexpr Degrees(Radians r) : value(r.value * (180.0 / std::numbers::pi)) {}  // NOLINT
    friend constexpr bool operator==(Degrees, Degrees) = default;
};

constexpr Radians::Radians(Degrees d) : value(d.value * (std::numbers::pi / 180.0)) {}

constexpr double to_radians(double degrees) {
    return degrees * (std::numbers::pi / 180.0);
}
constexpr double to_degrees(double radians) {
    return radians * (180.0 / std::numbers::pi);
}

namespace literals {
constexpr Degrees operator""_deg(long double v) {
    return Degrees(static_cast<double>(v));
}
constexpr Degrees operator""_deg(unsigned long long v) {
    return Degrees(static_cast<double>(v));
}
constexpr Radians operator""_rad(long double v) {
    return Radians(static_cast<double>(v));
}
}  // namespace literals

}  // namespace attitude
