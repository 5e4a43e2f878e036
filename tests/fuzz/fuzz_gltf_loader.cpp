// libFuzzer entry point: any bytes, as a .glb or .gltf held in memory, with
// external files refused (folder "") and limits small enough that no input
// within -max_len can make the loader allocate more than a few tens of MB.
// Any crash, sanitizer report, leak or timeout is a loader bug; a refused
// input is not.
//
//   build-fuzz/tests/fuzz/fuzz_gltf_loader -dict=tests/fuzz/gltf.dict CORPUS_COPY
//   (tools/check-sanitizers.sh does this on a copy of tests/fuzz/corpus/)
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "model/gltf_loader.hpp"

namespace {

attitude::model::LoadOptions fuzz_options() {
    attitude::model::LoadOptions o;
    o.placement = attitude::ModelPlacement::Fit;  // the renderers' default
    auto& l = o.limits;
    l.max_file_bytes = 1u << 20;
    l.max_buffer_bytes = 1u << 20;
    l.max_total_bytes = 4u << 20;
    l.max_vertices = 1'000'000;
    l.max_indices = 3'000'000;
    l.max_image_pixels = 1024 * 1024;
    l.max_image_side = 4096;
    l.max_instances = 10'000;
    l.max_animation_keys = 100'000;
    return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const attitude::model::LoadOptions options = fuzz_options();
    auto model = attitude::model::load_gltf_from_memory(data, size, "fuzz.glb", "", options);
    if (!model) return 0;
    // What mesh.hpp promises a renderer; a broken promise is a bug too.
    const auto& m = *model;
    for (const auto& p : m.primitives) {
        const std::size_t n = p.positions.size();
        if (p.normals.size() != n) __builtin_trap();
        if (!p.colors.empty() && p.colors.size() != n) __builtin_trap();
        if (!p.texcoords.empty() && p.texcoords.size() != n) __builtin_trap();
        if (p.indices.size() % 3 != 0) __builtin_trap();
        for (std::uint32_t i : p.indices)
            if (i >= n) __builtin_trap();
        if (p.material < -1 || p.material >= static_cast<int>(m.materials.size())) __builtin_trap();
        for (const auto& v : p.positions)
            if (!is_finite(v)) __builtin_trap();
    }
    for (const auto& mat : m.materials)
        if (mat.base_color_texture < -1 ||
            mat.base_color_texture >= static_cast<int>(m.textures.size()))
            __builtin_trap();
    for (const auto& t : m.textures)
        if (t.width <= 0 || t.height <= 0 ||
            t.rgba.size() !=
                static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height) * 4)
            __builtin_trap();
    // And what it promises of an animation's rotation channels.
    for (const auto& a : m.animations)
        for (const auto& r : a.rotations) {
            const std::size_t n = r.times.size();
            if (n == 0 || r.values.size() != n) __builtin_trap();
            if (r.node < 0) __builtin_trap();
            const bool cubic = r.interpolation == "CUBICSPLINE";
            if (!cubic && r.interpolation != "LINEAR" && r.interpolation != "STEP")
                __builtin_trap();
            if ((cubic ? n : 0) != r.in_tangents.size() ||
                r.in_tangents.size() != r.out_tangents.size())
                __builtin_trap();
            for (std::size_t i = 0; i < n; ++i) {
                if (!std::isfinite(r.times[i]) || (i > 0 && !(r.times[i] > r.times[i - 1])))
                    __builtin_trap();
                const auto& q = r.values[i];
                const double len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
                if (!(std::fabs(len2 - 1.0) < 1e-9)) __builtin_trap();
            }
        }
    return 0;
}
