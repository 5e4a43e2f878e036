// libFuzzer entry point for the orientation spec language (SPEC section 6,
// core/orientation_spec.cpp): any bytes as one spec, as typed after --from or
// written in a scenario's keys. A refusal is not a bug; for a spec that
// parses, what the rest of the program relies on is checked:
//   - its matrix and quaternion are finite and the quaternion is a unit one;
//   - every representation the readouts print (fixed and Euler angles in all
//     twelve orders, axis-angle, exponential map) is finite;
//   - to_spec writes it back as a spec that parses to the same rotation
//     (round-off aside: axes and quaternions are renormalised on the way).
// Any of these broken, a crash or a sanitizer report stops the run.
//
//   tools/fuzz.sh orientation_spec 3600
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/orientation_spec.hpp"
#include "math/mat.hpp"
#include "math/quat.hpp"
#include "math/rotation.hpp"

namespace {

using attitude::Orientation;

bool finite_angles(double a, double b, double c) {
    return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

void check(const Orientation& o) {
    if (!is_finite(o.matrix()) || !is_finite(o.quat())) __builtin_trap();
    if (std::fabs(norm(o.quat()) - 1) > 1e-12) __builtin_trap();
    for (const auto& order : attitude::AxisOrder::all()) {
        const auto f = o.fixed(order);
        const auto e = o.euler(order);
        if (!finite_angles(f.a.value, f.b.value, f.c.value) ||
            !finite_angles(e.a.value, e.b.value, e.c.value))
            __builtin_trap();
    }
    const auto aa = o.axis_angle();
    if (!is_finite(aa.axis) || !std::isfinite(aa.angle.value)) __builtin_trap();
    if (!is_finite(o.exp_map().v)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view spec(reinterpret_cast<const char*>(data), size);
    auto parsed = attitude::parse_orientation_spec(spec);
    if (!parsed) {
        if (parsed.error().message.empty()) __builtin_trap();  // a refusal must say why
        return 0;
    }
    check(*parsed);
    const std::string written = attitude::to_spec(*parsed);
    auto again = attitude::parse_orientation_spec(written);
    if (!again) __builtin_trap();  // what we write, we read
    if (again->representation() != parsed->representation()) __builtin_trap();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::fabs(again->matrix()(i, j) - parsed->matrix()(i, j)) > 1e-9) __builtin_trap();
    return 0;
}
