#include "core/orientation_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/numbers.hpp"

namespace attitude {

namespace {

// kMaxAngleDegrees: core/numbers.hpp, shared with the viewer's key forms.

std::vector<std::string_view> split(std::string_view s, char sep) {
    std::vector<std::string_view> parts;
    size_t start = 0;
    while (true) {
        const size_t k = s.find(sep, start);
        parts.push_back(
            s.substr(start, k == std::string_view::npos ? std::string_view::npos : k - start));
        if (k == std::string_view::npos) return parts;
        start = k + 1;
    }
}

std::optional<Vec3> unit(Vec3 v) {
    return unit_vector(v);
}

Result<Vec3> vec3(std::string_view text, const char* what) {
    auto list = parse_number_list(text, 3);
    if (!list) return error(std::string(what) + ": " + list.error().message);
    return Vec3{(*list)[0], (*list)[1], (*list)[2]};
}

Result<Radians> angle(double degrees, const char* what) {
    if (const std::string problem = angle_degrees_problem(degrees); !problem.empty())
        return error(std::string(what) + ": " + problem);
    return Radians(Degrees(degrees));
}

// The shortest decimal that reads back as the same double, written plainly
// (90, not 9e+01).
std::string spec_number(double v) {
    return shortest(v, NumberLayout::Plain);
}

// An angle in degrees, as short as it can be while it still converts to the
// same radians: 30 degrees is stored as 0.5235987755982988 rad, whose exact
// degrees are 29.999999999999996, and "30" gives that double back.
// The degrees-to-radians map is not onto: at large angles r * 180 / pi
// rounds to a degree value that maps back to a neighbour of r, and no
// shorter string does better (fuzz_orientation_spec found 9e8 degrees). The
// angle came from some degrees value, within a few ulps of that one, so the
// neighbours are tried too, at full precision, before giving up.
std::string fmt_degrees(Radians r) {
    const double degrees = Degrees(r).value;
    const auto same_radians = [&](double d) { return Radians(Degrees(d)).value == r.value; };
    if (std::string text = shortest_where(degrees, NumberLayout::Plain, same_radians);
        !text.empty())
        return text;
    double below = degrees, above = degrees;
    for (int step = 0; step < 16; ++step) {
        below = std::nextafter(below, -HUGE_VAL);
        above = std::nextafter(above, HUGE_VAL);
        for (double candidate : {below, above})
            if (Radians(Degrees(candidate)).value == r.value) return spec_number(candidate);
    }
    return spec_number(degrees);
}

Result<Orientation> parse_angles(std::string_view kind,
                                 const std::vector<std::string_view>& parts) {
    const std::string k(kind);
    if (parts.size() != 3) return error(k + ": expected " + k + ":ORDER:a,b,c");
    const auto order = AxisOrder::parse(parts[1]);
    if (!order)
        return error(k + ": unknown order '" + std::string(parts[1]) +
                     "' (valid: xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy zxz zyz)");
    auto list = parse_number_list(parts[2], 3);
    if (!list) return error(k + " angles: " + list.error().message);
    Radians r[3];
    const char* names[] = {"angle a", "angle b", "angle c"};
    for (size_t i = 0; i < 3; ++i) {
        auto a = angle((*list)[i], names[i]);
        if (!a) return error(k + ": " + a.error().message);
        r[i] = *a;
    }
    if (kind == "fixed") return Orientation(FixedAngles{*order, r[0], r[1], r[2]});
    return Orientation(EulerAngles{*order, r[0], r[1], r[2]});
}

}  // namespace

std::string_view orientation_spec_help() {
    return "fixed:ORDER:a,b,c | euler:ORDER:a,b,c | axis:x,y,z:deg | quat:w,x,y,z | exp:x,y,z | "
           "matrix:m00,...,m22 | look:dx,dy,dz[:ux,uy,uz]";
}

Result<Orientation> parse_orientation_spec(std::string_view spec) {
    if (spec.empty())
        return error("empty orientation (expected " + std::string(orientation_spec_help()) + ")");
    const auto parts = split(spec, ':');
    const std::string_view kind = parts[0];
    if (parts.size() < 2)
        return error("'" + std::string(spec) + "' is not an orientation (expected " +
                     std::string(orientation_spec_help()) + ")");

    if (kind == "fixed" || kind == "euler") return parse_angles(kind, parts);

    if (kind == "axis") {
        if (parts.size() != 3) return error("axis: expected axis:x,y,z:deg");
        auto axis = vec3(parts[1], "axis");
        if (!axis) return axis.error();
        const auto a = unit(*axis);
        if (!a) return error("axis: the axis is zero");
        auto deg = parse_number(parts[2]);
        if (!deg) return error("axis angle: " + deg.error().message);
        auto r = angle(*deg, "axis angle");
        if (!r) return r.error();
        return Orientation(AxisAngle{*a, *r});
    }
    if (kind == "quat") {
        if (parts.size() != 2) return error("quat: expected quat:w,x,y,z");
        auto list = parse_number_list(parts[1], 4);
        if (!list) return error("quat: " + list.error().message);
        const auto& c = *list;
        const double m =
            std::max({std::fabs(c[0]), std::fabs(c[1]), std::fabs(c[2]), std::fabs(c[3])});
        if (!(m > 0)) return error("quat: the zero quaternion is not a rotation");
        return Orientation(normalized(Quat{c[0] / m, c[1] / m, c[2] / m, c[3] / m}));
    }
    if (kind == "exp") {
        if (parts.size() != 2) return error("exp: expected exp:x,y,z (radians)");
        auto v = vec3(parts[1], "exp");
        if (!v) return v.error();
        if (length(*v) > to_radians(kMaxAngleDegrees))
            return error("exp: the vector is out of range (its length is the angle in radians)");
        return Orientation(ExpMap{*v});
    }
    if (kind == "matrix") {
        if (parts.size() != 2)
            return error("matrix: expected matrix:m00,m01,m02,m10,m11,m12,m20,m21,m22");
        auto list = parse_number_list(parts[1], 9);
        if (!list) return error("matrix: " + list.error().message);
        Mat3 m;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                m(i, j) = (*list)[static_cast<size_t>(3 * i + j)];
        if (!is_rotation(m, 1e-6)) {
            char buf[200];
            std::snprintf(
                buf, sizeof buf,
                "matrix: not a rotation (needs orthonormal rows with determinant +1 within "
                "1e-6; ‖MᵀM − I‖_F = %.3g, det = %.9g)",
                orthonormality_error(m), m.determinant());
            return error(buf);
        }
        return Orientation(m);
    }
    if (kind == "look") {
        if (parts.size() != 2 && parts.size() != 3)
            return error("look: expected look:dx,dy,dz or look:dx,dy,dz:ux,uy,uz");
        auto d = vec3(parts[1], "look direction");
        if (!d) return d.error();
        Vec3 up{0, 1, 0};
        if (parts.size() == 3) {
            auto u = vec3(parts[2], "look up hint");
            if (!u) return u.error();
            up = *u;
        }
        const auto dn = unit(*d);
        if (!dn) return error("look: the direction is zero");
        const auto un = unit(up);
        if (!un) return error("look: the up hint is zero");
        const auto m = look_rotation(*dn, *un);
        if (!m)
            return error(
                "look: the direction is parallel to the up hint, so the up (+y) axis is undefined; "
                "give another hint, e.g. look:" +
                std::string(parts[1]) + ":0,0,1");
        return Orientation(DirectionCosines{*d, up, *m});
    }
    return error("unknown orientation kind '" + std::string(kind) + "' (expected " +
                 std::string(orientation_spec_help()) + ")");
}

std::string to_spec(const Orientation& o) {
    const auto three = [](double a, double b, double c) {
        return spec_number(a) + "," + spec_number(b) + "," + spec_number(c);
    };
    const auto angles = [](Radians a, Radians b, Radians c) {
        return fmt_degrees(a) + "," + fmt_degrees(b) + "," + fmt_degrees(c);
    };
    struct Writer {
        decltype(three)& t;
        decltype(angles)& d;
        std::string operator()(const FixedAngles& f) const {
            return "fixed:" + f.order.name() + ":" + d(f.a, f.b, f.c);
        }
        std::string operator()(const EulerAngles& e) const {
            return "euler:" + e.order.name() + ":" + d(e.a, e.b, e.c);
        }
        std::string operator()(const AxisAngle& a) const {
            return "axis:" + t(a.axis.x, a.axis.y, a.axis.z) + ":" + fmt_degrees(a.angle);
        }
        std::string operator()(const Quat& q) const {
            return "quat:" + spec_number(q.w) + "," + t(q.x, q.y, q.z);
        }
        std::string operator()(const ExpMap& e) const { return "exp:" + t(e.v.x, e.v.y, e.v.z); }
        std::string operator()(const Mat3& m) const {
            std::string s = "matrix:";
            for (int i = 0; i < 3; ++i)
                s += t(m(i, 0), m(i, 1), m(i, 2)) + (i < 2 ? "," : "");
            return s;
        }
        std::string operator()(const DirectionCosines& l) const {
            return "look:" + t(l.direction.x, l.direction.y, l.direction.z) + ":" +
                   t(l.up_hint.x, l.up_hint.y, l.up_hint.z);
        }
    };
    return std::visit(Writer{three, angles}, o.form());
}

}  // namespace attitude
