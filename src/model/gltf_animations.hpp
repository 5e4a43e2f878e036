// The rotation channels of a glTF file's animations (glTF 2.0, 3.11), read
// after tinygltf has parsed the file and checked by the loader's accessor
// reader: internal to the loader (gltf_loader_extract.cpp calls it from its
// extract step); model::Animation in mesh.hpp is what it returns.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "model/mesh.hpp"
#include "model/tinygltf.hpp"

namespace attitude::model {

// Reads accessors[accessor] as floats with exactly `components` per element
// (normalised integers as the specification maps them), every range checked;
// the message names `what` and the accessor.
using AccessorReader = std::function<Result<std::vector<float>>(int accessor, int components,
                                                                const std::string& what)>;

// `channel_sources[a][k]` is the file's index of tinygltf's channel k of
// animation a (tinygltf drops channels it cannot parse). Errors name the
// element: "animations[0].samplers[1].input (accessors[4]): its times must
// increase strictly: element 3 (1.5) is not after element 2 (1.5)".
Result<std::vector<Animation>> extract_animations(
    const tinygltf::Model& g, const std::vector<std::vector<std::size_t>>& channel_sources,
    const AccessorReader& read, std::uint64_t max_keys, std::vector<std::string>& warnings);

}  // namespace attitude::model
