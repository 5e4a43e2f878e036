// The compiled shaders, embedded at build time (cmake/shaders.cmake): GLSL
// with its includes pasted in for OpenGL, SPIR-V for Vulkan.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace attitude::render {

struct ShaderSource {
    const char* glsl;
    std::span<const unsigned char> spirv;
};

// "aircraft.vert", "aircraft.frag", "overlay.vert", "overlay.frag".
std::optional<ShaderSource> find_shader(std::string_view name);

}  // namespace attitude::render
