// The glTF loader's step [5] (the map at the top of gltf_loader.cpp): what
// tinygltf parsed, into model::Model, each range checked before it is read
// (gltf_loader_extract.cpp). Internal to the loader, as are mib and idx,
// which spell sizes and elements in the messages of both its files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "model/gltf_loader.hpp"
#include "model/mesh.hpp"
#include "model/tinygltf.hpp"

namespace attitude::model {

// The scene of `g` (o.scene, else the file's default) flattened into `m`,
// which holds the warnings so far: its nodes, materials and textures, the
// primitives in world space, the bounds and placement, then the rotation
// channels of the animations. `animation_channels[a][k]` is the file's
// index of tinygltf's channel k of animation a (precheck_json). Errors
// name the element: "meshes[0].primitives[1].indices (accessors[4]): ...".
Result<Model> extract_model(const tinygltf::Model& g, const LoadOptions& o,
                            const std::vector<std::vector<std::size_t>>& animation_channels,
                            Model m);

// "123 bytes" under a MiB, else "1.5 MiB".
inline std::string mib(std::uint64_t bytes) {
    if (bytes < (1u << 20)) return std::to_string(bytes) + " bytes";
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
    return s.str();
}

// "accessors[3]".
inline std::string idx(const char* array, std::size_t i) {
    return std::string(array) + "[" + std::to_string(i) + "]";
}

}  // namespace attitude::model
