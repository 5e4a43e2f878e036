// The rendering interface: the few verbs a frame needs, implemented by the
// OpenGL backend (gl_device.cpp) and the Vulkan one (vk_device.cpp). The frame code
// (frame.cpp: layout, labels, overlays) knows no API. A device draws into a
// target: offscreen and read back (headless), or a window (the viewer).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "math/mat.hpp"
#include "render/image.hpp"

namespace attitude::render {

struct Color {
    float r = 0, g = 0, b = 0, a = 1;
};

// Pixels, origin at the top-left corner (SPEC section 1, screen space).
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
};

struct MeshVertex {
    float position[3];
    float normal[3];
    float color[4];
    float texcoord[2];
};
struct LineVertex {
    float position[3];
    float color[4];
};

struct MeshPart {
    std::uint32_t first_index = 0, index_count = 0;
    Color base_color;
    int texture = -1;            // a TextureId from create_texture, or -1
    bool vertex_colors = false;
    bool double_sided = false;
};
struct MeshUpload {
    std::vector<MeshVertex> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<MeshPart> parts;
};

// Mirrors `uniform Draw` in shaders/pipeline.glsl, std140: column-major
// matrices (Mat4::to_column_major_float), vec4s.
struct DrawUniforms {
    std::array<float, 16> object_to_world, world_to_eye, eye_to_clip, normal_to_world;
    std::array<float, 4> base_color{1, 1, 1, 1};
    std::array<float, 4> light_to_world{0, 1, 0, 0.3f};  // xyz toward the light, w ambient
    std::array<float, 4> flags{0, 0, 1, 1};              // vertex colours, texture, clip y sign, opacity
    std::array<float, 4> eye_position{0, 0, 0, 1};
};
static_assert(sizeof(DrawUniforms) == 4 * 64 + 4 * 16, "std140 layout of uniform Draw");

struct DrawState {
    bool depth_test = true;
    bool depth_write = true;
    bool cull_back_faces = true;
    bool blend = false;
};

enum class Topology { Triangles, Lines };

using MeshId = int;
using TextureId = int;
using GeometryId = int;

struct DeviceInfo {
    std::string api;       // "OpenGL" or "Vulkan"
    std::string renderer;  // GL_RENDERER, or the Vulkan device name
    std::string version;   // GL_VERSION, or the driver version
    std::string context;   // how the context was made: "EGL surfaceless", "OSMesa", "GLFW window"
};

class Device {
public:
    virtual ~Device() = default;
    virtual const DeviceInfo& info() const = 0;

    virtual Result<MeshId> create_mesh(const MeshUpload& mesh) = 0;
    virtual Result<TextureId> create_texture(int width, int height, const std::uint8_t* srgb_rgba, bool repeat,
                                             bool nearest) = 0;
    // Overlay geometry (lines, or triangles for text), replaced whole by update.
    virtual GeometryId create_geometry(Topology topology) = 0;
    virtual void update_geometry(GeometryId id, const std::vector<LineVertex>& vertices) = 0;

    // A frame of width x height pixels with `samples` per pixel, cleared to
    // `clear` (colours are linear; targets are sRGB-encoded).
    virtual Result<bool> begin_frame(int width, int height, int samples, Color clear) = 0;
    virtual void set_viewport(Rect r) = 0;  // also the scissor; clears its depth
    virtual void draw_mesh(MeshId mesh, const DrawUniforms& u, const DrawState& s, float opacity = 1.0f) = 0;
    virtual void draw_geometry(GeometryId g, const DrawUniforms& u, const DrawState& s) = 0;
    // Resolves the samples and returns the frame, top row first.
    virtual Result<Image> end_frame() = 0;

    // The vertex shader's clip-space output for every vertex of a mesh, read
    // back from the GPU (transform feedback in OpenGL): the proof that the GPU
    // runs the library's pipeline.
    virtual Result<std::vector<std::array<float, 4>>> capture_clip_positions(MeshId mesh, const DrawUniforms& u) = 0;
};

enum class GlContextKind { Auto, Egl, OsMesa };

// A headless OpenGL 4.5 core device: EGL surfaceless (Mesa's llvmpipe or any
// EGL driver) by default, OSMesa as the fallback, or the one asked for. The
// error says what is missing and what to install or try.
Result<std::unique_ptr<Device>> create_gl_headless(GlContextKind kind = GlContextKind::Auto);

struct VulkanOptions {
    // A substring of the device name, any case ("llvmpipe"); empty: lavapipe
    // (the CPU device) when present, else the first device.
    std::string device_name;
    // VK_LAYER_KHRONOS_validation and a debug messenger that collects every
    // warning and error (vulkan_validation_messages). Debug builds validate
    // whenever the layer is installed, whatever this says.
    bool validation = false;
};

// A headless Vulkan 1.1 device (render/vk_device.cpp), the loader opened at
// run time. Draws exactly what the OpenGL device draws: clip y is negated by
// the shaders (flags.z = -1, so capture_clip_positions' y is the library's
// clip y negated), front faces counter-clockwise, depth [0, 1]. The error says
// what is missing and what to install or try, and lists the devices when
// device_name matches none.
Result<std::unique_ptr<Device>> create_vulkan_headless(const VulkanOptions& options = {});

// What the validation layer reported so far on a Vulkan device (empty when
// validation is off, and for any other device).
std::vector<std::string> vulkan_validation_messages(const Device& device);

}  // namespace attitude::render
