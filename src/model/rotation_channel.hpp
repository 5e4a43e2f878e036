// Choosing a rotation channel of a loaded model's animations by "N[:NODE]"
// (animation N, the channel turning node NODE, an index or a name; without
// NODE the first rotation channel), and the channel as a keyframe sequence.
// attitude interp and export (--animation) and scenarios ("keys":
// {"animation": "N[:NODE]"}, scene/animation_keys.hpp) choose the same way.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "math/sequence.hpp"
#include "model/mesh.hpp"

namespace attitude::model {

struct ChannelSelector {
    std::size_t animation = 0;
    std::string node;  // "" for the first rotation channel
};

// "0", "2:Tail", "1:3". The message says what is wrong with the text
// ("'x' is not an animation index (0, 1, ...)").
Result<ChannelSelector> parse_channel_selector(std::string_view text);

// The channel, or why there is none, naming `file`, the animation and the
// nodes its channels turn: "plane.glb has 1 animation", "animation 0 turns
// no node 'Tail' (its rotation channels turn 1 \"Fin\")", "animations[0].
// channels[0] has one key: a constant rotation, not a sequence".
Result<const RotationChannel*> select_rotation_channel(const Model& model,
                                                       const ChannelSelector& selector,
                                                       const std::string& file);

// A channel's keys as a sequence: its times and quaternions, a CUBICSPLINE
// channel's tangents, and the curve that is the channel's own sampler.
struct ChannelKeys {
    std::vector<Keyframe> keys;
    std::vector<CubicTangents> tangents;  // CUBICSPLINE only
    Curve sampler = Curve::GltfLinear;
};
ChannelKeys channel_keys(const RotationChannel& channel);

}  // namespace attitude::model
