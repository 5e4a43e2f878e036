// The rendering interface: the few verbs a frame needs, implemented by the
// OpenGL backend (gl_device.cpp), the Vulkan one (vk_device.cpp) and the
// recording device of the CPU tests (recording_device.hpp). What a frame
// shows is decided by scene::Plan (scene/plan.hpp); render::Painter draws a
// plan through these verbs. A device draws into a target: offscreen and read
// back (headless), or a window (the viewer).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "math/mat.hpp"
#include "render/image.hpp"
#include "scene/draw_types.hpp"

struct GLFWwindow;  // the viewer's window (render/window.hpp); no GLFW header here

namespace attitude::render {

struct MeshVertex {
    float position[3];
    float normal[3];
    float color[4];
    float texcoord[2];
};
struct MeshPart {
    std::uint32_t first_index = 0, index_count = 0;
    Color base_color;
    int texture = -1;  // a TextureId from create_texture, or -1
    bool vertex_colors = false;
    bool double_sided = false;  // not culled
    bool blend =
        false;  // glTF alphaMode BLEND: blended, no depth writes (part_state); uploaded last
};
struct MeshUpload {
    std::vector<MeshVertex> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<MeshPart> parts;
};

// A 2D user interface drawn over the frame (the viewer's Dear ImGui panels,
// converted in the viewer so that no device knows ImGui). Pixel coordinates
// with the origin at the frame's top-left corner; colours sRGB-encoded RGBA8
// packed as ImGui packs them (r in the low byte); textured by `texture` (a
// TextureId, or -1 for none: colour only) with straight alpha blending.
struct UiVertex {
    float x, y;
    float u, v;
    std::uint32_t rgba;
};
struct UiCommand {
    Rect clip;         // the scissor, pixels, top-left origin
    int texture = -1;  // a TextureId, or -1
    std::uint32_t first_index = 0, index_count = 0;
    std::uint32_t vertex_offset = 0;  // added to each index
};
struct UiDrawList {
    std::vector<UiVertex> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<UiCommand> commands;
};

using MeshId = int;
using TextureId = int;
using GeometryId = int;

// A texture's pixels and sampling, as glTF's sampler gives them.
enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };
struct TextureDesc {
    int width = 0, height = 0;
    const std::uint8_t* srgb_rgba = nullptr;  // width * height * 4 bytes, rows top to bottom
    Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
    bool nearest = false;  // NEAREST filtering, else trilinear (mipmapped)
};

// How many objects a device holds, for the tests that prove what is
// replaced is freed.
struct LiveObjects {
    std::size_t meshes = 0, textures = 0, geometries = 0;
    friend bool operator==(const LiveObjects&, const LiveObjects&) = default;
};

struct DeviceInfo {
    std::string api;       // "OpenGL" or "Vulkan"
    std::string renderer;  // GL_RENDERER, or the Vulkan device name
    std::string version;   // GL_VERSION, or the driver version
    std::string context;   // how the context was made: "EGL surfaceless", "OSMesa", "GLFW window"
};

// Threads: a device is used from one thread, the one that made it (a GL
// context is current on one thread at a time). Several GL devices may share
// that thread: each entry point makes its own context current first. A window
// device's end_frame calls GLFW (the window's size and state, the swap), so
// window devices live on the main thread, as GLFW requires.
class Device {
  public:
    virtual ~Device() = default;
    virtual const DeviceInfo& info() const = 0;

    // Each create has its destroy. Destroying an id the device does not hold
    // (never made, or destroyed already) does nothing; destroying one during
    // a frame takes effect when the frame has been drawn.
    virtual Result<MeshId> create_mesh(const MeshUpload& mesh) = 0;
    virtual void destroy_mesh(MeshId mesh) = 0;
    virtual Result<TextureId> create_texture(const TextureDesc& texture) = 0;
    virtual void destroy_texture(TextureId texture) = 0;
    // Overlay geometry (lines, or triangles for text), replaced whole by update.
    virtual GeometryId create_geometry(Topology topology) = 0;
    virtual void update_geometry(GeometryId id, const std::vector<LineVertex>& vertices) = 0;
    virtual void destroy_geometry(GeometryId id) = 0;
    virtual LiveObjects live_objects() const = 0;

    // A frame of width x height pixels with `samples` per pixel, cleared to
    // `clear` (colours are linear; targets are sRGB-encoded). A size of 0 or
    // less, or above the driver's limits (GL_MAX_RENDERBUFFER_SIZE and
    // GL_MAX_FRAMEBUFFER_WIDTH/HEIGHT; maxImageDimension2D and
    // maxFramebufferWidth/Height), is an error naming the limit, every time
    // it is asked for; the next good size draws as usual.
    virtual Result<bool> begin_frame(int width, int height, int samples, Color clear) = 0;
    // Also the scissor (clamped to the frame); clears its depth. No size (a
    // width or height of 0 or less): the draws until the next viewport draw
    // nothing. Any int is safe: sums are taken in 64 bits and clamped.
    virtual void set_viewport(Rect r) = 0;
    virtual void draw_mesh(MeshId mesh, const DrawUniforms& u, const DrawState& s,
                           float opacity = 1.0f) = 0;
    virtual void draw_geometry(GeometryId g, const DrawUniforms& u, const DrawState& s) = 0;
    // Draws `ui` over the whole frame, after the viewports, no depth test.
    // Call it any number of times after the viewports, before end_frame; each
    // list is drawn over the ones before. A command whose indices or vertices
    // lie past the lists is skipped; clip rects may hold any int.
    virtual void draw_ui(const UiDrawList& ui) = 0;
    // Where this frame's draw_mesh and draw_geometry reached, at most
    // (render/drawn_area.hpp): outside these rectangles every sample still
    // holds begin_frame's clear colour, so a multisampled device resolves
    // only inside them and writes the clear colour elsewhere, the same
    // pixels for less work. Call it after the frame's last draw_mesh and
    // draw_geometry; until then (and in a frame without it) the whole frame
    // is resolved.
    virtual void set_drawn_area(const std::vector<Rect>& rects) = 0;
    // Resolves the samples and ends the frame; a window device also shows
    // it in its window (and presents it).
    virtual Result<bool> end_frame() = 0;
    // The pixels of the frame end_frame ended last, top row first, sRGB
    // RGBA8; they stay readable until the next begin_frame. An error during
    // a frame or before any has ended. Headless devices have the pixels on
    // the host by then (the read-back is part of the frame's work); a window
    // device copies them from its resolved target now, a GPU wait that only
    // the frames read pay (the viewer's F12 screenshot, the tests).
    virtual Result<Image> read_pixels() = 0;

    // The vertex shader's clip-space output for every vertex of a mesh, read
    // back from the GPU (transform feedback in OpenGL): the proof that the GPU
    // runs the library's pipeline.
    virtual Result<std::vector<std::array<float, 4>>> capture_clip_positions(
        MeshId mesh, const DrawUniforms& u) = 0;
};

// Egl: EGL's surfaceless platform (EGL_MESA_platform_surfaceless). EglDevice:
// EGL's device platform (EGL_EXT_platform_device with device enumeration and
// query), the first listed device that makes a context: a GPU's DRM node, or
// Mesa's software device (llvmpipe, EGL_MESA_device_software). OsMesa: Mesa's
// off-screen library.
enum class GlContextKind { Auto, Egl, EglDevice, OsMesa };

// A headless OpenGL 4.5 core device: OSMesa (Mesa's llvmpipe, where Mesa
// still ships it) by default, then EGL surfaceless (llvmpipe or any EGL
// driver, a GPU's included), then the EGL device platform, or the one asked
// for. The error says what each attempt lacked and what to install or try.
Result<std::unique_ptr<Device>> create_gl_headless(GlContextKind kind = GlContextKind::Auto);

struct VulkanOptions {
    // A substring of the device name, any case ("llvmpipe"); empty: lavapipe
    // (the CPU device) when present, else the first device.
    std::string device_name;
    // VK_LAYER_KHRONOS_validation and a debug messenger that collects every
    // warning and error (vulkan_validation_messages). Debug builds validate
    // whenever the layer is installed, whatever this says.
    bool validation = false;
    // How a window device shows its frames (render/x11_shm_present.hpp says
    // why there are two ways): Auto takes X11 shared memory for a CPU device
    // on an X server without DRI3, else the swapchain; SharedMemory is
    // refused where it cannot be used. Headless devices ignore it.
    enum class Present { Auto, Swapchain, SharedMemory };
    Present present = Present::Auto;
};

// A headless Vulkan 1.1 device (render/vk_device.cpp), the loader opened at
// run time. Draws exactly what the OpenGL device draws: clip y is negated by
// the shaders (flags.z = -1, so capture_clip_positions' y is the library's
// clip y negated), front faces counter-clockwise, depth [0, 1]. The error says
// what is missing and what to install or try, and lists the devices when
// device_name matches none.
Result<std::unique_ptr<Device>> create_vulkan_headless(const VulkanOptions& options = {});

// Each backend's headless settings, as the command line's device options
// choose them; create_headless (render/backend.hpp) hands them to the
// backend's factory.
struct HeadlessOptions {
    GlContextKind gl_context = GlContextKind::Auto;
    VulkanOptions vulkan;
};

// Window devices (render/window.hpp opens the window): draw exactly what the
// headless devices draw, into the same offscreen targets, and at end_frame
// copy the resolved frame into the window and present it. The frame's size is
// whatever begin_frame asks (the viewer passes the framebuffer size, so high
// DPI is honoured); a window of another size gets the frame scaled. vsync:
// wait for the display (swap interval 1, FIFO) or not (0, MAILBOX/IMMEDIATE
// where offered). The GL window must have been opened for OpenGL 4.5 core and
// the Vulkan one with GLFW_NO_API.
Result<std::unique_ptr<Device>> create_gl_window(GLFWwindow* window, bool vsync = true);
Result<std::unique_ptr<Device>> create_vulkan_window(GLFWwindow* window,
                                                     const VulkanOptions& options = {},
                                                     bool vsync = true);

// What the validation layer reported so far on a Vulkan device (empty when
// validation is off, and for any other device).
std::vector<std::string> vulkan_validation_messages(const Device& device);

}  // namespace attitude::render
