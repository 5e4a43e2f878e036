// Scenario files: parsing, validation, writing and overrides.
//
// Map of this file:
//   [1] numbers and names in messages
//   [2] Value: one field's value, from JSON or from a --set string
//   [3] the field table: every leaf field, its kind and its checked setter
//   [4] rules between fields
//   [5] JSON prechecks (syntax, duplicates, depth) by a SAX pass
//   [6] parse_scenario: the walk over the table
//   [7] to_json
//   [8] apply_override
//   [9] files, presets, helpers
//
// A setter is the one place a value's rules live: the file and the command line
// both call it, so they accept and reject the same values with the same words.
#include "core/scenario.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <variant>

#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"

namespace attitude {

namespace {

using Json = nlohmann::ordered_json;

// ---- [1] numbers and names in messages ---------------------------------------

std::string join(const std::vector<std::string>& names, const char* sep = ", ") {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i)
        s += (i ? sep : "") + names[i];
    return s;
}

std::string type_phrase(const Json& j) {
    switch (j.type()) {
        case Json::value_t::null:
            return "null";
        case Json::value_t::object:
            return "an object";
        case Json::value_t::array:
            return "an array";
        case Json::value_t::string:
            return "a string";
        case Json::value_t::boolean:
            return "a boolean";
        case Json::value_t::number_integer:
        case Json::value_t::number_unsigned:
        case Json::value_t::number_float:
            return "a number";
        default:
            return "a value of another kind";
    }
}

std::string dump(const Json& j) {
    return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// A value from the user, in quotes, for a message: control characters escaped,
// and cut short at 64 bytes (on a character boundary).
std::string in_quotes(std::string_view text) {
    constexpr size_t kMax = 64;
    const bool cut = text.size() > kMax;
    if (cut) {
        size_t n = kMax;
        while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80)
            --n;
        text = text.substr(0, n);
    }
    std::string out = "'";
    for (char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", u);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + (cut ? "...'" : "'");
}

// "$.observer" + "eye" -> "$.observer.eye"; keys that are not identifiers are quoted.
std::string child_path(const std::string& path, const std::string& key) {
    bool plain = !key.empty() && !std::isdigit(static_cast<unsigned char>(key[0]));
    for (char c : key)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) plain = false;
    if (key.size() > 64) return path + "[" + dump(Json(key.substr(0, 64))) + "...]";
    if (plain) return path + "." + key;
    return path + "[" + dump(Json(key)) + "]";
}
std::string index_path(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
}

// A problem with a value, and the element of an array it is in, if any.
struct Problem {
    std::string message;
    std::optional<size_t> index;
};
using MaybeProblem = std::optional<Problem>;

MaybeProblem problem(std::string message, std::optional<size_t> index = std::nullopt) {
    return Problem{std::move(message), index};
}

// "V is out of range (must be in [lo, hi])", open ends in round brackets.
MaybeProblem check_range(double v, double lo, double hi, bool lo_open, bool hi_open,
                         std::optional<size_t> index = std::nullopt) {
    const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (ok) return std::nullopt;
    return problem(shortest(v) + " is out of range (must be in " + (lo_open ? "(" : "[") +
                       shortest(lo) + ", " + shortest(hi) + (hi_open ? ")" : "]") + ")",
                   index);
}

constexpr size_t kMaxTValues = 1000;
constexpr int kMaxFrames = 10000;
constexpr int kMaxJsonDepth = 64;
constexpr std::uintmax_t kMaxFileBytes = 1u << 20;

// ---- [2] Value ------------------------------------------------------------

enum class Kind {
    Text,             // any string
    Boolean,          // true, false
    Number,           // one finite number
    Integer,          // one number with an integral value
    NullableInteger,  // an integer or null
    NullableNumber,   // a number or null ("null" or "auto" on the command line)
    Vector3,          // three numbers
    NumberList,       // one or more numbers
    Choice,           // a string, checked by the setter (an enum name, a spec, an order)
    MethodList,       // method ids, or the string "all"
    NameList,  // one or more strings, checked by the setter (comma-separated on the command line)
    Colour,    // "#rrggbb", "#rrggbbaa" or four numbers
    Size,      // pixels (a number, or "12px"), points ("9pt"), or null ("auto" on the command line)
};

struct Value {
    bool null = false;
    bool is_text = false;  // MethodList and Colour: given as one string
    bool boolean = false;
    double number = 0;
    std::string text;
    std::vector<double> numbers;
    std::vector<std::string> texts;
};

// A size as typed: "12", "12px" (pixels) or "9pt" (points); the number in
// v.number, the unit ("px" or "pt") in v.text. In a file a string carries
// its unit (a bare number is a JSON number).
MaybeProblem parse_size(const std::string& typed, Value& v, bool unit_required = false) {
    std::string number = typed;
    v.text.clear();
    for (const char* unit : {"pt", "px"}) {
        if (number.size() > 2 && number.compare(number.size() - 2, 2, unit) == 0) {
            number.resize(number.size() - 2);
            while (!number.empty() && number.back() == ' ')
                number.pop_back();
            v.text = unit;
            break;
        }
    }
    if (v.text.empty()) {
        if (unit_required)
            return problem("expected pixels (a number), a size in points (\"9pt\") or null, got " +
                           in_quotes(typed));
        v.text = "px";
    }
    auto n = parse_number(number);
    if (!n)
        return problem(in_quotes(typed) +
                       " is not a size: expected pixels (\"12\" or \"12px\") or points (\"9pt\")");
    v.number = *n;
    return std::nullopt;
}

struct Context {
    std::string base_folder;  // for relative model paths; empty on the command line
};

using Setter = MaybeProblem (*)(Scenario&, const Value&, const Context&);

// ---- [3] the field table ----------------------------------------------------

template <class E>
struct Name {
    E value;
    const char* name;
};

constexpr Name<ModelPlacement> kPlacements[] = {{ModelPlacement::Fit, "fit"},
                                                {ModelPlacement::AsAuthored, "as-authored"}};
constexpr Name<Layout> kLayouts[] = {{Layout::Single, "single"},
                                     {Layout::Row, "row"},
                                     {Layout::Grid, "grid"},
                                     {Layout::Auto, "auto"}};
constexpr Name<FovAxis> kFovAxes[] = {{FovAxis::Vertical, "vertical"},
                                      {FovAxis::Horizontal, "horizontal"}};
constexpr Name<Scenario::ObserverSettings::Framing> kFramings[] = {
    {Scenario::ObserverSettings::Framing::Fixed, "fixed"},
    {Scenario::ObserverSettings::Framing::Fit, "fit"}};
constexpr Name<ArcPlane> kPlanes[] = {{ArcPlane::XY, "xy"}, {ArcPlane::YZ, "yz"}};
constexpr Name<OrbitApproach> kApproaches[] = {
    {OrbitApproach::TransformPoints, "transform-points"},
    {OrbitApproach::UpdateMatrix, "update-matrix"},
    {OrbitApproach::RebuildFromAngle, "rebuild-from-angle"}};
constexpr Name<RoundoffPrecision> kPrecisions[] = {{RoundoffPrecision::Float, "float"},
                                                   {RoundoffPrecision::Double, "double"}};

template <class E, size_t N>
std::string name_of(const Name<E> (&names)[N], E e) {
    for (const auto& n : names)
        if (n.value == e) return n.name;
    return "";
}

template <class E, size_t N>
MaybeProblem choose(const Name<E> (&names)[N], const char* what, const std::string& text, E& out) {
    std::vector<std::string> valid;
    for (const auto& n : names) {
        if (text == n.name) {
            out = n.value;
            return std::nullopt;
        }
        valid.emplace_back(n.name);
    }
    return problem(std::string("unknown ") + what + " " + in_quotes(text) +
                   " (valid: " + join(valid) + ")");
}

MaybeProblem to_vec3(const Value& v, Vec3& out, double max_magnitude) {
    for (size_t i = 0; i < 3; ++i)
        if (std::fabs(v.numbers[i]) > max_magnitude)
            return problem(shortest(v.numbers[i]) + " is out of range (at most " +
                               shortest(max_magnitude) + " in magnitude)",
                           i);
    out = Vec3{v.numbers[0], v.numbers[1], v.numbers[2]};
    return std::nullopt;
}

MaybeProblem to_direction(const Value& v, Vec3& out) {
    Vec3 d;
    if (auto p = to_vec3(v, d, kMaxCoordinate)) return p;
    if (!unit_vector(d)) return problem("the zero vector has no direction");
    out = d;
    return std::nullopt;
}

MaybeProblem to_int(const Value& v, double lo, double hi, int& out) {
    if (auto p = check_range(v.number, lo, hi, false, false)) return p;
    out = static_cast<int>(v.number);
    return std::nullopt;
}

MaybeProblem to_fraction(const Value& v, double& out) {
    if (auto p = check_range(v.number, 0, 1, false, false)) return p;
    out = v.number;
    return std::nullopt;
}

MaybeProblem to_key(const Value& v, std::optional<Orientation>& out) {
    auto o = parse_orientation_spec(v.text);
    if (!o) return problem(o.error().message);
    out = *o;
    return std::nullopt;
}

std::string method_list_text() {
    std::vector<std::string> ids;
    for (Method m : kAllMethods)
        ids.emplace_back(method_id(m));
    return join(ids);
}

MaybeProblem to_methods(const Value& v, std::vector<Method>& out) {
    if (v.is_text) {
        if (v.text != "all")
            return problem("expected a list of method ids, or \"all\"; got " + in_quotes(v.text) +
                           " (write one method as a list of one)");
        out.assign(kAllMethods.begin(), kAllMethods.end());
        return std::nullopt;
    }
    std::vector<Method> methods;  // may be empty when curves are shown (check_between_fields)
    for (size_t i = 0; i < v.texts.size(); ++i) {
        if (v.texts[i] == "all")
            return problem("\"all\" stands alone, not in a list with other ids", i);
        const auto m = parse_method(v.texts[i]);
        if (!m)
            return problem(
                "unknown method " + in_quotes(v.texts[i]) + " (valid: " + method_list_text() + ")",
                i);
        for (Method seen : methods)
            if (seen == *m) return problem(in_quotes(v.texts[i]) + " is listed twice", i);
        methods.push_back(*m);
    }
    out = std::move(methods);
    return std::nullopt;
}

// The curves a scenario shows; gltf-cubicspline only with keys from a glTF
// file's animation, whose tangents it needs (check_between_fields).
constexpr Curve kScenarioCurves[] = {Curve::BezierSlerp,     Curve::Squad,    Curve::RotationSpline,
                                     Curve::FixedCatmullRom, Curve::GltfStep, Curve::GltfLinear,
                                     Curve::GltfCubicSpline};

MaybeProblem to_curves(const Value& v, std::vector<Curve>& out) {
    std::vector<Curve> curves;
    for (size_t i = 0; i < v.texts.size(); ++i) {
        const auto m = parse_sequence_method(v.texts[i]);
        const bool known = m && std::find(std::begin(kScenarioCurves), std::end(kScenarioCurves),
                                          m->curve) != std::end(kScenarioCurves);
        if (!known) {
            std::string why = "unknown curve " + in_quotes(v.texts[i]);
            if (m && m->curve == Curve::Piecewise)
                why = in_quotes(v.texts[i]) + " is a method: list it in methods";
            return problem(why + " (valid: " + curve_list_text() + ")", i);
        }
        if (std::find(curves.begin(), curves.end(), m->curve) != curves.end())
            return problem(in_quotes(v.texts[i]) + " is listed twice", i);
        curves.push_back(m->curve);
    }
    out = std::move(curves);
    return std::nullopt;
}

// keys.from and keys.to: with a sequence, its first and last key.
template <bool First>
MaybeProblem set_end_key(Scenario& s, const Value& v, const Context&) {
    std::optional<Orientation> key;
    if (auto p = to_key(v, key)) return p;
    if (!s.keys.sequence.empty()) {
        auto keys = s.keys.sequence;
        (First ? keys.front() : keys.back()).key = *key;
        set_sequence(s, std::move(keys));
    } else {
        (First ? s.keys.from : s.keys.to) = key;
        s.keys.animation.clear();
    }
    return std::nullopt;
}

// keys.animation: "N" or "N:NODE", checked here; the keys are read from the
// model by scene::read_animation_keys.
MaybeProblem set_animation(Scenario& s, const Value& v, const Context&) {
    const std::string& text = v.text;
    const auto colon = text.find(':');
    const std::string index = text.substr(0, colon);
    const bool digits =
        !index.empty() && index.size() <= 9 &&
        std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits)
        return problem(in_quotes(text) +
                       ": expected N or N:NODE, N an animation index (0, 1, ...)");
    if (colon != std::string::npos && colon + 1 == text.size())
        return problem(in_quotes(text) +
                       ": the node after ':' is empty (give its index or name, or leave out ':')");
    s.keys = Scenario::Keys{};
    s.keys.animation = text;
    return std::nullopt;
}

constexpr size_t kMaxSequenceKeys = 1000;

// One key of the array form, {"time": T, "spec": SPEC}; the problem names
// the field at fault under `path` ("$.keys[2]").
std::optional<std::string> to_keyframe(const Json& j, const std::string& path, Keyframe& out) {
    if (!j.is_object())
        return path + ": expected an object {\"time\": T, \"spec\": SPEC}, got " + type_phrase(j);
    for (const auto& item : j.items())
        if (item.key() != "time" && item.key() != "spec")
            return child_path(path, item.key()) + ": unknown field (valid: time, spec)";
    if (!j.contains("time")) return path + ".time: required (the key's time)";
    if (!j.contains("spec")) return path + ".spec: required (an orientation spec)";
    const Json& t = j["time"];
    if (!t.is_number() || !std::isfinite(t.get<double>()))
        return path + ".time: expected a finite number, got " + type_phrase(t);
    out.time = t.get<double>();
    if (std::fabs(out.time) > kMaxKeyTime)
        return path + ".time: " + shortest(out.time) + " is out of range (at most " +
               shortest(kMaxKeyTime) + " in magnitude)";
    const Json& spec = j["spec"];
    if (!spec.is_string()) return path + ".spec: expected a string, got " + type_phrase(spec);
    auto o = parse_orientation_spec(spec.get<std::string>());
    if (!o) return path + ".spec: " + o.error().message;
    out.key = *o;
    return std::nullopt;
}

// The array form of keys: two or more keys at strictly increasing times.
std::optional<std::string> to_sequence(const Json& j, const std::string& path, Scenario& s) {
    if (j.size() < 2)
        return path + ": a sequence needs at least two keys, got " + std::to_string(j.size());
    if (j.size() > kMaxSequenceKeys)
        return path + ": " + std::to_string(j.size()) + " keys, over the limit of " +
               std::to_string(kMaxSequenceKeys);
    std::vector<Keyframe> keys(j.size());
    for (size_t i = 0; i < j.size(); ++i) {
        if (auto e = to_keyframe(j[i], index_path(path, i), keys[i])) return e;
        if (i > 0 && !(keys[i].time > keys[i - 1].time))
            return index_path(path, i) + ".time: " + shortest(keys[i].time) + " is not after key " +
                   std::to_string(i - 1) + "'s " + shortest(keys[i - 1].time) +
                   " (times must increase strictly)";
    }
    set_sequence(s, std::move(keys));
    return std::nullopt;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

constexpr const char* kColourForms = "#rrggbb, #rrggbbaa, or four numbers r, g, b, a in [0, 1]";

MaybeProblem to_colour(const Value& v, Rgba& out) {
    double c[4] = {0, 0, 0, 1};
    if (v.is_text) {
        const std::string& s = v.text;
        bool ok = (s.size() == 7 || s.size() == 9) && s[0] == '#';
        for (size_t i = 1; ok && i < s.size(); ++i)
            ok = hex_digit(s[i]) >= 0;
        if (!ok) return problem(in_quotes(s) + " is not a colour (expected " + kColourForms + ")");
        for (size_t k = 0; 2 * k + 1 < s.size(); ++k)
            c[k] = (hex_digit(s[2 * k + 1]) * 16 + hex_digit(s[2 * k + 2])) / 255.0;
    } else {
        if (v.numbers.size() != 4)
            return problem("expected " + std::string(kColourForms) + ", got " +
                           std::to_string(v.numbers.size()) + " numbers");
        for (size_t i = 0; i < 4; ++i) {
            if (auto p = check_range(v.numbers[i], 0, 1, false, false, i)) return p;
            c[i] = v.numbers[i];
        }
    }
    out = Rgba{c[0], c[1], c[2], c[3]};
    return std::nullopt;
}

std::string resolve_model_path(const std::string& path, const std::string& base_folder) {
    if (path.rfind("builtin:", 0) == 0 || base_folder.empty()) return path;
    const std::filesystem::path p(path);
    if (p.is_absolute()) return path;
    return (std::filesystem::path(base_folder) / p).lexically_normal().string();
}

struct Field {
    std::string_view key;  // dotted: "observer.fov_deg"
    Kind kind;
    Setter set;
};

// Setters for the plain cases: a member of one of the groups of Scenario.
template <auto Group, auto Member>
MaybeProblem set_flag(Scenario& s, const Value& v, const Context&) {
    (s.*Group).*Member = v.boolean;
    return std::nullopt;
}
template <auto Group, auto Member>
MaybeProblem set_fraction(Scenario& s, const Value& v, const Context&) {
    return to_fraction(v, (s.*Group).*Member);
}
template <auto Group, auto Member>
MaybeProblem set_position(Scenario& s, const Value& v, const Context&) {
    return to_vec3(v, (s.*Group).*Member, kMaxCoordinate);
}
template <auto Member>
MaybeProblem set_arc_angle(Scenario& s, const Value& v, const Context&) {
    if (auto p = check_range(v.number, -360, 360, false, false)) return p;
    (*s.observer_arc).*Member = v.number;
    return std::nullopt;
}
template <auto Group, auto Member, int Lo, int Hi>
MaybeProblem set_int(Scenario& s, const Value& v, const Context&) {
    return to_int(v, Lo, Hi, (s.*Group).*Member);
}

MaybeProblem set_model_path(Scenario& s, const Value& v, const Context& ctx) {
    if (v.text.empty()) return problem("empty path");
    if (v.text.rfind("builtin:", 0) == 0 && v.text != kBuiltinAircraft)
        return problem("unknown built-in model " + in_quotes(v.text) +
                       " (valid: " + std::string(kBuiltinAircraft) + ")");
    s.model.path = resolve_model_path(v.text, ctx.base_folder);
    return std::nullopt;
}

// model.scene and overlays.picked_vertex: an index (0 or more), or null for none.
template <auto Group, auto Member>
MaybeProblem set_index_or_null(Scenario& s, const Value& v, const Context&) {
    std::optional<int>& out = (s.*Group).*Member;
    if (v.null) {
        out.reset();
        return std::nullopt;
    }
    int index = 0;
    if (auto p = to_int(v, 0, std::numeric_limits<int>::max(), index)) return p;
    out = index;
    return std::nullopt;
}

MaybeProblem set_order(Scenario& s, const Value& v, const Context&) {
    const auto order = AxisOrder::parse(v.text);
    if (!order) {
        std::vector<std::string> valid;
        for (const AxisOrder& o : AxisOrder::all())
            valid.push_back(o.name());
        return problem("unknown order " + in_quotes(v.text) + " (valid: " + join(valid) + ")");
    }
    s.order = *order;
    return std::nullopt;
}

MaybeProblem set_t(Scenario& s, const Value& v, const Context&) {
    if (v.numbers.size() > kMaxTValues)
        return problem(std::to_string(v.numbers.size()) + " values is too many (at most " +
                       std::to_string(kMaxTValues) + ")");
    for (size_t i = 0; i < v.numbers.size(); ++i)
        if (auto p = check_range(v.numbers[i], 0, 1, false, false, i)) return p;
    s.t = v.numbers;
    s.frames.reset();
    return std::nullopt;
}

MaybeProblem set_frames(Scenario& s, const Value& v, const Context&) {
    int frames = 0;
    if (auto p = to_int(v, 2, kMaxFrames, frames)) return p;
    s.frames = frames;
    s.t.clear();
    return std::nullopt;
}

MaybeProblem set_up(Scenario& s, const Value& v, const Context&) {
    if (auto p = to_direction(v, s.observer.up)) return p;
    s.observer.tilt_deg.reset();
    return std::nullopt;
}

MaybeProblem set_tilt(Scenario& s, const Value& v, const Context&) {
    if (auto p = check_range(v.number, -360, 360, false, false)) return p;
    s.observer.tilt_deg = v.number;
    s.observer.up = Vec3{0, 1, 0};
    return std::nullopt;
}

MaybeProblem set_fov(Scenario& s, const Value& v, const Context&) {
    if (auto p = check_range(v.number, 0, 180, true, true)) return p;
    s.observer.fov_deg = v.number;
    s.observer.framing =
        Scenario::ObserverSettings::Framing::Fixed;  // the angle given is the angle used
    return std::nullopt;
}

// near, far and the arc's radius: positive lengths.
MaybeProblem to_length(const Value& v, double& out) {
    if (auto p = check_range(v.number, 0, kMaxCoordinate, true, false)) return p;
    out = v.number;
    return std::nullopt;
}

// overlays.label_size and .line_width: pixels in [lo, hi]; points in (0,
// 1000] here, their pixels at image.dpi checked against [lo, hi] by
// check_between_fields (the dpi may come later in the file).
MaybeProblem set_size(const Value& v, double lo, double hi, std::optional<double>& size,
                      SizeUnit& unit) {
    if (v.null) {
        size.reset();
        unit = SizeUnit::Pixels;
        return std::nullopt;
    }
    if (v.text == "pt") {
        if (auto p = check_range(v.number, 0, 1000, true, false))
            return problem(p->message + " (points)");
        size = v.number;
        unit = SizeUnit::Points;
        return std::nullopt;
    }
    if (auto p = check_range(v.number, lo, hi, false, false)) return p;
    size = v.number;
    unit = SizeUnit::Pixels;
    return std::nullopt;
}

MaybeProblem set_samples(Scenario& s, const Value& v, const Context&) {
    if (v.number != 1 && v.number != 2 && v.number != 4 && v.number != 8)
        return problem(shortest(v.number) + " is not a sample count (valid: 1, 2, 4, 8)");
    s.image.samples = static_cast<int>(v.number);
    return std::nullopt;
}

// The round-off experiment's cost grows with frames (transform-points on the
// bundled aircraft: about 0.2 s of CPU per 10^5 frames on the reference
// machine; the renderer also bounds frames times vertices): 10^7 is two
// orders beyond what the chapter's effects need.
constexpr double kMaxRoundoffFrames = 1e7;

MaybeProblem set_approaches(Scenario& s, const Value& v, const Context&) {
    if (v.texts.empty()) return problem("needs at least one approach");
    std::vector<OrbitApproach> approaches;
    for (size_t i = 0; i < v.texts.size(); ++i) {
        OrbitApproach a{};
        if (auto p = choose(kApproaches, "approach", v.texts[i], a)) return problem(p->message, i);
        if (std::find(approaches.begin(), approaches.end(), a) != approaches.end())
            return problem(in_quotes(v.texts[i]) + " is listed twice", i);
        approaches.push_back(a);
    }
    s.roundoff->approaches = std::move(approaches);
    return std::nullopt;
}

using S = Scenario;

const std::vector<Field>& fields() {
    static const std::vector<Field> table = {
        {"name", Kind::Text,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             s.name = v.text;
             return std::nullopt;
         }},
        {"description", Kind::Text,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             s.description = v.text;
             return std::nullopt;
         }},
        {"model.path", Kind::Text, set_model_path},
        {"model.placement", Kind::Choice,
         [](S& s, const Value& v, const Context&) {
             return choose(kPlacements, "placement", v.text, s.model.placement);
         }},
        {"model.scene", Kind::NullableInteger, set_index_or_null<&S::model, &S::Model::scene>},
        {"keys.from", Kind::Choice, set_end_key<true>},
        {"keys.to", Kind::Choice, set_end_key<false>},
        {"keys.animation", Kind::Text, set_animation},
        {"methods", Kind::MethodList,
         [](S& s, const Value& v, const Context&) { return to_methods(v, s.methods); }},
        {"curves", Kind::NameList,
         [](S& s, const Value& v, const Context&) { return to_curves(v, s.curves); }},
        {"order", Kind::Choice, set_order},
        {"long_way", Kind::Boolean,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             s.long_way = v.boolean;
             return std::nullopt;
         }},
        {"t", Kind::NumberList, set_t},
        {"frames", Kind::Integer, set_frames},
        {"layout", Kind::Choice,
         [](S& s, const Value& v, const Context&) {
             return choose(kLayouts, "layout", v.text, s.layout);
         }},
        {"observer.eye", Kind::Vector3, set_position<&S::observer, &S::ObserverSettings::eye>},
        {"observer.coi", Kind::Vector3, set_position<&S::observer, &S::ObserverSettings::coi>},
        {"observer.up", Kind::Vector3, set_up},
        {"observer.tilt_deg", Kind::Number, set_tilt},
        {"observer.fov_deg", Kind::Number, set_fov},
        {"observer.fov_axis", Kind::Choice,
         [](S& s, const Value& v, const Context&) {
             s.observer.framing = S::ObserverSettings::Framing::Fixed;  // as set_fov
             return choose(kFovAxes, "fov_axis", v.text, s.observer.fov_axis);
         }},
        {"observer.framing", Kind::Choice,
         [](S& s, const Value& v, const Context&) {
             return choose(kFramings, "framing", v.text, s.observer.framing);
         }},
        {"observer.near", Kind::Number,
         [](S& s, const Value& v, const Context&) { return to_length(v, s.observer.near); }},
        {"observer.far", Kind::Number,
         [](S& s, const Value& v, const Context&) { return to_length(v, s.observer.far); }},
        {"observer_arc.from_deg", Kind::Number, set_arc_angle<&S::ObserverArc::from_deg>},
        {"observer_arc.to_deg", Kind::Number, set_arc_angle<&S::ObserverArc::to_deg>},
        {"observer_arc.radius", Kind::Number,
         [](S& s, const Value& v, const Context&) { return to_length(v, s.observer_arc->radius); }},
        {"observer_arc.plane", Kind::Choice,
         [](S& s, const Value& v, const Context&) {
             return choose(kPlanes, "plane", v.text, s.observer_arc->plane);
         }},
        {"image.width", Kind::Integer, set_int<&S::image, &S::Image::width, 16, 8192>},
        {"image.height", Kind::Integer, set_int<&S::image, &S::Image::height, 16, 8192>},
        {"image.samples", Kind::Integer, set_samples},
        {"image.background", Kind::Colour,
         [](S& s, const Value& v, const Context&) { return to_colour(v, s.image.background); }},
        {"image.transparent", Kind::Boolean, set_flag<&S::image, &S::Image::transparent>},
        {"image.dpi", Kind::NullableNumber,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             if (v.null) {
                 s.image.dpi.reset();
                 return std::nullopt;
             }
             if (auto p = check_range(v.number, 0, 100000, true, false)) return p;
             s.image.dpi = v.number;
             return std::nullopt;
         }},
        {"overlays.labels", Kind::Boolean, set_flag<&S::overlays, &S::Overlays::labels>},
        {"overlays.world_axes", Kind::Boolean, set_flag<&S::overlays, &S::Overlays::world_axes>},
        {"overlays.ground_grid", Kind::Boolean, set_flag<&S::overlays, &S::Overlays::ground_grid>},
        {"overlays.local_axes", Kind::Boolean, set_flag<&S::overlays, &S::Overlays::local_axes>},
        {"overlays.key_ghosts", Kind::Boolean, set_flag<&S::overlays, &S::Overlays::key_ghosts>},
        {"overlays.nose_path", Kind::Boolean, set_flag<&S::overlays, &S::Overlays::nose_path>},
        {"overlays.rotation_axis", Kind::Boolean,
         set_flag<&S::overlays, &S::Overlays::rotation_axis>},
        {"overlays.gimbal_rings", Kind::Boolean,
         set_flag<&S::overlays, &S::Overlays::gimbal_rings>},
        {"overlays.picked_vertex", Kind::NullableInteger,
         set_index_or_null<&S::overlays, &S::Overlays::picked_vertex>},
        {"overlays.label_size", Kind::Size,
         [](S& s, const Value& v, const Context&) {
             return set_size(v, 4, 400, s.overlays.label_size, s.overlays.label_size_unit);
         }},
        {"overlays.line_width", Kind::Size,
         [](S& s, const Value& v, const Context&) {
             return set_size(v, 0.5, 64, s.overlays.line_width, s.overlays.line_width_unit);
         }},
        {"overlays.label_color", Kind::Choice,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             if (v.text == "auto") {
                 s.overlays.label_color.reset();
                 return std::nullopt;
             }
             Value colour;
             colour.is_text = true;
             colour.text = v.text;
             Rgba c;
             if (auto p = to_colour(colour, c))
                 return Problem{p->message + " or \"auto\"", p->index};
             s.overlays.label_color = c;
             return std::nullopt;
         }},
        {"lighting.direction", Kind::Vector3,
         [](S& s, const Value& v, const Context&) {
             return to_direction(v, s.lighting.direction);
         }},
        {"lighting.ambient", Kind::Number, set_fraction<&S::lighting, &S::Lighting::ambient>},
        {"golden.per_pixel_threshold", Kind::Integer,
         set_int<&S::golden, &S::Golden::per_pixel_threshold, 0, 255>},
        {"golden.max_differing_fraction", Kind::Number,
         set_fraction<&S::golden, &S::Golden::max_differing_fraction>},
        {"golden.min_ssim", Kind::Number, set_fraction<&S::golden, &S::Golden::min_ssim>},
        {"roundoff.frames", Kind::Integer,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             if (auto p = check_range(v.number, 1, kMaxRoundoffFrames, false, false)) return p;
             s.roundoff->frames = static_cast<long>(v.number);
             return std::nullopt;
         }},
        {"roundoff.frames_per_orbit", Kind::Integer,
         [](S& s, const Value& v, const Context&) {
             return to_int(v, 3, 1e6, s.roundoff->frames_per_orbit);
         }},
        {"roundoff.precision", Kind::Choice,
         [](S& s, const Value& v, const Context&) {
             return choose(kPrecisions, "precision", v.text, s.roundoff->precision);
         }},
        {"roundoff.orthonormalize", Kind::Boolean,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             s.roundoff->orthonormalize = v.boolean;
             return std::nullopt;
         }},
        {"roundoff.approaches", Kind::NameList, set_approaches},
        {"roundoff.magnify", Kind::Number,
         [](S& s, const Value& v, const Context&) -> MaybeProblem {
             if (auto p = check_range(v.number, 1, kMaxCoordinate, false, false)) return p;
             s.roundoff->magnify = v.number;
             return std::nullopt;
         }},
    };
    return table;
}

// The names directly under `prefix` ("" for the top level, "observer" for its
// fields), in table order; a group's name appears once.
std::vector<std::string> names_under(std::string_view prefix) {
    std::vector<std::string> names;
    for (const Field& f : fields()) {
        std::string_view rest = f.key;
        if (!prefix.empty()) {
            if (rest.size() <= prefix.size() || rest.substr(0, prefix.size()) != prefix ||
                rest[prefix.size()] != '.')
                continue;
            rest.remove_prefix(prefix.size() + 1);
        }
        const std::string name(rest.substr(0, rest.find('.')));
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    return names;
}

const Field* find_field(std::string_view key) {
    for (const Field& f : fields())
        if (f.key == key) return &f;
    return nullptr;
}

bool is_group(std::string_view key) {
    return !find_field(key) && !names_under(key).empty();
}

// ---- [4] rules between fields ------------------------------------------------

struct CrossProblem {
    std::string path;  // JSON path
    std::string message;
};

// Sizes in points: image.dpi says how many pixels they are. Checked once the
// whole scenario is in (the end of a file, check_complete), not after each
// override: --set overlays.label_size=9pt may come before --set image.dpi.
std::optional<CrossProblem> check_sizes(const Scenario& s) {
    const struct {
        const char* path;
        std::optional<double> size;
        SizeUnit unit;
        double lo, hi;
    } sizes[] = {
        {"$.overlays.label_size", s.overlays.label_size, s.overlays.label_size_unit, 4, 400},
        {"$.overlays.line_width", s.overlays.line_width, s.overlays.line_width_unit, 0.5, 64}};
    for (const auto& z : sizes) {
        if (!z.size || z.unit != SizeUnit::Points) continue;
        const std::string typed = shortest(*z.size) + "pt";
        if (!s.image.dpi)
            return CrossProblem{z.path, typed +
                                            " is in points, which needs image.dpi (the print "
                                            "resolution, e.g. 300; attitude shot --dpi sets it)"};
        const double px = size_in_pixels(*z.size, z.unit, s.image.dpi);
        if (px < z.lo || px > z.hi)
            return CrossProblem{z.path, typed + " at " + shortest(*s.image.dpi) + " dpi is " +
                                            shortest(px) + " pixels, out of range (must be in [" +
                                            shortest(z.lo) + ", " + shortest(z.hi) + "])"};
    }
    return std::nullopt;
}

std::optional<CrossProblem> check_between_fields(const Scenario& s) {
    const auto& o = s.observer;
    if (o.eye == o.coi && !s.observer_arc)
        return CrossProblem{"$.observer",
                            "eye and coi are the same point, so there is no view direction"};
    if (!(o.far > o.near))
        return CrossProblem{
            "$.observer",
            "far (" + shortest(o.far) + ") must be greater than near (" + shortest(o.near) + ")"};
    if (s.observer_arc && !s.frames)
        return CrossProblem{"$.observer_arc",
                            "needs frames, not t (the observer moves across the frames)"};
    if (std::find(s.curves.begin(), s.curves.end(), Curve::GltfCubicSpline) != s.curves.end() &&
        s.keys.animation.empty())
        return CrossProblem{
            "$.curves",
            "gltf-cubicspline needs the tangents a glTF file stores: give the keys as "
            "{\"animation\": \"N[:NODE]\"}, a rotation channel of the model's"};
    if (s.methods.empty() && s.curves.empty())
        return CrossProblem{"$.methods", "needs at least one method (or a curve in curves)"};
    if (s.layout == Layout::Single && s.methods.size() + s.curves.size() != 1) {
        if (s.curves.empty())
            return CrossProblem{"$.layout", "single shows one method, but methods lists " +
                                                std::to_string(s.methods.size())};
        return CrossProblem{"$.layout",
                            "single shows one method or curve, but methods and curves list " +
                                std::to_string(s.methods.size() + s.curves.size())};
    }
    return std::nullopt;
}

// ---- [5] JSON prechecks -------------------------------------------------------

// A SAX pass before the DOM parse: the syntax error with its line and column,
// a field given twice (the DOM would keep one silently), and nesting depth.
class Precheck : public nlohmann::json_sax<Json> {
  public:
    std::string problem;  // "$.observer.eye: given twice", "invalid JSON: ..."

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override { return open(true); }
    bool key(string_t& k) override {
        Frame& f = stack_.back();
        if (!f.keys.insert(k).second) {
            problem = child_path(path(stack_.size() - 1), k) + ": given twice";
            return false;
        }
        f.key = k;
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(false); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&,
                     const nlohmann::detail::exception& ex) override {
        std::string what = ex.what();
        const size_t at = what.find("parse error at ");
        if (at != std::string::npos)
            what = what.substr(at + 15);
        else if (what.find("] ") != std::string::npos)
            what = what.substr(what.find("] ") + 2);
        // The text last read can be long and hold anything; line and column say where.
        const size_t last = what.find("; last read: '");
        if (last != std::string::npos) {
            const size_t expected = what.rfind("'; expected ");
            what =
                what.substr(0, last) +
                (expected != std::string::npos && expected > last ? what.substr(expected + 1) : "");
        }
        problem = "invalid JSON: " + what;
        return false;
    }

  private:
    struct Frame {
        bool object;
        std::set<std::string> keys;
        std::string key;
        size_t index = 0;
    };
    std::vector<Frame> stack_;

    // The path of the value being read inside frame `depth` (frames below it
    // give the path's start).
    std::string path(size_t depth) const {
        std::string p = "$";
        for (size_t i = 0; i < depth; ++i)
            p = stack_[i].object ? child_path(p, stack_[i].key) : index_path(p, stack_[i].index);
        return p;
    }
    bool value() {
        if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
        return true;
    }
    bool open(bool object) {
        if (stack_.size() >= static_cast<size_t>(kMaxJsonDepth)) {
            problem = path(stack_.size()) + ": nested deeper than " +
                      std::to_string(kMaxJsonDepth) + " levels";
            return false;
        }
        stack_.push_back(Frame{object, {}, {}, 0});
        return true;
    }
    bool close() {
        stack_.pop_back();
        return value();
    }
};

// ---- [6] parse_scenario -------------------------------------------------------

// A JSON value as the kind asks, or the problem (with the element at fault).
std::variant<Value, Problem> from_json(const Json& j, Kind kind) {
    Value v;
    const auto number = [](const Json& n, double& out) {
        if (!n.is_number()) return false;
        out = n.get<double>();
        return std::isfinite(out);
    };
    const auto numbers = [&](const Json& a, size_t count,
                             const char* expected) -> std::optional<Problem> {
        if (!a.is_array())
            return Problem{std::string("expected ") + expected + ", got " + type_phrase(a), {}};
        if (count && a.size() != count)
            return Problem{std::string("expected ") + expected + ", got " +
                               std::to_string(a.size()) +
                               (a.size() == 1 ? " element" : " elements"),
                           {}};
        if (a.empty()) return Problem{"needs at least one value", {}};
        for (size_t i = 0; i < a.size(); ++i) {
            double x = 0;
            if (!number(a[i], x)) return Problem{"expected a number, got " + type_phrase(a[i]), i};
            v.numbers.push_back(x);
        }
        return std::nullopt;
    };
    switch (kind) {
        case Kind::Text:
        case Kind::Choice:
            if (!j.is_string()) return Problem{"expected a string, got " + type_phrase(j), {}};
            v.text = j.get<std::string>();
            return v;
        case Kind::Boolean:
            if (!j.is_boolean())
                return Problem{"expected true or false, got " + type_phrase(j), {}};
            v.boolean = j.get<bool>();
            return v;
        case Kind::Number:
            if (!number(j, v.number))
                return Problem{"expected a number, got " + type_phrase(j), {}};
            return v;
        case Kind::NullableNumber:
            if (j.is_null()) {
                v.null = true;
                return v;
            }
            if (!number(j, v.number))
                return Problem{"expected a number or null, got " + type_phrase(j), {}};
            return v;
        case Kind::Size:
            if (j.is_null()) {
                v.null = true;
                return v;
            }
            if (j.is_string()) {
                if (auto p = parse_size(j.get<std::string>(), v, true)) return *p;
                return v;
            }
            if (!number(j, v.number))
                return Problem{
                    "expected pixels (a number), a size in points (\"9pt\") or null, got " +
                        type_phrase(j),
                    {}};
            v.text = "px";
            return v;
        case Kind::NullableInteger:
            if (j.is_null()) {
                v.null = true;
                return v;
            }
            [[fallthrough]];
        case Kind::Integer:
            if (!number(j, v.number))
                return Problem{std::string("expected an integer") +
                                   (kind == Kind::NullableInteger ? " or null" : "") + ", got " +
                                   type_phrase(j),
                               {}};
            if (std::floor(v.number) != v.number)
                return Problem{"expected an integer, got " + shortest(v.number), {}};
            return v;
        case Kind::Vector3:
            if (auto p = numbers(j, 3, "an array of 3 numbers")) return *p;
            return v;
        case Kind::NumberList:
            if (auto p = numbers(j, 0, "an array of numbers")) return *p;
            return v;
        case Kind::MethodList:
            if (j.is_string()) {
                v.is_text = true;
                v.text = j.get<std::string>();
                return v;
            }
            if (!j.is_array())
                return Problem{"expected an array of method ids or \"all\", got " + type_phrase(j),
                               {}};
            for (size_t i = 0; i < j.size(); ++i) {
                if (!j[i].is_string())
                    return Problem{"expected a method id, got " + type_phrase(j[i]), i};
                v.texts.push_back(j[i].get<std::string>());
            }
            return v;
        case Kind::NameList:
            if (!j.is_array())
                return Problem{"expected an array of names, got " + type_phrase(j), {}};
            for (size_t i = 0; i < j.size(); ++i) {
                if (!j[i].is_string())
                    return Problem{"expected a name, got " + type_phrase(j[i]), i};
                v.texts.push_back(j[i].get<std::string>());
            }
            return v;
        case Kind::Colour:
            if (j.is_string()) {
                v.is_text = true;
                v.text = j.get<std::string>();
                return v;
            }
            if (!j.is_array())
                return Problem{std::string("expected ") + kColourForms + ", got " + type_phrase(j),
                               {}};
            if (auto p = numbers(j, 0, "an array of numbers")) return *p;
            return v;
    }
    return Problem{"unhandled kind", {}};
}

// Fields that exclude each other within one object.
struct Exclusive {
    std::string_view prefix, a, b;
};
constexpr Exclusive kExclusive[] = {{"", "t", "frames"},
                                    {"observer", "up", "tilt_deg"},
                                    {"keys", "animation", "from"},
                                    {"keys", "animation", "to"}};

std::optional<std::string> walk(const Json& object, const std::string& prefix,
                                const std::string& path, Scenario& s, const Context& ctx) {
    if (!object.is_object()) return path + ": expected an object, got " + type_phrase(object);
    const std::vector<std::string> names = names_under(prefix);
    for (const auto& item : object.items())
        if (std::find(names.begin(), names.end(), item.key()) == names.end())
            return child_path(path, item.key()) + ": unknown field (valid: " + join(names) + ")";
    for (const Exclusive& e : kExclusive)
        if (e.prefix == prefix && object.contains(std::string(e.a)) &&
            object.contains(std::string(e.b)))
            return path + ": give " + std::string(e.a) + " or " + std::string(e.b) + ", not both";

    // observer.framing after the other fields of its object, wherever the
    // file has it: giving fov_deg or fov_axis chooses fixed framing (the
    // angle given is the angle used) unless framing itself is given.
    std::vector<Json::const_iterator> in_order;
    for (auto it = object.cbegin(); it != object.cend(); ++it)
        in_order.push_back(it);
    std::stable_partition(in_order.begin(), in_order.end(), [&](const Json::const_iterator& it) {
        return !(prefix == "observer" && it.key() == "framing");
    });
    for (const Json::const_iterator& item : in_order) {
        const std::string key = prefix.empty() ? item.key() : prefix + "." + item.key();
        const std::string here = child_path(path, item.key());
        const Field* field = find_field(key);
        if (key == "keys" && item.value().is_array()) {
            if (auto e = to_sequence(item.value(), here, s)) return e;
            continue;
        }
        if (key == "keys") s.keys.sequence.clear();  // the two-key form
        if (!field) {                                // a group
            if (key == "observer_arc") {
                if (item.value().is_null()) {
                    s.observer_arc.reset();
                    continue;
                }
                if (!s.observer_arc) s.observer_arc = Scenario::ObserverArc{};
            }
            if (key == "roundoff") {
                if (item.value().is_null()) {
                    s.roundoff.reset();
                    continue;
                }
                if (!s.roundoff) s.roundoff = Scenario::Roundoff{};
            }
            if (auto e = walk(item.value(), key, here, s, ctx)) return e;
            continue;
        }
        auto value = from_json(item.value(), field->kind);
        const auto report = [&](const Problem& p) {
            return (p.index ? index_path(here, *p.index) : here) + ": " + p.message;
        };
        if (const Problem* p = std::get_if<Problem>(&value)) return report(*p);
        if (auto p = field->set(s, std::get<Value>(value), ctx)) return report(*p);
    }
    return std::nullopt;
}

// ---- [7] to_json --------------------------------------------------------------

Json vec_json(Vec3 v) {
    return Json::array({v.x, v.y, v.z});
}

Json colour_json(const Rgba& c) {
    const double comps[4] = {c.r, c.g, c.b, c.a};
    std::string hex = "#";
    for (size_t i = 0; i < 4; ++i) {
        const double k = std::round(comps[i] * 255.0);
        if (k / 255.0 != comps[i]) return Json::array({c.r, c.g, c.b, c.a});
        if (i == 3 && k == 255) break;
        const char* digits = "0123456789abcdef";
        const int n = static_cast<int>(k);
        hex += digits[n / 16];
        hex += digits[n % 16];
    }
    return hex;
}

bool is_scalar_array(const Json& j) {
    if (!j.is_array()) return false;
    for (const auto& e : j)
        if (e.is_structured()) return false;
    return true;
}

// Objects one field a line, arrays of numbers on one line.
void write_json(std::string& out, const Json& j, int indent) {
    const std::string pad(static_cast<size_t>(indent), ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        size_t i = 0;
        for (const auto& item : j.items()) {
            out += pad + "  " + dump(Json(item.key())) + ": ";
            write_json(out, item.value(), indent + 2);
            out += ++i < j.size() ? ",\n" : "\n";
        }
        out += pad + "}";
    } else if (j.is_array() && !is_scalar_array(j)) {
        out += "[\n";
        for (size_t i = 0; i < j.size(); ++i) {
            out += pad + "  ";
            write_json(out, j[i], indent + 2);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += pad + "]";
    } else if (j.is_array()) {
        out += "[";
        for (size_t i = 0; i < j.size(); ++i)
            out += (i ? ", " : "") + dump(j[i]);
        out += "]";
    } else {
        out += dump(j);
    }
}

// ---- [8] apply_override -------------------------------------------------------

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        std::string part =
            text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        while (!part.empty() && (part.front() == ' ' || part.front() == '\t'))
            part.erase(0, 1);
        while (!part.empty() && (part.back() == ' ' || part.back() == '\t'))
            part.pop_back();
        parts.push_back(part);
        if (comma == std::string::npos) return parts;
        start = comma + 1;
    }
}

// The position of the first byte that is not part of well-formed UTF-8
// (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF), or npos.
// A scenario file is JSON, so its text is UTF-8; a --set value must be too,
// or the scenario it makes could not be written out and read back.
size_t invalid_utf8_at(const std::string& text) {
    const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
    for (size_t i = 0; i < text.size();) {
        const unsigned char c = byte(i);
        size_t length = 0;
        unsigned char low = 0x80, high = 0xbf;  // the range of the second byte
        if (c < 0x80)
            length = 1;
        else if (c >= 0xc2 && c <= 0xdf)
            length = 2;
        else if (c >= 0xe0 && c <= 0xef)
            length = 3, low = c == 0xe0 ? 0xa0 : 0x80, high = c == 0xed ? 0x9f : 0xbf;
        else if (c >= 0xf0 && c <= 0xf4)
            length = 4, low = c == 0xf0 ? 0x90 : 0x80, high = c == 0xf4 ? 0x8f : 0xbf;
        else
            return i;
        if (i + length > text.size()) return i;
        for (size_t k = 1; k < length; ++k) {
            const unsigned char b = byte(i + k);
            if (k == 1 ? (b < low || b > high) : (b < 0x80 || b > 0xbf)) return i;
        }
        i += length;
    }
    return std::string::npos;
}

// A --set string as the kind asks, or the problem.
std::variant<Value, Problem> from_text(const std::string& text, Kind kind) {
    if (const size_t at = invalid_utf8_at(text); at != std::string::npos)
        return Problem{"not UTF-8 text (byte " + std::to_string(at + 1) +
                           " of the value cannot start or continue a "
                           "character there)",
                       {}};
    Value v;
    const auto list = [&](size_t count) -> std::optional<Problem> {
        auto numbers = parse_number_list(text, count);
        if (!numbers) return Problem{numbers.error().message, {}};
        v.numbers = *numbers;
        return std::nullopt;
    };
    switch (kind) {
        case Kind::Text:
        case Kind::Choice:
            v.text = text;
            return v;
        case Kind::Boolean:
            if (text != "true" && text != "false")
                return Problem{"expected true or false, got " + in_quotes(text), {}};
            v.boolean = text == "true";
            return v;
        case Kind::Size:
            if (text == "null" || text == "auto") {
                v.null = true;
                return v;
            }
            if (auto p = parse_size(text, v)) return *p;
            return v;
        case Kind::NullableNumber:
            if (text == "null" || text == "auto") {
                v.null = true;
                return v;
            }
            [[fallthrough]];
        case Kind::NullableInteger:
            if (text == "null") {
                v.null = true;
                return v;
            }
            [[fallthrough]];
        case Kind::Number:
        case Kind::Integer: {
            auto n = parse_number(text);
            if (!n) return Problem{n.error().message, {}};
            v.number = *n;
            if (kind != Kind::Number && kind != Kind::NullableNumber &&
                std::floor(v.number) != v.number)
                return Problem{"expected an integer, got " + shortest(v.number), {}};
            return v;
        }
        case Kind::Vector3:
            if (auto p = list(3)) return *p;
            return v;
        case Kind::NumberList:
            if (auto p = list(0)) return *p;
            return v;
        case Kind::MethodList:
            if (text == "all") {
                v.is_text = true;
                v.text = text;
                return v;
            }
            v.texts = split_list(text);
            return v;
        case Kind::NameList:
            v.texts = split_list(text);
            return v;
        case Kind::Colour:
            if (!text.empty() && text[0] == '#') {
                v.is_text = true;
                v.text = text;
                return v;
            }
            if (auto p = list(0))
                return Problem{"expected " + std::string(kColourForms) + " (" + p->message + ")",
                               {}};
            return v;
    }
    return Problem{"unhandled kind", {}};
}

std::vector<std::string> dotted(const std::string& prefix) {
    std::vector<std::string> keys;
    for (const std::string& n : names_under(prefix))
        keys.push_back(prefix + "." + n);
    return keys;
}

// `between`: false leaves the rules between fields to the caller
// (apply_overrides checks them once every override is in).
Result<bool> set_one(Scenario& scenario, const std::string& key, const std::string& value,
                     bool between = true) {
    const std::string where = "--set " + key + ": ";
    if (key == "background") return set_one(scenario, "image.background", value, between);
    if (key == "observer_arc") {
        if (value != "none")
            return error(where + "expected none (to remove the arc); set the arc with " +
                         join(dotted(key)));
        Scenario changed = scenario;
        changed.observer_arc.reset();
        if (between)
            if (auto c = check_between_fields(changed)) return error(where + c->message);
        scenario = std::move(changed);
        return true;
    }
    if (key == "keys") {
        // TIME:SPEC;TIME:SPEC;... (specs hold commas and colons, not semicolons).
        auto keys = parse_keyframes(value);
        if (!keys) return error(where + keys.error().message);
        Scenario changed = scenario;
        set_sequence(changed, std::move(keys).value());
        if (between)
            if (auto c = check_between_fields(changed)) return error(where + c->message);
        scenario = std::move(changed);
        return true;
    }
    if (key == "roundoff") {
        if (value != "none")
            return error(where +
                         "expected none (to remove the round-off experiment); set it with " +
                         join(dotted(key)));
        scenario.roundoff.reset();
        return true;
    }
    const Field* field = find_field(key);
    if (!field) {
        if (is_group(key))
            return error(where + "is a group of settings; set one of " + join(dotted(key)));
        const size_t dot = key.rfind('.');
        const std::string prefix = dot == std::string::npos ? "" : key.substr(0, dot);
        if (!prefix.empty() && is_group(prefix))
            return error(where + "unknown key (valid: " + join(dotted(prefix)) + ")");
        std::vector<std::string> top = names_under("");
        for (std::string& n : top)
            if (is_group(n)) n += ".*";
        top.emplace_back("background");
        top.emplace_back("size");
        return error(where + "unknown key (valid: " + join(top) + ")");
    }
    auto v = from_text(value, field->kind);
    if (const Problem* p = std::get_if<Problem>(&v)) return error(where + p->message);
    Scenario changed = scenario;
    if (key.rfind("observer_arc.", 0) == 0 && !changed.observer_arc)
        changed.observer_arc = Scenario::ObserverArc{};
    if (key.rfind("roundoff.", 0) == 0 && !changed.roundoff)
        changed.roundoff = Scenario::Roundoff{};
    if (auto p = field->set(changed, std::get<Value>(v), Context{}))
        return error(where + p->message);
    if (between)
        if (auto c = check_between_fields(changed)) return error(where + c->message);
    scenario = std::move(changed);
    return true;
}

// Writing a key as text and reading it back is exact up to rounding only:
// degrees go through pi / 180, and axes and quaternions are normalised again
// on the way in. So two keys are the same key when their specs have the same
// words and numbers that agree to 1e-14 relative, which keeps apart what the
// methods tell apart (fixed (0, 90, 0) is not fixed (360, 90, 0)).
bool same_key(const std::optional<Orientation>& x, const std::optional<Orientation>& y) {
    if (!x || !y) return !x && !y;
    if (x->representation() != y->representation()) return false;
    const auto tokens = [](const std::string& spec) {
        std::vector<std::string> out(1);
        for (char c : spec) {
            if (c == ':' || c == ',')
                out.emplace_back();
            else
                out.back() += c;
        }
        return out;
    };
    const auto a = tokens(to_spec(*x)), b = tokens(to_spec(*y));
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i] == b[i]) continue;
        auto p = parse_number(a[i]), q = parse_number(b[i]);
        if (!p || !q) return false;
        if (std::fabs(*p - *q) > 1e-14 * std::max({1.0, std::fabs(*p), std::fabs(*q)}))
            return false;
    }
    return true;
}

}  // namespace

// ---- the public functions -------------------------------------------------------

bool operator==(const Scenario::Keys& a, const Scenario::Keys& b) {
    if (a.animation != b.animation || a.sequence.size() != b.sequence.size()) return false;
    for (size_t i = 0; i < a.sequence.size(); ++i)
        if (a.sequence[i].time != b.sequence[i].time ||
            !same_key(a.sequence[i].key, b.sequence[i].key))
            return false;
    return same_key(a.from, b.from) && same_key(a.to, b.to);
}

Result<Scenario> parse_scenario(std::string_view json_text, const std::string& source_name,
                                const std::string& base_folder) {
    const auto fail = [&](const std::string& message) {
        return error(source_name + ": " + message);
    };
    Precheck pre;
    if (!Json::sax_parse(json_text, &pre) || !pre.problem.empty())
        return fail(pre.problem.empty() ? "invalid JSON" : pre.problem);
    const Json doc = Json::parse(json_text, nullptr, false);
    if (doc.is_discarded()) return fail("invalid JSON");

    Scenario s;
    const Context ctx{base_folder};
    if (auto e = walk(doc, "", "$", s, ctx)) return fail(*e);
    if (s.roundoff && !doc.contains("keys")) {
        // The experiment draws no keys; the identity keeps every renderer's
        // frame well defined.
        s.keys.from = s.keys.to = Orientation(Quat::identity());
    }
    if ((!s.keys.from || !s.keys.to) && s.keys.animation.empty()) {
        if (!doc.contains("keys"))
            return fail(
                "$.keys: required ({\"from\": SPEC, \"to\": SPEC}, or [{\"time\": T, \"spec\": "
                "SPEC}, ...])");
        return fail(std::string("$.keys.") + (s.keys.from ? "to" : "from") +
                    ": required (an orientation spec)");
    }
    if (auto c = check_between_fields(s)) return fail(c->path + ": " + c->message);
    if (auto c = check_sizes(s)) return fail(c->path + ": " + c->message);
    return s;
}

Result<Scenario> load_scenario_file(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return error(path + ": cannot open (" + std::strerror(errno) + ")");
    if (!S_ISREG(st.st_mode)) return error(path + ": is not a regular file");
    if (static_cast<std::uintmax_t>(st.st_size) > kMaxFileBytes)
        return error(path + ": is " + std::to_string(st.st_size) +
                     " bytes, over the limit of 1 MiB for a scenario file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return error(path + ": cannot open");
    std::string text(kMaxFileBytes + 1, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (in.bad()) return error(path + ": cannot read");
    text.resize(static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes)
        return error(path + ": is over the limit of 1 MiB for a scenario file");

    std::error_code ec;
    std::filesystem::path folder =
        std::filesystem::absolute(std::filesystem::path(path), ec).parent_path();
    if (ec) folder = std::filesystem::path(path).parent_path();
    return parse_scenario(text, path, folder.lexically_normal().string());
}

std::string to_json(const Scenario& s) {
    Json j;
    j["name"] = s.name;
    j["description"] = s.description;
    j["model"]["path"] = s.model.path;
    j["model"]["placement"] = name_of(kPlacements, s.model.placement);
    j["model"]["scene"] = s.model.scene ? Json(*s.model.scene) : Json(nullptr);
    if (!s.keys.animation.empty()) {
        j["keys"] = {
            {"animation", s.keys.animation}};  // read from the model again, not written out
    } else if (!s.keys.sequence.empty()) {
        j["keys"] = Json::array();
        for (const Keyframe& k : s.keys.sequence) {
            Json key;
            key["time"] = k.time;
            key["spec"] = to_spec(k.key);
            j["keys"].push_back(key);
        }
    } else if (s.keys.from || s.keys.to) {
        j["keys"] = Json::object();
        if (s.keys.from) j["keys"]["from"] = to_spec(*s.keys.from);
        if (s.keys.to) j["keys"]["to"] = to_spec(*s.keys.to);
    }
    j["methods"] = Json::array();
    for (Method m : s.methods)
        j["methods"].push_back(std::string(method_id(m)));
    if (!s.curves.empty()) {  // left out when empty, so that two-key files stay as they were
        j["curves"] = Json::array();
        for (Curve c : s.curves)
            j["curves"].push_back(std::string(sequence_method_id({c, Method::Slerp})));
    }
    j["order"] = s.order.name();
    j["long_way"] = s.long_way;
    if (s.frames)
        j["frames"] = *s.frames;
    else
        j["t"] = s.t;
    j["layout"] = name_of(kLayouts, s.layout);
    Json& o = j["observer"];
    o["eye"] = vec_json(s.observer.eye);
    o["coi"] = vec_json(s.observer.coi);
    if (s.observer.tilt_deg)
        o["tilt_deg"] = *s.observer.tilt_deg;
    else
        o["up"] = vec_json(s.observer.up);
    o["fov_deg"] = s.observer.fov_deg;
    o["fov_axis"] = name_of(kFovAxes, s.observer.fov_axis);
    // Always: with fov_deg written, a file without it would read as fixed.
    o["framing"] = name_of(kFramings, s.observer.framing);
    o["near"] = s.observer.near;
    o["far"] = s.observer.far;
    if (s.observer_arc) {
        Json& a = j["observer_arc"];
        a["from_deg"] = s.observer_arc->from_deg;
        a["to_deg"] = s.observer_arc->to_deg;
        a["radius"] = s.observer_arc->radius;
        a["plane"] = name_of(kPlanes, s.observer_arc->plane);
    } else {
        j["observer_arc"] = nullptr;
    }
    Json& im = j["image"];
    im["width"] = s.image.width;
    im["height"] = s.image.height;
    im["samples"] = s.image.samples;
    im["background"] = colour_json(s.image.background);
    im["transparent"] = s.image.transparent;
    im["dpi"] = s.image.dpi ? Json(*s.image.dpi) : Json(nullptr);
    Json& ov = j["overlays"];
    ov["labels"] = s.overlays.labels;
    ov["world_axes"] = s.overlays.world_axes;
    ov["ground_grid"] = s.overlays.ground_grid;
    ov["local_axes"] = s.overlays.local_axes;
    ov["key_ghosts"] = s.overlays.key_ghosts;
    ov["nose_path"] = s.overlays.nose_path;
    ov["rotation_axis"] = s.overlays.rotation_axis;
    ov["gimbal_rings"] = s.overlays.gimbal_rings;
    ov["picked_vertex"] =
        s.overlays.picked_vertex ? Json(*s.overlays.picked_vertex) : Json(nullptr);
    // A size in points is written as typed ("9pt"), pixels as a number.
    const auto size_json = [](std::optional<double> size, SizeUnit unit) {
        if (!size) return Json(nullptr);
        return unit == SizeUnit::Points ? Json(shortest(*size) + "pt") : Json(*size);
    };
    ov["label_size"] = size_json(s.overlays.label_size, s.overlays.label_size_unit);
    ov["label_color"] =
        s.overlays.label_color ? colour_json(*s.overlays.label_color) : Json("auto");
    ov["line_width"] = size_json(s.overlays.line_width, s.overlays.line_width_unit);
    j["lighting"]["direction"] = vec_json(s.lighting.direction);
    j["lighting"]["ambient"] = s.lighting.ambient;
    j["golden"]["per_pixel_threshold"] = s.golden.per_pixel_threshold;
    j["golden"]["max_differing_fraction"] = s.golden.max_differing_fraction;
    j["golden"]["min_ssim"] = s.golden.min_ssim;
    if (s.roundoff) {
        Json& r = j["roundoff"];
        r["frames"] = s.roundoff->frames;
        r["frames_per_orbit"] = s.roundoff->frames_per_orbit;
        r["precision"] = name_of(kPrecisions, s.roundoff->precision);
        r["orthonormalize"] = s.roundoff->orthonormalize;
        r["approaches"] = Json::array();
        for (OrbitApproach a : s.roundoff->approaches)
            r["approaches"].push_back(name_of(kApproaches, a));
        r["magnify"] = s.roundoff->magnify;
    } else {
        j["roundoff"] = nullptr;
    }
    std::string out;
    write_json(out, j, 0);
    return out + "\n";
}

namespace {

Result<bool> apply_one(Scenario& scenario, const std::string& key, const std::string& value,
                       bool between) {
    if (key == "size") {
        const size_t x = value.find('x');
        if (x == std::string::npos)
            return error("--set size: expected WxH, got " + in_quotes(value));
        Scenario changed = scenario;
        auto w = set_one(changed, "image.width", value.substr(0, x), between);
        if (!w)
            return error("--set size: width: " +
                         w.error().message.substr(std::string("--set image.width: ").size()));
        auto h = set_one(changed, "image.height", value.substr(x + 1), between);
        if (!h)
            return error("--set size: height: " +
                         h.error().message.substr(std::string("--set image.height: ").size()));
        scenario = std::move(changed);
        return true;
    }
    return set_one(scenario, key, value, between);
}

// A message of apply_override's ("--set KEY: ...") as `o` names it.
std::string named_as(const std::string& message, const Override& o) {
    const std::string prefix = "--set " + o.key + ": ";
    if (o.named.empty() || !message.starts_with(prefix)) return message;
    return o.named + ": " + message.substr(prefix.size());
}

}  // namespace

Result<bool> apply_override(Scenario& scenario, const std::string& key, const std::string& value) {
    return apply_one(scenario, key, value, true);
}

Result<Override> parse_override(const std::string& assignment) {
    const size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        return error("--set " + in_quotes(assignment) +
                     ": expected KEY=VALUE, e.g. --set observer.fov_deg=30");
    return Override{assignment.substr(0, eq), assignment.substr(eq + 1), ""};
}

Result<bool> apply_override(Scenario& scenario, const std::string& assignment) {
    auto o = parse_override(assignment);
    if (!o) return o.error();
    return apply_override(scenario, o->key, o->value);
}

Result<bool> apply_overrides(Scenario& scenario, const std::vector<Override>& overrides) {
    Scenario changed = scenario;
    const Override* since =
        nullptr;  // the first override of the stretch in which the fields disagree
    for (const Override& o : overrides) {
        if (auto r = apply_one(changed, o.key, o.value, false); !r)
            return error(named_as(r.error().message, o));
        if (!check_between_fields(changed))
            since = nullptr;
        else if (!since)
            since = &o;
    }
    // What disagrees at the end, named by the override that began it.
    if (auto c = check_between_fields(changed))
        return error(since ? named_as("--set " + since->key + ": " + c->message, *since)
                           : c->path.substr(2) + ": " + c->message);
    scenario = std::move(changed);
    return true;
}

std::vector<std::string> override_keys() {
    std::vector<std::string> keys;
    for (const Field& f : fields())
        keys.emplace_back(f.key);
    keys.emplace_back("keys");
    keys.emplace_back("observer_arc");
    keys.emplace_back("roundoff");
    keys.emplace_back("background");
    keys.emplace_back("size");
    return keys;
}

Scenario bundled_comparison() {
    Scenario s;
    s.keys.from = Orientation(FixedAngles{AxisOrder::xyz(), Degrees(0), Degrees(90), Degrees(0)});
    s.keys.to = Orientation(FixedAngles{AxisOrder::xyz(), Degrees(90), Degrees(45), Degrees(90)});
    return s;
}

Result<bool> check_complete(const Scenario& s) {
    if (!s.roundoff && !s.keys.animation.empty() && s.keys.sequence.empty())
        return error("keys.animation '" + s.keys.animation + "': the keys are not read from " +
                     s.model.path + " yet (internal error: scene::read_animation_keys first)");
    // The experiment draws no keys, but a file gives both or none (one
    // key, as overrides can leave it, would not read back from its JSON).
    const bool one_key = !s.keys.from != !s.keys.to;
    for (const char* which : {"from", "to"}) {
        if (!s.keys.animation.empty()) break;
        if (s.roundoff && !one_key) break;
        const auto& key = std::string(which) == "from" ? s.keys.from : s.keys.to;
        if (!key)
            return error(std::string("keys.") + which +
                         " is not set (give it in the scenario file or with --set keys." + which +
                         "=SPEC)");
    }
    if (auto c = check_between_fields(s)) return error(c->path.substr(2) + ": " + c->message);
    if (auto c = check_sizes(s)) return error(c->path.substr(2) + ": " + c->message);
    return true;
}

// ---- [9] presets and helpers ------------------------------------------------------

std::vector<std::string> preset_names() {
    return {"gimbal-lock",   "matrix-nonsense", "aircraft-placement", "up-vector-flip",
            "sequence-loop", "euler-wobble",    "hemisphere-flip",    "round-off"};
}

Result<Scenario> load_preset(const std::string& name, const std::string& presets_folder) {
    const auto names = preset_names();
    if (std::find(names.begin(), names.end(), name) == names.end())
        return error("unknown preset " + in_quotes(name) + " (valid: " + join(names) + ")");
    return load_scenario_file((std::filesystem::path(presets_folder) / (name + ".json")).string());
}

double size_in_pixels(double value, SizeUnit unit, std::optional<double> dpi) {
    return unit == SizeUnit::Points ? value * dpi.value_or(72.0) / 72.0 : value;
}

Scenario::Overlays overlays_in_pixels(const Scenario& s) {
    Scenario::Overlays o = s.overlays;
    if (o.label_size) o.label_size = size_in_pixels(*o.label_size, o.label_size_unit, s.image.dpi);
    if (o.line_width) o.line_width = size_in_pixels(*o.line_width, o.line_width_unit, s.image.dpi);
    o.label_size_unit = o.line_width_unit = SizeUnit::Pixels;
    return o;
}

std::vector<double> t_values(const Scenario& s) {
    if (!s.frames) return s.t;
    std::vector<double> t;
    const int n = *s.frames;
    for (int i = 0; i < n; ++i)
        t.push_back(i == n - 1 ? 1.0 : static_cast<double>(i) / (n - 1));
    return t;
}

Observer observer_for_frame(const Scenario& s, std::size_t frame) {
    Observer o;
    o.coi = s.observer.coi;
    o.eye = s.observer.eye;
    if (s.observer.tilt_deg)
        o.up = HeadTilt{Radians(Degrees(*s.observer.tilt_deg))};
    else
        o.up = UpHint{s.observer.up};
    if (s.observer_arc) {
        const auto t = t_values(s);
        const double f = t.empty() ? 0.0 : t[std::min(frame, t.size() - 1)];
        const auto& arc = *s.observer_arc;
        const double angle = to_radians(arc.from_deg + (arc.to_deg - arc.from_deg) * f);
        const double c = std::cos(angle), sn = std::sin(angle);
        const Vec3 offset = arc.plane == ArcPlane::XY ? Vec3{c, sn, 0} : Vec3{0, sn, c};
        o.eye = s.observer.coi + arc.radius * offset;
    }
    return o;
}

Perspective perspective_for(const Scenario& s, double aspect) {
    Perspective p;
    p.angle_of_view = Radians(Degrees(s.observer.fov_deg));
    p.axis = s.observer.fov_axis;
    p.aspect = aspect;
    p.near = s.observer.near;
    p.far = s.observer.far;
    return p;
}

std::string_view approach_id(OrbitApproach approach) {
    for (const auto& n : kApproaches)
        if (n.value == approach) return n.name;
    return "";
}

std::string_view precision_id(RoundoffPrecision precision) {
    for (const auto& n : kPrecisions)
        if (n.value == precision) return n.name;
    return "";
}

std::vector<long> roundoff_frames(const Scenario& s) {
    if (!s.roundoff) return {};
    const long total = s.roundoff->frames;
    if (!s.frames) return {total};
    std::vector<long> at;
    for (double t : t_values(s))
        at.push_back(std::lround(t * static_cast<double>(total)));
    return at;
}

std::vector<Keyframe> keyframes(const Scenario& s) {
    if (!s.keys.sequence.empty()) return s.keys.sequence;
    if (!s.keys.from || !s.keys.to) return {};
    return {{0.0, *s.keys.from}, {1.0, *s.keys.to}};
}

void set_sequence(Scenario& s, std::vector<Keyframe> keys) {
    s.keys.sequence = std::move(keys);
    s.keys.from = s.keys.sequence.front().key;
    s.keys.to = s.keys.sequence.back().key;
    s.keys.animation.clear();
    s.keys.tangents.clear();
    std::erase(s.curves, Curve::GltfCubicSpline);
}

double sequence_time(const Scenario& s, double t) {
    if (s.keys.sequence.empty()) return t;
    const double a = s.keys.sequence.front().time, b = s.keys.sequence.back().time;
    return t >= 1.0 ? b : a + t * (b - a);
}

std::string curve_list_text() {
    std::vector<std::string> ids;
    for (Curve c : kScenarioCurves)
        ids.emplace_back(sequence_method_id({c, Method::Slerp}));
    return join(ids);
}

Result<std::vector<Keyframe>> parse_keyframes(const std::string& text) {
    std::vector<Keyframe> keys;
    size_t start = 0;
    while (true) {
        const size_t semi = text.find(';', start);
        const std::string part =
            text.substr(start, semi == std::string::npos ? std::string::npos : semi - start);
        const std::string which = "key " + std::to_string(keys.size());
        const size_t colon = part.find(':');
        if (colon == std::string::npos)
            return error(which + ": expected TIME:SPEC, got " + in_quotes(part) +
                         " (keys are separated by ';')");
        auto time = parse_number(part.substr(0, colon));
        if (!time)
            return error(which + ": time " + in_quotes(part.substr(0, colon)) + ": " +
                         time.error().message);
        if (std::fabs(*time) > kMaxKeyTime)
            return error(which + ": time " + shortest(*time) + " is out of range (at most " +
                         shortest(kMaxKeyTime) + " in magnitude)");
        auto key = parse_orientation_spec(part.substr(colon + 1));
        if (!key) return error(which + ": " + key.error().message);
        keys.push_back({*time, *key});
        if (keys.size() > kMaxSequenceKeys)
            return error(std::to_string(keys.size()) + " keys, over the limit of " +
                         std::to_string(kMaxSequenceKeys));
        if (semi == std::string::npos) break;
        start = semi + 1;
    }
    if (const std::string p = sequence_problem(keys); !p.empty()) return error(p);
    return keys;
}

InterpolationOptions interpolation_options(const Scenario& s) {
    InterpolationOptions options;
    options.order = s.order;
    options.path = s.long_way ? QuatPath::LongWay : QuatPath::Shortest;
    return options;
}

}  // namespace attitude
