// attitude interp --key TIME:SPEC ...: a keyframe sequence sampled at times by
// the piecewise methods and the curves of SPEC section 9, with each sample's
// segment and angular velocity (docs/cli.md, docs/curves/).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <ostream>

#include "cli/commands.hpp"
#include "cli/sequence_input.hpp"
#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "math/sequence.hpp"
#include "model/gltf_loader.hpp"
#include "model/rotation_channel.hpp"

namespace attitude::cli {

namespace {

constexpr const char* kMethodList =
    "matrix fixed axis-angle slerp expmap matrix-ortho euler nlerp bezier-slerp squad "
    "rotation-spline "
    "fixed-catmull-rom gltf-step gltf-linear; all, curves";

std::string_view derivative_name(Derivative d) {
    return d == Derivative::Analytic ? "analytic" : "central-difference";
}

Json sample_json(SequenceMethod m, const SequenceSample& s, const SequenceSample& slerped,
                 AxisOrder order) {
    const Quat q = s.result.quat;
    const FixedAngles f = fixed_from_matrix(to_matrix(q), order);
    const AxisAngle aa = axis_angle_from_quat(q);
    Json j;
    j["method"] = std::string(sequence_method_id(m));
    j["time"] = s.time;
    j["segment"] = s.segment;
    j["u"] = s.u;
    j["matrix"] = to_json(s.result.matrix);
    j["det"] = s.result.matrix.determinant();
    j["orthonormality_error"] = orthonormality_error(s.result.matrix);
    j["quat"] = to_json(q);
    if (m == SequenceMethod{Curve::Piecewise, Method::MatrixLerp})
        j["nearest_rotation_unique"] = s.result.nearest_rotation_unique;
    j["angle_from_slerp_deg"] = Degrees(rotation_angle_between(q, slerped.result.quat)).value;
    j["fixed_deg"] = Json::array({Degrees(f.a).value, Degrees(f.b).value, Degrees(f.c).value});
    j["axis"] = to_json(aa.axis);
    j["angle_deg"] = Degrees(aa.angle).value;
    j["exp"] = to_json(exp_from_quat(q).v);
    j["angular_velocity"] = to_json(s.angular_velocity);
    j["angular_acceleration"] = to_json(s.angular_acceleration);
    j["derivative"] = std::string(derivative_name(s.derivative));
    return j;
}

std::string title(SequenceMethod m) {
    switch (m.curve) {
        case Curve::Piecewise:
            return "piecewise " + std::string(method_id(m.method));
        case Curve::BezierSlerp:
            return "Bezier slerp (Shoemake 1985)";
        case Curve::Squad:
            return "squad (Shoemake 1987)";
        case Curve::RotationSpline:
            return "rotation spline, C2 (McEnnan)";
        case Curve::FixedCatmullRom:
            return "fixed-angle Catmull-Rom curves";
        case Curve::GltfStep:
            return "glTF STEP sampler";
        case Curve::GltfLinear:
            return "glTF LINEAR sampler";
        case Curve::GltfCubicSpline:
            return "glTF CUBICSPLINE sampler";
    }
    return "";
}

Result<SequenceInput> keys_from_arguments(const InterpArgs& a) {
    SequenceInput in;
    for (const std::string& text : a.keys) {
        const auto bad = [&](const std::string& why) {
            return error("--key '" + text + "': " + why);
        };
        const auto colon = text.find(':');
        if (colon == std::string::npos)
            return bad("not TIME:SPEC (a time, a colon, an orientation spec)");
        auto time = parse_number(std::string_view(text).substr(0, colon));
        if (!time) return bad("its time '" + text.substr(0, colon) + "': " + time.error().message);
        auto key = parse_orientation_spec(text.substr(colon + 1));
        if (!key) return bad(key.error().message);
        if (!in.keys.empty() && !(*time > in.keys.back().time))
            return bad("its time " + shortest(*time) + " is not after the previous key's " +
                       shortest(in.keys.back().time) + " (times must increase strictly)");
        in.keys.push_back({*time, *key});
        in.specs.push_back(text.substr(colon + 1));
    }
    if (in.keys.size() < 2)
        return error("--key '" + a.keys.front() +
                     "': a sequence needs at least two keys (--key TIME:SPEC again)");
    return in;
}

Result<SequenceInput> keys_from_animation(const InterpArgs& a) {
    if (a.model.empty())
        return error("--animation '" + a.animation +
                     "': needs --model FILE, the glTF file it is in");
    if (a.animation.empty())
        return error("--model '" + a.model + "': give --animation N[:NODE] (attitude info " +
                     a.model + " lists them)");
    const auto bad = [&](const std::string& why) {
        return error("--animation '" + a.animation + "': " + why);
    };
    auto selector = model::parse_channel_selector(a.animation);
    if (!selector) return bad(selector.error().message);
    model::LoadOptions options;
    options.decode_images = false;
    auto loaded = model::load_gltf(a.model, options);
    if (!loaded) return loaded.error();
    auto found = model::select_rotation_channel(*loaded, *selector, a.model);
    if (!found) return bad(found.error().message);
    const model::RotationChannel* channel = *found;
    const std::size_t n = selector->animation;
    const model::Animation& anim = loaded->animations[n];
    model::ChannelKeys keys = model::channel_keys(*channel);
    SequenceInput in;
    for (const Keyframe& k : keys.keys) {
        const Quat q = k.key.quat();
        in.specs.push_back("quat:" + shortest(q.w) + "," + shortest(q.x) + "," + shortest(q.y) +
                           "," + shortest(q.z));
    }
    in.keys = std::move(keys.keys);
    in.tangents = std::move(keys.tangents);
    in.own_sampler = SequenceMethod{keys.sampler};
    in.animation = {{"model", a.model},
                    {"animation", n},
                    {"name", anim.name},
                    {"source", channel->source},
                    {"node", channel->node},
                    {"node_name", channel->node_name},
                    {"interpolation", channel->interpolation}};
    in.title = a.model + ": " + channel->source + " (animation " + std::to_string(n) +
               (anim.name.empty() ? "" : " \"" + anim.name + "\"") + ", node " +
               std::to_string(channel->node) +
               (channel->node_name.empty() ? "" : " \"" + channel->node_name + "\"") + ", " +
               channel->interpolation + ")";
    return in;
}

}  // namespace

Result<SequenceInput> read_sequence_input(const InterpArgs& a) {
    if (!a.keys.empty() && (!a.animation.empty() || !a.model.empty()))
        return error(
            std::string(a.animation.empty() ? "--model" : "--animation") +
            ": give the keys either as --key TIME:SPEC or by --model and --animation, not both");
    return a.keys.empty() ? keys_from_animation(a) : keys_from_arguments(a);
}

int run_interp_sequence(const InterpArgs& a, std::ostream& out, std::ostream& err) {
    if (!a.from.empty() || !a.to.empty())
        return print_error(err, std::string(a.from.empty() ? "--to" : "--from") +
                                    ": give the keys either as --from and --to or as a sequence "
                                    "(--key or --animation), "
                                    "not both"),
               kExitBadInput;
    if (a.t_given)
        return print_error(err, "--t '" + a.t_values +
                                    "': t is for two keys; a sequence is sampled at times (--at)"),
               kExitBadInput;
    auto input = read_sequence_input(a);
    if (!input) return print_error(err, input.error().message), kExitBadInput;
    const std::vector<Keyframe>& keys = input->keys;
    if (const std::string problem = sequence_problem(keys); !problem.empty())
        return print_error(err, "--key: " + problem), kExitBadInput;

    const auto order = AxisOrder::parse(a.order);
    if (!order)
        return print_error(
                   err,
                   "--order '" + a.order +
                       "': unknown order (valid: xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy zxz zyz)"),
               kExitBadInput;

    std::vector<SequenceMethod> methods;
    const std::vector<SequenceMethod> curves = {
        {Curve::BezierSlerp}, {Curve::Squad}, {Curve::RotationSpline}, {Curve::FixedCatmullRom}};
    for (const std::string& id : a.methods) {
        if (id == "all") {
            for (Method m : kAllMethods)
                methods.push_back({Curve::Piecewise, m});
            for (Curve c : kCurves)
                if (c != Curve::GltfCubicSpline || !input->tangents.empty()) methods.push_back({c});
            continue;
        }
        if (id == "curves") {
            methods.insert(methods.end(), curves.begin(), curves.end());
            continue;
        }
        const auto m = parse_sequence_method(id);
        if (!m)
            return print_error(
                       err, "--method '" + id + "': unknown method (valid: " + kMethodList + ")"),
                   kExitBadInput;
        if (m->curve == Curve::GltfCubicSpline && input->tangents.empty())
            return print_error(
                       err,
                       "--method '" + id +
                           "': needs the in- and out-tangents of a glTF file's CUBICSPLINE "
                           "sampler, "
                           "which --key does not give (--model FILE --animation N takes a file's)"),
                   kExitBadInput;
        methods.push_back(*m);
    }
    if (methods.empty()) {
        for (Method m : kFiveMethods)
            methods.push_back({Curve::Piecewise, m});
        methods.insert(methods.end(), curves.begin(), curves.end());
        if (input->own_sampler) methods.push_back(*input->own_sampler);
    }

    std::vector<double> times;
    if (a.at.empty()) {
        for (std::size_t i = 0; i < keys.size(); ++i) {
            times.push_back(keys[i].time);
            if (i + 1 < keys.size()) times.push_back(0.5 * (keys[i].time + keys[i + 1].time));
        }
    } else {
        auto at = parse_number_list(a.at, 0);
        if (!at)
            return print_error(err, "--at '" + a.at + "': " + at.error().message), kExitBadInput;
        for (double t : *at)
            if (t < keys.front().time || t > keys.back().time)
                return print_error(err, "--at '" + a.at + "': " + shortest(t) +
                                            " is outside the keys' times [" +
                                            shortest(keys.front().time) + ", " +
                                            shortest(keys.back().time) + "]"),
                       kExitBadInput;
        times = std::move(at).value();
    }

    const InterpolationOptions options{*order, a.long_way ? QuatPath::LongWay : QuatPath::Shortest};
    const Sequence sequence(keys, options, input->tangents);
    const SequenceMethod slerp{Curve::Piecewise, Method::Slerp};

    if (a.json) {
        Json j;
        Json key_list = Json::array();
        for (std::size_t i = 0; i < keys.size(); ++i) {
            Json k;
            k["time"] = keys[i].time;
            k["spec"] = input->specs[i];
            k["representation"] = std::string(representation_name(keys[i].key.representation()));
            k["matrix"] = to_json(keys[i].key.matrix());
            k["quat"] = to_json(canonical(keys[i].key.quat()));
            key_list.push_back(std::move(k));
        }
        j["keys"] = std::move(key_list);
        if (!input->animation.is_null()) j["animation"] = input->animation;
        j["order"] = order->name();
        j["long_way"] = a.long_way;
        Json list = Json::array();
        for (const SequenceMethod m : methods)
            for (double t : times)
                list.push_back(
                    sample_json(m, sequence.sample(m, t), sequence.sample(slerp, t), *order));
        j["samples"] = std::move(list);
        if (!write_json(out, std::move(j)))
            return print_error(err, "internal error: a result is not a finite number"),
                   kExitFailure;
        return kExitOk;
    }

    if (!input->title.empty()) out << "attitude interp: " << input->title << "\n";
    out << "attitude interp: a sequence of " << keys.size() << " keys from time "
        << shortest(keys.front().time) << " to " << shortest(keys.back().time) << "\n";
    for (std::size_t i = 0; i < keys.size(); ++i)
        out << "  key " << i << " at " << shortest(keys[i].time) << ": " << input->specs[i] << "\n";
    out << "fixed angles in order " << order->name() << ", quaternion curves "
        << (a.long_way ? "the long way" : "the shortest way")
        << "; angular velocity in the world frame, rad per unit "
        << "of the keys' time\n";
    for (const SequenceMethod m : methods) {
        out << "\n" << title(m) << " [" << sequence_method_id(m) << "]\n";
        out << "      time  seg   fixed " << order->name()
            << " (deg)                quaternion [w, x, y, z]"
            << "                |w| (rad/s)   angular velocity (x, y, z)\n";
        for (double t : times) {
            const SequenceSample s = sequence.sample(m, t);
            const Quat q = s.result.quat;
            const FixedAngles f = fixed_from_matrix(to_matrix(q), *order);
            out << "  " << fixed(t, 8, 3) << "  " << std::setw(3) << s.segment << "   ("
                << fixed(Degrees(f.a).value, 8, 3) << "," << fixed(Degrees(f.b).value, 8, 3) << ","
                << fixed(Degrees(f.c).value, 8, 3) << ")   " << quat_text(q) << "   "
                << fixed(length(s.angular_velocity), 10, 4) << "   " << vec_text(s.angular_velocity)
                << "\n";
        }
    }
    out << "\nAt an interior key the sample is the start of the segment after it (its angular "
           "velocity\n"
           "is that segment's: a piecewise method's jumps there). docs/curves/ defines each "
           "curve.\n";
    return kExitOk;
}

}  // namespace attitude::cli
