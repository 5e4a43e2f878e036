#include "model/rotation_channel.hpp"

#include <cmath>

#include "core/numbers.hpp"

namespace attitude::model {

Result<ChannelSelector> parse_channel_selector(std::string_view text) {
    const auto colon = text.find(':');
    const std::string index_text(text.substr(0, colon));
    ChannelSelector out;
    if (colon != std::string_view::npos) {
        out.node = std::string(text.substr(colon + 1));
        if (out.node.empty())
            return error("the node after ':' is empty (give its index or name, or leave out ':')");
    }
    auto index = parse_number(index_text);
    if (!index || *index < 0 || *index != std::floor(*index) || *index > 1e9)
        return error("'" + index_text + "' is not an animation index (0, 1, ...)");
    out.animation = static_cast<std::size_t>(*index);
    return out;
}

Result<const RotationChannel*> select_rotation_channel(const Model& model,
                                                       const ChannelSelector& selector,
                                                       const std::string& file) {
    const auto& animations = model.animations;
    const std::string index_text = std::to_string(selector.animation);
    if (selector.animation >= animations.size())
        return error(file + " has " + std::to_string(animations.size()) + " animation" +
                     (animations.size() == 1 ? "" : "s"));
    const Animation& anim = animations[selector.animation];
    if (anim.rotations.empty())
        return error("animation " + index_text + " has no rotation channel");
    const RotationChannel* channel = nullptr;
    for (const auto& r : anim.rotations) {
        if (selector.node.empty() || selector.node == std::to_string(r.node) ||
            selector.node == r.node_name) {
            channel = &r;
            break;
        }
    }
    if (!channel) {
        std::string nodes;
        for (const auto& r : anim.rotations)
            nodes += (nodes.empty() ? "" : ", ") + std::to_string(r.node) +
                     (r.node_name.empty() ? "" : " \"" + r.node_name + "\"");
        return error("animation " + index_text + " turns no node '" + selector.node +
                     "' (its rotation channels turn " + nodes + ")");
    }
    if (channel->times.size() < 2)
        return error(channel->source + " has one key: a constant rotation, not a sequence");
    return channel;
}

ChannelKeys channel_keys(const RotationChannel& channel) {
    ChannelKeys out;
    for (std::size_t i = 0; i < channel.times.size(); ++i) {
        const auto& v = channel.values[i];
        out.keys.push_back({channel.times[i], Orientation(Quat{v[0], v[1], v[2], v[3]})});
        if (channel.interpolation == "CUBICSPLINE") {
            const auto& ti = channel.in_tangents[i];
            const auto& to = channel.out_tangents[i];
            out.tangents.push_back(
                {Quat{ti[0], ti[1], ti[2], ti[3]}, Quat{to[0], to[1], to[2], to[3]}});
        }
    }
    out.sampler = channel.interpolation == "STEP"     ? Curve::GltfStep
                  : channel.interpolation == "LINEAR" ? Curve::GltfLinear
                                                      : Curve::GltfCubicSpline;
    return out;
}

}  // namespace attitude::model
