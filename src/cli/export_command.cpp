// attitude export: the aircraft with a method's motion as a glTF animation
// (docs/cli.md). The keys of the animation's LINEAR sampler are placed where
// glTF's LINEAR interpolation (slerp along the shorter arc) reproduces the
// method: exactly at the keys for slerp (each segment split below half a
// turn, since LINEAR takes the shorter arc), else at a rate doubled per
// segment until the largest angle between the method and LINEAR, checked at
// 16 times between every two keys with the keys as float32 stores them, is
// under the tolerance. The model's scene roots become children of a new root
// node "attitude" whose rotation is animated, so the model's own transforms
// are kept.
//
//   keys_for            the keys of one segment
//   write_glb           the model's JSON and BIN, with the animation appended
//   run_export          arguments, keys, checks, the file
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <ostream>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/sequence_input.hpp"
#include "core/atomic_file.hpp"
#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "model/gltf_loader.hpp"

namespace attitude::cli {

namespace {

constexpr int kChecksPerInterval = 16;
constexpr int kMaxKeysPerSegment = 1 << 14;

Quat as_float(Quat q) {  // what a float32 accessor stores, renormalised as a reader would
    const Quat f{
        static_cast<double>(static_cast<float>(q.w)), static_cast<double>(static_cast<float>(q.x)),
        static_cast<double>(static_cast<float>(q.y)), static_cast<double>(static_cast<float>(q.z))};
    return normalized(f);
}

struct Key {
    double time;
    Quat q;
};

struct SegmentKeys {
    std::vector<Key> keys;  // from the segment's start to its end, both included
    double deviation = 0;   // radians: the largest angle between the method and LINEAR
    int checked = 0;
};

// The keys of segment i for `m`, or an error when even kMaxKeysPerSegment
// keys do not bring LINEAR within `tolerance`.
Result<SegmentKeys> keys_for(const Sequence& s, SequenceMethod m, std::size_t i, double tolerance) {
    const double t0 = s.keys()[i].time, t1 = s.keys()[i + 1].time;
    const auto at = [&](double u) { return s.sample_segment(m, i, u).result.quat; };
    const bool exact =
        m.curve == Curve::GltfLinear || (m.curve == Curve::Piecewise && m.method == Method::Slerp);
    int count = 1;
    if (exact) {
        // Slerp subdivided at equal u is the same arc; each part must stay
        // under half a turn for LINEAR's shorter arc to be that arc.
        const double angle = rotation_angle_between(at(0.0), at(1.0)).value;
        const Quat mid = at(0.5);
        const double turned =
            2.0 * rotation_angle_between(at(0.0), mid).value;  // up to a full turn
        count = std::max(1, static_cast<int>(std::ceil(std::max(angle, turned) /
                                                       Radians(Degrees(170.0)).value)));
    }
    for (;; count *= 2) {
        SegmentKeys out;
        for (int k = 0; k <= count; ++k) {
            const double u = static_cast<double>(k) / count;
            out.keys.push_back({t0 + u * (t1 - t0), as_float(at(u))});
        }
        for (int k = 0; k < count; ++k) {
            Quat a = out.keys[static_cast<std::size_t>(k)].q,
                 b = out.keys[static_cast<std::size_t>(k) + 1].q;
            for (int j = 1; j < kChecksPerInterval; ++j) {
                const double f = static_cast<double>(j) / kChecksPerInterval;
                const double u = (k + f) / count;
                const Quat linear = slerp(a, b, f);  // glTF's LINEAR: the shorter arc
                out.deviation =
                    std::max(out.deviation, rotation_angle_between(linear, at(u)).value);
                ++out.checked;
            }
        }
        if (out.deviation <= tolerance || exact) return out;
        if (count >= kMaxKeysPerSegment)
            return error("segment " + std::to_string(i) + ": " + std::to_string(count) +
                         " keys leave glTF's LINEAR " +
                         shortest(Degrees(Radians(out.deviation)).value) +
                         " degrees from the method, above --tolerance");
    }
}

Result<std::vector<std::uint8_t>> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return error(path + ": cannot be read");
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
    return bytes;
}

std::uint32_t le32(const std::uint8_t* p) {
    return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
           (std::uint32_t{p[3]} << 24);
}
void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k)
        out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}
void put_float(std::vector<std::uint8_t>& out, float f) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    put32(out, v);
}

// The GLB `model` with an animation of `keys` on a new root node appended.
// `model` is attitude's own aircraft or a GLB with one buffer, the BIN chunk.
Result<std::vector<std::uint8_t>> write_glb(const std::vector<std::uint8_t>& model,
                                            const std::string& name, const std::vector<Key>& keys,
                                            const std::string& interpolation,
                                            const std::string& animation_name) {
    if (model.size() < 20 || std::memcmp(model.data(), "glTF", 4) != 0 ||
        le32(model.data() + 4) != 2)
        return error(name + ": not a GLB file (export writes into a .glb model)");
    const std::uint32_t json_length = le32(model.data() + 12);
    if (le32(model.data() + 16) != 0x4E4F534A || json_length > model.size() - 20)
        return error(name + ": its first GLB chunk is not JSON");
    const std::string json_text(reinterpret_cast<const char*>(model.data()) + 20, json_length);
    Json j = Json::parse(json_text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return error(name + ": its JSON chunk does not parse");
    std::vector<std::uint8_t> bin;
    const std::size_t bin_at = 20 + static_cast<std::size_t>(json_length);
    if (bin_at + 8 <= model.size()) {
        const std::uint32_t bin_length = le32(model.data() + bin_at);
        if (le32(model.data() + bin_at + 4) != 0x004E4942 || bin_length > model.size() - bin_at - 8)
            return error(name + ": its second GLB chunk is not BIN");
        bin.assign(model.begin() + static_cast<std::ptrdiff_t>(bin_at + 8),
                   model.begin() + static_cast<std::ptrdiff_t>(bin_at + 8 + bin_length));
    }
    if (!j.contains("buffers") || !j["buffers"].is_array() || j["buffers"].size() != 1 ||
        j["buffers"][0].contains("uri"))
        return error(name + ": export needs a GLB whose one buffer is its BIN chunk");
    if (j.contains("animations"))
        return error(name + ": has animations of its own; export writes into a model without");
    const int scene = j.value("scene", 0);
    if (!j.contains("scenes") || !j["scenes"].is_array() || scene < 0 ||
        static_cast<std::size_t>(scene) >= j["scenes"].size())
        return error(name + ": has no scene to animate");

    const std::string generator =
        j.contains("asset") && j["asset"].is_object() ? j["asset"].value("generator", "") : "";
    j["asset"]["generator"] =
        "attitude export" + (generator.empty() ? std::string() : " (model by " + generator + ")");

    // The new root: the scene's roots become its children.
    Json& nodes = j["nodes"];
    const std::size_t root = nodes.size();
    Json children = j["scenes"][static_cast<std::size_t>(scene)].value("nodes", Json::array());
    nodes.push_back({{"name", "attitude"}, {"children", children}});
    j["scenes"][static_cast<std::size_t>(scene)]["nodes"] = Json::array({root});

    // Times, then rotations (x, y, z, w as glTF stores them), 4-byte aligned.
    while (bin.size() % 4)
        bin.push_back(0);
    const std::size_t times_at = bin.size();
    for (const Key& k : keys)
        put_float(bin, static_cast<float>(k.time));
    const std::size_t rotations_at = bin.size();
    for (const Key& k : keys) {
        for (double c : {k.q.x, k.q.y, k.q.z, k.q.w})
            put_float(bin, static_cast<float>(c));
    }
    const std::size_t n = keys.size();
    Json& views = j["bufferViews"];
    const std::size_t times_view = views.size();
    views.push_back({{"buffer", 0}, {"byteOffset", times_at}, {"byteLength", 4 * n}});
    views.push_back({{"buffer", 0}, {"byteOffset", rotations_at}, {"byteLength", 16 * n}});
    Json& accessors = j["accessors"];
    const std::size_t times_accessor = accessors.size();
    const double first = static_cast<double>(static_cast<float>(keys.front().time));
    const double last = static_cast<double>(static_cast<float>(keys.back().time));
    accessors.push_back({{"bufferView", times_view},
                         {"componentType", 5126},
                         {"count", n},
                         {"type", "SCALAR"},
                         {"min", Json::array({first})},
                         {"max", Json::array({last})}});
    accessors.push_back(
        {{"bufferView", times_view + 1}, {"componentType", 5126}, {"count", n}, {"type", "VEC4"}});
    j["animations"] = Json::array(
        {{{"name", animation_name},
          {"samplers", Json::array({{{"input", times_accessor},
                                     {"output", times_accessor + 1},
                                     {"interpolation", interpolation}}})},
          {"channels",
           Json::array({{{"sampler", 0}, {"target", {{"node", root}, {"path", "rotation"}}}}})}}});
    while (bin.size() % 4)
        bin.push_back(0);
    j["buffers"][0]["byteLength"] = bin.size();

    std::string text = j.dump();
    while (text.size() % 4)
        text.push_back(' ');
    std::vector<std::uint8_t> out;
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    put32(out, 2);
    put32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    put32(out, static_cast<std::uint32_t>(text.size()));
    put32(out, 0x4E4F534A);
    out.insert(out.end(), text.begin(), text.end());
    put32(out, static_cast<std::uint32_t>(bin.size()));
    put32(out, 0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
}

}  // namespace

CLI::App* add_export_command(CLI::App& app, ExportArgs& a) {
    CLI::App* sub = app.add_subcommand(
        "export",
        "Write the aircraft with a method's motion as a glTF animation (.glb), no GPU needed.");
    sub->add_option("--from", a.keys.from, "key K0 of two, an orientation spec (with --to)");
    sub->add_option("--to", a.keys.to, "key K1");
    sub->add_option("--duration", a.duration, "seconds from K0 to K1 (two keys)")
        ->capture_default_str();
    sub->add_option("--key", a.keys.keys,
                    "TIME:SPEC, one key of a sequence (repeat, times strictly increasing)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    sub->add_option("--model", a.keys.model,
                    "take the keys from this glTF file's animation (with --animation)");
    sub->add_option("--animation", a.keys.animation,
                    "N[:NODE]: that file's rotation channel as the keys");
    sub->add_option(
        "--scenario", a.keys.scenario,
        "a scenario file (docs/scenarios.md): its keys (two, a sequence or a file's channel), "
        "order and "
        "long way, as attitude interp takes them; a model of its own is the one animated");
    sub->add_option("--method", a.method,
                    "the motion: a method (fixed axis-angle slerp expmap matrix-ortho euler nlerp) "
                    "or a curve "
                    "(bezier-slerp squad rotation-spline fixed-catmull-rom gltf-step gltf-linear)")
        ->required();
    sub->add_option("--order", a.keys.order, "angle order for fixed, euler and fixed-catmull-rom")
        ->capture_default_str()
        ->each([&a](const std::string&) { a.keys.order_given = true; });
    sub->add_flag("--long-way", a.keys.long_way,
                  "slerp, nlerp and the quaternion curves take the longer arc");
    sub->add_option("--tolerance", a.tolerance,
                    "degrees: the largest angle allowed between the method and glTF's LINEAR "
                    "interpolation of the "
                    "written keys")
        ->capture_default_str();
    sub->add_option("--aircraft", a.aircraft,
                    "the .glb model to animate (default: the bundled aircraft)");
    sub->add_option("-o,--output", a.output, "the .glb to write")->required();
    return sub;
}

int run_export(const ExportArgs& given, std::ostream& out, std::ostream& err) {
    const auto bad = [&](const std::string& message) {
        return print_error(err, message), kExitBadInput;
    };
    // --scenario: the keys, order and long way of the file, as interp reads
    // them; the file's own model (not the bundled aircraft) is animated.
    ExportArgs a = given;
    if (!given.keys.scenario.empty()) {
        InterpArgs keys_of_file = given.keys;
        keys_of_file.methods = {given.method};  // the motion is --method's, not the file's methods
        auto keys = args_from_scenario(keys_of_file);
        if (!keys) return bad(keys.error().message);
        a.keys = std::move(keys).value();
        if (a.aircraft.empty()) {
            auto s = load_scenario_file(given.keys.scenario);
            if (s && s->model.path != kBuiltinAircraft) a.aircraft = s->model.path;
        }
    }
    if (!a.output.ends_with(".glb") || a.output.size() <= 4)
        return bad("-o '" + a.output + "': export writes a binary glTF file, named .glb");
    if (auto target = check_output_target(a.output); !target)
        return bad("-o " + target.error().message);
    auto tolerance = parse_number(a.tolerance);
    if (!tolerance || !(*tolerance > 0) || *tolerance > 10)
        return bad(
            "--tolerance '" + a.tolerance + "': " +
            (tolerance ? "must be above 0 and at most 10 degrees" : tolerance.error().message));
    const auto method = parse_sequence_method(a.method);
    if (!method) return bad("--method '" + a.method + "': unknown method");
    if (*method == SequenceMethod{Curve::Piecewise, Method::MatrixLerp})
        return bad(
            "--method 'matrix': matrix lerp is not a rotation between the keys, and a glTF "
            "rotation channel "
            "holds only rotations (matrix-ortho is its orthonormalised form)");
    const auto order = AxisOrder::parse(a.keys.order);
    if (!order) return bad("--order '" + a.keys.order + "': unknown order");

    // The keys: two with a duration, or a sequence.
    SequenceInput input;
    if (!a.keys.keys.empty() || !a.keys.animation.empty() || !a.keys.model.empty()) {
        if (!a.keys.from.empty() || !a.keys.to.empty())
            return bad(
                "--from: give the keys either as --from and --to or as a sequence, not both");
        auto read = read_sequence_input(a.keys);
        if (!read) return bad(read.error().message);
        input = std::move(read).value();
    } else {
        if (a.keys.from.empty() || a.keys.to.empty())
            return bad(
                "give the keys: --from SPEC --to SPEC, --key TIME:SPEC for each key, or --model "
                "and --animation");
        auto k0 = parse_orientation_spec(a.keys.from);
        if (!k0) return bad("--from '" + a.keys.from + "': " + k0.error().message);
        auto k1 = parse_orientation_spec(a.keys.to);
        if (!k1) return bad("--to '" + a.keys.to + "': " + k1.error().message);
        auto duration = parse_number(a.duration);
        if (!duration || !(*duration > 0) || *duration > 1e6)
            return bad(
                "--duration '" + a.duration + "': " +
                (duration ? "must be above 0 and at most 10^6 seconds" : duration.error().message));
        input.keys = {{0.0, *k0}, {*duration, *k1}};
    }
    if (const std::string problem = sequence_problem(input.keys); !problem.empty())
        return bad("--key: " + problem);
    if (method->curve == Curve::GltfCubicSpline && input.tangents.empty())
        return bad(
            "--method 'gltf-cubicspline': needs a glTF file's tangents (--model FILE --animation "
            "N)");

    const Sequence sequence(input.keys,
                            {*order, a.keys.long_way ? QuatPath::LongWay : QuatPath::Shortest},
                            input.tangents);
    const bool step = method->curve == Curve::GltfStep;
    std::vector<Key> keys;
    double deviation = 0;
    int checked = 0;
    for (std::size_t i = 0; i + 1 < input.keys.size(); ++i) {
        if (step) {
            keys.push_back({input.keys[i].time, as_float(input.keys[i].key.quat())});
            continue;
        }
        auto seg = keys_for(sequence, *method, i, Radians(Degrees(*tolerance)).value);
        if (!seg)
            return print_error(err, "--method '" + a.method + "': " + seg.error().message),
                   kExitFailure;
        deviation = std::max(deviation, seg->deviation);
        checked += seg->checked;
        for (std::size_t k = keys.empty() ? 0 : 1; k < seg->keys.size(); ++k)
            keys.push_back(seg->keys[k]);
    }
    if (step) keys.push_back({input.keys.back().time, as_float(input.keys.back().key.quat())});
    // glTF's LINEAR between keys whose signs differ takes the shorter arc, as
    // does our check; the stored times must stay strictly increasing as floats.
    for (std::size_t k = 1; k < keys.size(); ++k)
        if (!(static_cast<float>(keys[k].time) > static_cast<float>(keys[k - 1].time)))
            return print_error(err, "--method '" + a.method + "': keys " +
                                        shortest(keys[k - 1].time) + " and " +
                                        shortest(keys[k].time) +
                                        " s are one float apart; shorten the sequence or "
                                        "raise --tolerance"),
                   kExitFailure;

    const std::string aircraft = a.aircraft.empty() ? data_folder() + "/aircraft.glb" : a.aircraft;
    // The model passes the loader's checks first, so that what is extended
    // below is a glTF file attitude reads.
    model::LoadOptions load;
    load.decode_images = false;
    if (auto loaded = model::load_gltf(aircraft, load); !loaded)
        return bad("--aircraft: " + loaded.error().message);
    auto model = read_bytes(aircraft);
    if (!model) return bad("--aircraft: " + model.error().message);
    Result<std::vector<std::uint8_t>> glb = error("");
    try {
        glb = write_glb(*model, aircraft, keys, step ? "STEP" : "LINEAR",
                        std::string(sequence_method_id(*method)));
    } catch (const Json::exception& e) {
        glb =
            error(aircraft + ": its JSON is not laid out as export extends it (" + e.what() + ")");
    }
    if (!glb) return bad("--aircraft: " + glb.error().message);
    if (auto w = write_file_atomically(a.output, std::span<const std::uint8_t>(*glb)); !w)
        return print_error(err, w.error().message), kExitFailure;

    out << "wrote " << a.output << ": "
        << (aircraft == data_folder() + "/aircraft.glb" ? "the aircraft" : aircraft)
        << " turned by " << sequence_method_id(*method) << " from "
        << shortest(input.keys.front().time) << " to " << shortest(input.keys.back().time) << " s, "
        << keys.size() << " keys, " << (step ? "STEP" : "LINEAR") << "\n";
    if (step)
        out << "  glTF's STEP sampler holds each key as the method does: exact\n";
    else if (method->curve == Curve::GltfLinear ||
             (method->curve == Curve::Piecewise && method->method == Method::Slerp))
        out << "  glTF's LINEAR sampler is slerp: exact at every time (largest angle "
            << fixed(Degrees(Radians(deviation)).value, 0, 6) << " degrees at " << checked
            << " checked times, float32 rounding)\n";
    else
        out << "  largest angle between glTF's LINEAR interpolation and "
            << sequence_method_id(*method) << ": " << fixed(Degrees(Radians(deviation)).value, 0, 6)
            << " degrees at " << checked << " checked times (bound " << shortest(*tolerance)
            << ")\n";
    return kExitOk;
}

}  // namespace attitude::cli
