// attitude interp: the five methods (and the extras) between two keys, as a
// table or as JSON (SPEC section 6, docs/cli.md); a sequence (--key,
// --animation) goes to interp_sequence.cpp.
#include <iostream>
#include <ostream>
#include <utility>

#include "cli/commands.hpp"
#include "cli/sequence_input.hpp"
#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "core/scenario.hpp"
#include "math/interpolate.hpp"
#include "scene/shot.hpp"

namespace attitude::cli {

namespace {

std::string method_title(Method m) {
    switch (m) {
        case Method::MatrixLerp:
            return "matrix lerp (element-wise)";
        case Method::FixedLerp:
            return "fixed-angle lerp";
        case Method::AxisAngleLerp:
            return "axis-angle interpolation";
        case Method::Slerp:
            return "quaternion slerp";
        case Method::ExpMapLerp:
            return "exponential-map lerp";
        case Method::MatrixLerpOrtho:
            return "matrix lerp, orthonormalised (extra)";
        case Method::EulerLerp:
            return "Euler-angle lerp (extra)";
        case Method::Nlerp:
            return "quaternion nlerp (extra)";
    }
    return "";
}

struct Sample {
    Method method;
    double t;
    Interpolated result;
    Radians angle_from_slerp;
};

Json key_json(const std::string& spec, const Orientation& o) {
    Json j;
    j["spec"] = spec;
    j["representation"] = std::string(representation_name(o.representation()));
    j["matrix"] = to_json(o.matrix());
    j["quat"] = to_json(canonical(o.quat()));
    return j;
}

Json sample_json(const Sample& s, AxisOrder order) {
    const Interpolated& r = s.result;
    const Quat q = r.quat;
    const FixedAngles f = fixed_from_matrix(to_matrix(q), order);
    const AxisAngle aa = axis_angle_from_quat(q);
    Json j;
    j["method"] = std::string(method_id(s.method));
    j["t"] = s.t;
    j["matrix"] = to_json(r.matrix);
    j["det"] = r.matrix.determinant();
    j["orthonormality_error"] = orthonormality_error(r.matrix);
    j["quat"] = to_json(q);
    if (s.method == Method::MatrixLerp) j["nearest_rotation_unique"] = r.nearest_rotation_unique;
    j["angle_from_slerp_deg"] = Degrees(s.angle_from_slerp).value;
    j["fixed_deg"] = Json::array({Degrees(f.a).value, Degrees(f.b).value, Degrees(f.c).value});
    j["axis"] = to_json(aa.axis);
    j["angle_deg"] = Degrees(aa.angle).value;
    j["exp"] = to_json(exp_from_quat(q).v);
    return j;
}

void print_table(std::ostream& out, const InterpArgs& args, AxisOrder order, QuatPath path,
                 const std::vector<Sample>& samples) {
    out << "attitude interp: " << args.from << "  ->  " << args.to << "\n";
    out << "fixed angles in order " << order.name() << ", slerp "
        << (path == QuatPath::Shortest ? "the shortest way" : "the long way") << "\n";
    Method current{};
    bool first = true;
    for (const Sample& s : samples) {
        if (first || s.method != current) {
            current = s.method;
            first = false;
            out << "\n" << method_title(s.method) << " [" << method_id(s.method) << "]\n";
            out << "     t   fixed " << order.name()
                << " (deg)                quaternion [w, x, y, z]"
                << "                det   |MtM-I|   from slerp\n";
        }
        const Quat q = s.result.quat;
        const FixedAngles f = fixed_from_matrix(to_matrix(q), order);
        out << "  " << fixed(s.t, 4, 2) << "   (" << fixed(Degrees(f.a).value, 8, 3) << ","
            << fixed(Degrees(f.b).value, 8, 3) << "," << fixed(Degrees(f.c).value, 8, 3) << ")   "
            << quat_text(q) << "   " << fixed(s.result.matrix.determinant(), 7, 4) << "   "
            << fixed(orthonormality_error(s.result.matrix), 7, 4) << "   "
            << fixed(Degrees(s.angle_from_slerp).value, 7, 3) << " deg";
        if (s.method == Method::MatrixLerp && !s.result.nearest_rotation_unique)
            out << "  (nearest rotation not unique)";
        out << "\n";
    }
    out << "\nThe angles and quaternion of matrix lerp are those of the nearest rotation; det and\n"
           "|MtM-I| are of the raw interpolated matrix. 'from slerp' is the angle to slerp's "
           "result.\n";
}

}  // namespace

CLI::App* add_interp_command(CLI::App& app, InterpArgs& a) {
    CLI::App* sub = app.add_subcommand(
        "interp",
        "Interpolate between two key orientations, or through a keyframe sequence, "
        "by each method and curve (no GPU needed).");
    sub->add_option("--from", a.from,
                    "key K0, an orientation spec: " + std::string(orientation_spec_help()));
    sub->add_option("--to", a.to, "key K1, an orientation spec");
    sub->add_option(
           "--key", a.keys,
           "TIME:SPEC, one key of a sequence (repeat, times strictly increasing; instead of --from "
           "and --to)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    sub->add_option("--model", a.model,
                    "a glTF file (.gltf, .glb) whose animation gives the keys (with --animation)");
    sub->add_option("--animation", a.animation,
                    "N[:NODE]: the rotation channel of animation N (of node NODE, an index or a "
                    "name; default the "
                    "first) as the sequence, its own sampler shown as one more method (attitude "
                    "info lists them)");
    sub->add_option("--at", a.at,
                    "comma-separated sample times of a sequence (default: every key and every "
                    "segment's middle)");
    sub->add_option(
           "--method", a.methods,
           "method id (repeat or comma list): matrix, fixed, axis-angle, slerp, expmap; extras "
           "matrix-ortho, euler, nlerp; 'all' for all eight. Default: the five. A sequence also "
           "takes "
           "the curves bezier-slerp, squad, rotation-spline, fixed-catmull-rom, gltf-step, "
           "gltf-linear "
           "('curves' for the four smooth ones; default the five and those four)")
        ->delimiter(',');
    sub->add_option("--t", a.t_values, "comma-separated t values in [0, 1]")
        ->capture_default_str()
        ->each([&a](const std::string&) { a.t_given = true; });
    sub->add_option("--order", a.order, "angle order for fixed and euler lerp and for the readout")
        ->capture_default_str()
        ->each([&a](const std::string&) { a.order_given = true; });
    sub->add_option("--scenario", a.scenario,
                    "a scenario file (docs/scenarios.md): its keys (two, or a sequence), methods "
                    "and curves, order, "
                    "long way and t values (a sequence's t as times over its keys); --method, "
                    "--order, --t and --at "
                    "given as well replace the file's");
    sub->add_flag("--long-way", a.long_way,
                  "slerp and nlerp take the path longer than 180 degrees");
    sub->add_flag("--json", a.json, "print one JSON object (docs/cli.md)");
    return sub;
}

// --scenario FILE (sequence_input.hpp).
Result<InterpArgs> args_from_scenario(const InterpArgs& a) {
    for (const auto& [given, name] :
         {std::pair{!a.from.empty(), "--from"}, std::pair{!a.to.empty(), "--to"},
          std::pair{!a.keys.empty(), "--key"}, std::pair{!a.model.empty(), "--model"},
          std::pair{!a.animation.empty(), "--animation"}})
        if (given)
            return error(std::string(name) + ": the keys come from --scenario '" + a.scenario +
                         "'; give one or the other");
    auto s = load_scenario_file(a.scenario);
    if (!s) return error("--scenario: " + s.error().message);
    if (auto keys = scene::read_animation_keys(s.value()); !keys)
        return error("--scenario: " + a.scenario + ": " + keys.error().message);
    if (s->roundoff)
        return error("--scenario: " + a.scenario +
                     ": is the round-off experiment, which has no keys to interpolate");
    InterpArgs out = a;
    out.scenario.clear();
    if (!s->keys.animation.empty()) {  // the file's channel, with its tangents and sampler
        out.model = s->model.path;
        out.animation = s->keys.animation;
    } else if (s->keys.sequence.empty()) {
        out.from = to_spec(*s->keys.from);
        out.to = to_spec(*s->keys.to);
    } else {
        for (const Keyframe& k : s->keys.sequence)
            out.keys.push_back(shortest(k.time) + ":" + to_spec(k.key));
    }
    if (a.methods.empty()) {
        for (Method m : s->methods)
            out.methods.emplace_back(method_id(m));
        if (!s->keys.sequence.empty())
            for (Curve c : s->curves)
                out.methods.emplace_back(sequence_method_id({c, Method::Slerp}));
        else if (!s->curves.empty())
            return error("--scenario: " + a.scenario +
                         ": shows curves, which attitude interp takes for a sequence (two keys: "
                         "--key 0:SPEC --key 1:SPEC)");
    }
    if (!a.order_given) out.order = s->order.name();
    out.long_way = a.long_way || s->long_way;
    std::string ts;
    for (double t : t_values(*s))
        ts +=
            (ts.empty() ? "" : ",") + shortest(s->keys.sequence.empty() ? t : sequence_time(*s, t));
    if (s->keys.sequence.empty() && !a.t_given) out.t_values = ts;
    if (!s->keys.sequence.empty() && a.at.empty()) out.at = ts;
    return out;
}

int run_interp(const InterpArgs& given, std::ostream& out, std::ostream& err) {
    InterpArgs from_file;
    if (!given.scenario.empty()) {
        auto args = args_from_scenario(given);
        if (!args) return print_error(err, args.error().message), kExitBadInput;
        from_file = std::move(args).value();
    }
    const InterpArgs& a = given.scenario.empty() ? given : from_file;
    if (!a.keys.empty() || !a.model.empty() || !a.animation.empty())
        return run_interp_sequence(a, out, err);
    if (a.from.empty() && a.to.empty())
        return print_error(err,
                           "give the keys: --from SPEC --to SPEC, or --key TIME:SPEC for each key "
                           "of a sequence"),
               kExitBadInput;
    if (a.from.empty())
        return print_error(err, "--from is required with --to (key K0, an orientation spec)"),
               kExitBadInput;
    if (a.to.empty())
        return print_error(err, "--to is required with --from (key K1, an orientation spec)"),
               kExitBadInput;
    if (!a.at.empty())
        return print_error(
                   err,
                   "--at '" + a.at +
                       "': sample times are for a sequence (--key TIME:SPEC); two keys take --t"),
               kExitBadInput;
    auto k0 = parse_orientation_spec(a.from);
    if (!k0)
        return print_error(err, "--from '" + a.from + "': " + k0.error().message), kExitBadInput;
    auto k1 = parse_orientation_spec(a.to);
    if (!k1) return print_error(err, "--to '" + a.to + "': " + k1.error().message), kExitBadInput;

    const auto order = AxisOrder::parse(a.order);
    if (!order)
        return print_error(
                   err,
                   "--order '" + a.order +
                       "': unknown order (valid: xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy zxz zyz)"),
               kExitBadInput;

    std::vector<Method> methods;
    for (const std::string& id : a.methods) {
        if (id == "all") {
            methods.insert(methods.end(), kAllMethods.begin(), kAllMethods.end());
            continue;
        }
        const auto m = parse_method(id);
        if (!m)
            return print_error(err,
                               "--method '" + id +
                                   "': unknown method (valid: matrix fixed axis-angle slerp expmap "
                                   "matrix-ortho euler nlerp all)"),
                   kExitBadInput;
        methods.push_back(*m);
    }
    if (methods.empty()) methods.assign(kFiveMethods.begin(), kFiveMethods.end());

    auto ts = parse_number_list(a.t_values, 0);
    if (!ts)
        return print_error(err, "--t '" + a.t_values + "': " + ts.error().message), kExitBadInput;
    for (double t : *ts)
        if (t < 0 || t > 1)
            return print_error(err,
                               "--t '" + a.t_values + "': " + shortest(t) + " is outside [0, 1]"),
                   kExitBadInput;

    const InterpolationOptions options{*order, a.long_way ? QuatPath::LongWay : QuatPath::Shortest};
    std::vector<Sample> samples;
    for (Method m : methods) {
        for (double t : *ts) {
            const Interpolated r = interpolate(m, *k0, *k1, t, options);
            const Interpolated s =
                m == Method::Slerp ? r : interpolate(Method::Slerp, *k0, *k1, t, options);
            samples.push_back({m, t, r, rotation_angle_between(r.quat, s.quat)});
        }
    }

    if (a.json) {
        Json j;
        j["from"] = key_json(a.from, *k0);
        j["to"] = key_json(a.to, *k1);
        j["order"] = order->name();
        j["long_way"] = a.long_way;
        Json list = Json::array();
        for (const Sample& s : samples)
            list.push_back(sample_json(s, *order));
        j["samples"] = std::move(list);
        if (!write_json(out, std::move(j)))
            return print_error(err, "internal error: a result is not a finite number"),
                   kExitFailure;
    } else {
        print_table(out, a, *order, options.path, samples);
    }
    return kExitOk;
}

}  // namespace attitude::cli
