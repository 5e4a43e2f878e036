#include "model/gltf_animations.hpp"

#include <cmath>
#include <cstdio>

#include "core/numbers.hpp"

namespace attitude::model {

namespace {

std::string idx(const char* array, std::size_t i) {
    return std::string(array) + "[" + std::to_string(i) + "]";
}

}  // namespace

Result<std::vector<Animation>> extract_animations(
    const tinygltf::Model& g, const std::vector<std::vector<std::size_t>>& channel_sources,
    const AccessorReader& read, std::uint64_t max_keys, std::vector<std::string>& warnings) {
    std::vector<Animation> out;
    for (std::size_t a = 0; a < g.animations.size(); ++a) {
        const tinygltf::Animation& ga = g.animations[a];
        const std::string anim = idx("animations", a);
        Animation animation;
        animation.name = ga.name;
        for (std::size_t k = 0; k < ga.channels.size(); ++k) {
            const tinygltf::AnimationChannel& ch = ga.channels[k];
            const std::size_t file_index =
                a < channel_sources.size() && k < channel_sources[a].size() ? channel_sources[a][k]
                                                                            : k;
            const std::string what = anim + "." + idx("channels", file_index);
            if (ch.target_path != "rotation") {
                if (ch.target_path != "translation" && ch.target_path != "scale" &&
                    ch.target_path != "weights")
                    return error(what + ".target.path: '" + ch.target_path +
                                 "' is not translation, rotation, scale or weights");
                ++animation.other_channels;
                continue;
            }
            if (ch.target_node < 0 || static_cast<std::size_t>(ch.target_node) >= g.nodes.size())
                return error(what + ".target.node: " + std::to_string(ch.target_node) +
                             " does not exist");
            if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= ga.samplers.size())
                return error(what + ".sampler: " + std::to_string(ch.sampler) +
                             " does not exist in " + anim + ".samplers");
            const tinygltf::AnimationSampler& s = ga.samplers[static_cast<std::size_t>(ch.sampler)];
            const std::string sampler =
                anim + "." + idx("samplers", static_cast<std::size_t>(ch.sampler));
            RotationChannel r;
            r.source = what;
            r.node = ch.target_node;
            r.node_name = g.nodes[static_cast<std::size_t>(ch.target_node)].name;
            r.interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
            if (r.interpolation != "STEP" && r.interpolation != "LINEAR" &&
                r.interpolation != "CUBICSPLINE")
                return error(sampler + ".interpolation: '" + r.interpolation +
                             "' is not STEP, LINEAR or CUBICSPLINE");
            const bool cubic = r.interpolation == "CUBICSPLINE";

            // input: the key times, floats, strictly increasing.
            for (const auto& [accessor, field] :
                 {std::pair{s.input, "input"}, std::pair{s.output, "output"}}) {
                if (accessor < 0 || static_cast<std::size_t>(accessor) >= g.accessors.size())
                    return error(sampler + "." + field + ": accessor " + std::to_string(accessor) +
                                 " does not exist");
                const std::uint64_t count = g.accessors[static_cast<std::size_t>(accessor)].count;
                const std::uint64_t limit =
                    max_keys * (cubic && std::string(field) == "output" ? 3 : 1);
                if (count > limit)
                    return error(sampler + "." + field + " (" +
                                 idx("accessors", static_cast<std::size_t>(accessor)) +
                                 "): count " + std::to_string(count) + " is over the limit of " +
                                 std::to_string(limit) + " (animation_keys)");
            }
            const tinygltf::Accessor& in = g.accessors[static_cast<std::size_t>(s.input)];
            const std::string input =
                sampler + ".input (" + idx("accessors", static_cast<std::size_t>(s.input)) + ")";
            if (in.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT ||
                in.type != TINYGLTF_TYPE_SCALAR)
                return error(input + ": key times must be SCALAR floats");
            auto times = read(s.input, 1, sampler + ".input");
            if (!times) return times.error();
            for (std::size_t i = 0; i < times->size(); ++i) {
                const double t = static_cast<double>((*times)[i]);
                if (i > 0 && !(t > r.times.back()))
                    return error(input + ": its times must increase strictly: element " +
                                 std::to_string(i) + " (" + shortest(static_cast<float>(t)) +
                                 ") is not after element " + std::to_string(i - 1) + " (" +
                                 shortest(static_cast<float>(r.times.back())) + ")");
                r.times.push_back(t);
            }

            // output: VEC4 floats or normalised integers, x, y, z, w.
            const tinygltf::Accessor& o = g.accessors[static_cast<std::size_t>(s.output)];
            const std::string output =
                sampler + ".output (" + idx("accessors", static_cast<std::size_t>(s.output)) + ")";
            const bool integer = o.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
                                 o.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                 o.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
                                 o.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
            if (o.type != TINYGLTF_TYPE_VEC4 ||
                !(o.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || (integer && o.normalized)))
                return error(output +
                             ": rotations must be VEC4 floats or normalised bytes or shorts");
            const std::size_t n = r.times.size(), expected = cubic ? 3 * n : n;
            if (o.count != expected)
                return error(output + ": has " + std::to_string(o.count) + " elements; " +
                             r.interpolation + " with " + std::to_string(n) + " key" +
                             (n == 1 ? "" : "s") + " needs " + std::to_string(expected) +
                             (cubic ? " (an in-tangent, a value and an out-tangent per key)"
                                    : " (one per key)"));
            auto values = read(s.output, 4, sampler + ".output");
            if (!values) return values.error();
            const auto element = [&](std::size_t e) {  // glTF's x, y, z, w as attitude's w, x, y, z
                const float* v = values->data() + 4 * e;
                return std::array<double, 4>{static_cast<double>(v[3]), static_cast<double>(v[0]),
                                             static_cast<double>(v[1]), static_cast<double>(v[2])};
            };
            bool off_unit = false;
            for (std::size_t i = 0; i < n; ++i) {
                const std::size_t e = cubic ? 3 * i + 1 : i;
                std::array<double, 4> q = element(e);
                const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
                if (!(len > 1e-6))
                    return error(output + ": element " + std::to_string(e) +
                                 " is not a rotation (its length is " +
                                 shortest(static_cast<float>(len)) + ")");
                // Floats round to 1e-7 and normalised shorts to 3e-5; a value
                // further from unit length was not written as a rotation.
                if (std::fabs(len - 1.0) > 1e-3) off_unit = true;
                for (double& c : q)
                    c /= len;
                r.values.push_back(q);
                if (cubic) {
                    r.in_tangents.push_back(element(3 * i));
                    r.out_tangents.push_back(element(3 * i + 2));
                }
            }
            if (off_unit)
                warnings.push_back(
                    what +
                    ": some rotations are not of unit length (the specification requires it); "
                    "normalised");
            animation.rotations.push_back(std::move(r));
        }
        out.push_back(std::move(animation));
    }
    return out;
}

}  // namespace attitude::model
