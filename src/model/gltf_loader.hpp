// Loading glTF 2.0 (.gltf with separate files or data URIs, and .glb) into the
// plain mesh data of mesh.hpp, safely. tinygltf 2.7.0 does the JSON parsing;
// everything it does not check is checked here before any byte is read:
// file access stays inside the model's folder, every accessor, bufferView,
// buffer and index range is checked with overflow-safe arithmetic, and caps
// keep a hostile file from allocating or decoding without bound.
// docs/models.md lists every limit and message.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/model_placement.hpp"
#include "core/result.hpp"
#include "model/mesh.hpp"

namespace attitude::model {

// Caps on what a file may make the loader read, allocate or decode. The
// defaults fit any reasonable model; each is overridable (attitude info
// --limit NAME=VALUE).
struct LoaderLimits {
    std::uint64_t max_file_bytes = 256ull << 20;      // the .gltf/.glb and each file it names
    std::uint64_t max_buffer_bytes = 256ull << 20;    // each buffer
    std::uint64_t max_total_bytes = 1024ull << 20;    // all files and buffers together
    std::uint64_t max_vertices = 16'000'000;          // after flattening, all primitives
    std::uint64_t max_indices = 48'000'000;           // after flattening, all primitives
    std::uint64_t max_image_pixels = 8192ull * 8192;  // width * height of each image
    std::uint32_t max_image_side = 16384;
    std::uint32_t max_json_depth = 64;
    std::uint32_t max_node_depth = 256;
    std::uint64_t max_instances = 100'000;         // mesh instances in the scene
    std::uint64_t max_animation_keys = 1'000'000;  // keys of each animation sampler
};

// Set a limit from "NAME=VALUE" (the names are the field names above without
// "max_"). The message names the setting at fault.
Result<bool> set_limit(LoaderLimits& limits, const std::string& assignment);

struct LoadOptions {
    std::optional<int> scene;  // default: the file's default scene, else scene 0
    ModelPlacement placement = ModelPlacement::AsAuthored;
    bool decode_images = true;
    LoaderLimits limits;
};

// The message of an error names the file and the glTF element:
// "model.gltf: accessors[3]: reads 1200 bytes past the end of bufferViews[1]".
Result<Model> load_gltf(const std::string& path, const LoadOptions& options = {});

// The same, for a file already in memory (the fuzzer's entry point). `folder`
// is where its external files would live; empty means external files are
// refused.
Result<Model> load_gltf_from_memory(const std::uint8_t* data, std::size_t size,
                                    const std::string& name, const std::string& folder,
                                    const LoadOptions& options = {});

}  // namespace attitude::model
