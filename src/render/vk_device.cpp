// The Vulkan 1.1 backend, headless or in a GLFW window: the loader
// (libvulkan.so.1) opened with dlopen and every entry point fetched through
// vkGetInstanceProcAddr and vkGetDeviceProcAddr, so that a machine without
// Vulkan gets a message instead of a loader error. Frames are drawn into a
// multisampled sRGB colour target with a D32 depth target, resolved by a
// pass of ours (shaders/resolve.*, only where the frame's draws reached when
// told: set_drawn_area), copied to a host-visible buffer and read back. It mirrors
// gl_device.cpp draw for draw, the viewer's panels (draw_ui) included.
//
// The window device (create_vulkan_window) draws into exactly the same
// targets, so a window frame is a headless frame, and shows it one of two
// ways (VulkanOptions::Present). Through a swapchain: at end_frame it
// acquires a swapchain image, blits the resolved frame into it (scaled,
// filtered, when the sizes differ), submits waiting on the acquire and
// signalling the image's own semaphore, and presents. A resized window (or
// the driver's SUBOPTIMAL / OUT_OF_DATE) gets a new swapchain; a window with
// no area (minimised) skips the present. Or, for a CPU device on an X server
// without DRI3, through X11 shared memory (x11_shm_present.hpp says why): the
// frame is read back as a headless one and put on the window from there.
// read_pixels copies a swapchain frame's pixels on demand; a headless (or
// shared-memory) frame's copy is part of the frame.
//
// Conventions (SPEC section 1):
//   - y: Vulkan's framebuffer y points down, so every draw runs the shaders
//     with flags.z = kClipYSign = -1 (shaders/pipeline.glsl, eye_to_clip
//     negates clip y). That is the one place the y direction is handled: the
//     viewport keeps a positive height and the read-back keeps the rows in
//     order (row 0 is the top in Vulkan).
//   - winding: Vulkan decides facing from the signed area in framebuffer
//     coordinates with the opposite sign to OpenGL's window coordinates, so
//     with y flipped in clip space a triangle counter-clockwise on screen is
//     counter-clockwise to both: VK_FRONT_FACE_COUNTER_CLOCKWISE, cull back.
//   - depth: Vulkan's clip z is [0, w] natively (GL gets it from
//     glClipControl); the viewport's depth range is [0, 1]; test LESS.
//   - colour: VK_FORMAT_R8G8B8A8_SRGB targets and textures; clear colours are
//     linear and encoded on store, as glClearColor is with GL_FRAMEBUFFER_SRGB.
//
// State: DrawState's four toggles select a pipeline variant, created on first
// use and cached by (program, toggles, samples); viewport and scissor are
// dynamic. Uniforms: each draw's 320-byte Draw block is written into a
// per-frame ring of host-visible buffers and bound with a dynamic offset (set
// 0, binding 0) together with the part's texture (binding 1). One command
// buffer per frame, submitted at end_frame and waited for with a fence.
//
// The backend's files, by concern (namespace render::vk; each starts with
// what it holds):
//   - vk_loader.hpp/.cpp: the entry points (the X-macro lists and the Vk
//     table), opening libvulkan, the driver manifests, Vulkan's error names,
//     and VkOwned, the owner of a handle (every object the backend makes is
//     held by one, so what goes frees itself);
//   - vk_context.hpp/.cpp: the instance, debug messenger and validation log,
//     the window's surface, the physical device's choice, the logical device
//     with its queue, command buffers and fences (Context);
//   - vk_resources.cpp: the Context's memory, buffers, images, textures,
//     barriers and one-off commands;
//   - vk_passes.hpp/.cpp: the frame's render passes and targets, the
//     resolve and capture passes (Passes);
//   - vk_pipelines.cpp: the Passes' draw programs, pipeline variants and
//     descriptor sets;
//   - vk_pipeline_builder.hpp/.cpp: one description of a graphics pipeline
//     (PipelineDesc), from which the resolve, capture and draw pipelines
//     are all made;
//   - vk_swapchain.hpp/.cpp: the window's swapchain and presentation
//     (Presenter); x11_shm_present.hpp/.cpp, the other way to a window
//     (X11ShmPresenter, no Vulkan in it);
//   - here: VulkanDevice, the Device verbs (meshes, textures, geometry,
//     frames, draws, the user interface, the capture), the per-frame stream
//     of uniforms and vertices, and the factories.
#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/depth_rects.hpp"
#include "render/device.hpp"
#include "render/frame_checks.hpp"
#include "render/vk_context.hpp"
#include "render/vk_passes.hpp"
#include "render/vk_swapchain.hpp"
#include "render/x11_shm_present.hpp"

namespace attitude::render {

namespace {

using namespace vk;  // the backend's parts (render/vk_*.hpp)

// Vulkan's framebuffer y points down: clip y is negated in the vertex shader
// (shaders/pipeline.glsl, eye_to_clip). gl_device.cpp has +1.
constexpr float kClipYSign = -1.0f;
constexpr VkDeviceSize kStreamChunk = 1 << 20;  // per-frame uniforms and overlay vertices

struct VulkanMesh {
    Buffer vertices, indices;
    std::uint32_t vertex_count = 0;
    std::vector<MeshPart> parts;
};
struct VulkanGeometry {
    Topology topology = Topology::Lines;
    std::vector<LineVertex> vertices;
    // Where this frame's copy lies in the stream (uploaded on first draw in a
    // frame: a frame may update and draw the same geometry many times).
    std::uint64_t epoch = 0;
    std::size_t chunk = 0;
    VkDeviceSize offset = 0;
};

class VulkanDevice : public Device {
  public:
    // Headless when window is null; else the window device, which presents
    // every frame to `window` (opened with GLFW_NO_API).
    static Result<std::unique_ptr<Device>> create(const VulkanOptions& options,
                                                  GLFWwindow* window = nullptr, bool vsync = true) {
        auto gipa = open_loader();
        if (!gipa) return gipa.error();
        const auto make = [&]() -> Result<std::unique_ptr<Device>> {
            auto d = std::unique_ptr<VulkanDevice>(new VulkanDevice());
            d->ctx_.vk.vkGetInstanceProcAddr = gipa->get_instance_proc_addr;
            d->ctx_.window = window;
            auto ok = d->init(options, vsync);
            if (!ok) return ok.error();
            return std::unique_ptr<Device>(std::move(d));
        };
        // The default headless device is lavapipe: the loader is pointed at
        // lavapipe's manifest alone (VK_DRIVER_FILES, for the instance's
        // creation only), since opening every installed driver (radv, anv,
        // hasvk here) costs about 16 ms of a 0.2 s shot. Not when the user
        // names a device or sets the loader's driver variables; and without
        // lavapipe there, the unrestricted search as before.
        // VK_LUNARG_direct_driver_loading would name the driver without
        // touching the environment, but Debian 12's loader (1.3.239) does not
        // offer that extension, and Mesa 22.3's lavapipe negotiates loader
        // interface 5 where direct loading needs 7 (both checked 2026-12-16):
        // the variable is set for the one call and restored.
        const bool user_drivers = std::getenv("VK_DRIVER_FILES") ||
                                  std::getenv("VK_ICD_FILENAMES") ||
                                  std::getenv("VK_ADD_DRIVER_FILES");
        if (window || !options.device_name.empty() || user_drivers) return make();
        std::string lavapipe;
        for (const auto& m : driver_manifests())
            if (m.filename().string().starts_with("lvp_icd"))
                lavapipe += (lavapipe.empty() ? "" : ":") + m.string();
        if (lavapipe.empty()) return make();
        setenv("VK_DRIVER_FILES", lavapipe.c_str(), 1);
        auto restricted = make();
        unsetenv("VK_DRIVER_FILES");
        if (restricted) return restricted;
        return make();
    }

    // vkDeviceWaitIdle first; then the members, each owning its objects, in
    // reverse order: textures, meshes, the stream, the targets, the passes,
    // pipelines and descriptor pools, the window's swapchains, and last the
    // Context (the device, the surface, the instance; see Context).
    ~VulkanDevice() override {
        ctx_.log.mark_teardown();
        if (ctx_.device_loaded) vk_.vkDeviceWaitIdle(ctx_.device);
    }

    const DeviceInfo& info() const override { return ctx_.info; }

    std::vector<std::string> messages() const { return ctx_.log.messages(); }

    Result<MeshId> create_mesh(const MeshUpload& mesh) override {
        VulkanMesh m;
        m.vertex_count = static_cast<std::uint32_t>(mesh.vertices.size());
        m.parts = mesh.parts;
        const VkDeviceSize vbytes = mesh.vertices.size() * sizeof(MeshVertex);
        const VkDeviceSize ibytes = mesh.indices.size() * sizeof(std::uint32_t);
        auto vb = ctx_.create_buffer(std::max<VkDeviceSize>(vbytes, 16),
                                     VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
        if (!vb) return vb.error();
        m.vertices = std::move(vb).value();
        auto ib = ctx_.create_buffer(std::max<VkDeviceSize>(ibytes, 16),
                                     VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
        if (!ib) return ib.error();
        m.indices = std::move(ib).value();
        if (vbytes) std::memcpy(m.vertices.mapped, mesh.vertices.data(), vbytes);
        if (ibytes) std::memcpy(m.indices.mapped, mesh.indices.data(), ibytes);
        const MeshId id = next_id_++;
        meshes_[id] = std::move(m);
        return id;
    }

    // Out of the maps at once (a later draw cannot name them); their Vulkan
    // objects once no frame can read them (retire).
    void destroy_mesh(MeshId id) override {
        auto node = meshes_.extract(id);
        if (node.empty()) return;
        retire(retired_meshes_, std::move(node.mapped()));
    }

    void destroy_texture(TextureId id) override {
        auto node = textures_.extract(id);
        if (node.empty()) return;
        passes_.forget_texture(id);
        retire(retired_textures_, std::move(node.mapped()));
    }

    void destroy_geometry(GeometryId id) override {
        geometry_.erase(id);
    }  // its copies live in the frame's stream

    LiveObjects live_objects() const override {
        return {meshes_.size(), textures_.size(), geometry_.size()};
    }

    Result<TextureId> create_texture(const TextureDesc& desc) override {
        auto t = ctx_.make_texture(desc);
        if (!t) return t.error();
        const TextureId id = next_id_++;
        textures_[id] = std::move(t).value();
        return id;
    }

    GeometryId create_geometry(Topology topology) override {
        VulkanGeometry g;
        g.topology = topology;
        const GeometryId id = next_id_++;
        geometry_[id] = std::move(g);
        return id;
    }

    void update_geometry(GeometryId id, const std::vector<LineVertex>& vertices) override {
        VulkanGeometry& g = geometry_.at(id);
        g.vertices = vertices;
        g.epoch = 0;  // upload again on the next draw
    }

    Result<bool> begin_frame(int width, int height, int samples, Color clear) override {
        frame_read_back_ = frame_ended_ =
            false;  // the last frame's pixels are drawn over from here
        if (width <= 0 || height <= 0)
            return error("Vulkan: a frame needs a positive size, not " + std::to_string(width) +
                         "x" + std::to_string(height));
        if (recording_) abandon_frame();
        release_retired();
        samples = passes_.clamp_samples(samples);
        if (width != targets_.width || height != targets_.height || samples != targets_.samples) {
            targets_ = {};  // the frame before has finished (end_frame waits for it)
            auto made = passes_.make_targets(width, height, samples, white_.sampler);
            if (!made) return made.error();
            targets_ = std::move(made).value();
        }
        deferred_.clear();
        ++epoch_;
        stream_chunk_ = 0;
        stream_offset_ = 0;
        bound_pipeline_ = VK_NULL_HANDLE;

        VkCommandBufferBeginInfo begin{};
        begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        if (VkResult r = vk_.vkBeginCommandBuffer(frame_cmd_, &begin); r != VK_SUCCESS)
            return vk_error("vkBeginCommandBuffer", r);
        recording_ = true;
        pending_ui_.clear();  // an abandoned frame's
        clear_ = clear;
        drawn_area_.reset();
        VkClearValue clears[2]{};
        clears[0].color = {{clear.r, clear.g, clear.b, clear.a}};
        clears[1].depthStencil = {1.0f, 0};
        VkRenderPassBeginInfo rp{};
        rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
        rp.renderPass = targets_.pass;
        rp.framebuffer = targets_.framebuffer;
        rp.renderArea = {{0, 0},
                         {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height)}};
        rp.clearValueCount = 2;
        rp.pClearValues = clears;
        vk_.vkCmdBeginRenderPass(frame_cmd_, &rp, VK_SUBPASS_CONTENTS_INLINE);
        // The whole frame, no scissor to speak of (GL: glViewport, scissor off).
        VkViewport vp{0, 0, float(width), float(height), 0.0f, 1.0f};
        vk_.vkCmdSetViewport(frame_cmd_, 0, 1, &vp);
        VkRect2D all{{0, 0},
                     {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height)}};
        vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &all);
        viewport_empty_ = false;
        viewport_size_ = {float(width), float(height)};
        depth_written_.begin_frame(width, height);
        return true;
    }

    void set_viewport(Rect r) override {
        if (!recording_) return;
        // Rect is top-left based, as Vulkan's framebuffer is: used as it is,
        // with a positive height (y is flipped in clip space instead).
        viewport_empty_ = r.width <= 0 || r.height <= 0;
        if (viewport_empty_) {  // glViewport(0 wide) draws nothing either
            depth_written_.set_viewport({});
            return;
        }
        // The viewport within the device's limits, as GL clamps it: at most
        // maxViewportDimensions, its origin and far edge inside
        // viewportBoundsRange. Sums in 64 bits: r.x + r.width may not fit an int.
        const auto fit = [](int origin, int size, std::uint32_t max_size, double lo, double hi) {
            const double extent = std::min<double>(size, max_size);
            const double start = std::clamp<double>(origin, lo, std::max(lo, hi - extent));
            return std::pair{float(start), float(extent)};
        };
        const auto lo = static_cast<double>(ctx_.limits.viewportBoundsRange[0]),
                   hi = static_cast<double>(ctx_.limits.viewportBoundsRange[1]);
        const auto [vx, vw] = fit(r.x, r.width, ctx_.limits.maxViewportDimensions[0], lo, hi);
        const auto [vy, vh] = fit(r.y, r.height, ctx_.limits.maxViewportDimensions[1], lo, hi);
        VkViewport vp{vx, vy, vw, vh, 0.0f, 1.0f};
        vk_.vkCmdSetViewport(frame_cmd_, 0, 1, &vp);
        viewport_size_ = {vw, vh};  // for the wide lines' pixels
        const PixelBox box = clamped_to_frame(r, targets_.width, targets_.height);
        const int x0 = box.x0, y0 = box.y0, x1 = box.x1, y1 = box.y1;
        VkRect2D scissor{
            {x0, y0}, {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
        vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &scissor);
        // Cleared only where this frame wrote depth already (depth_rects.hpp).
        if (depth_written_.set_viewport({x0, y0, x1, y1})) {
            VkClearAttachment depth{};
            depth.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT;
            depth.clearValue.depthStencil = {1.0f, 0};
            VkClearRect rect{scissor, 0, 1};
            vk_.vkCmdClearAttachments(frame_cmd_, 1, &depth, 1, &rect);
        }
    }

    void draw_mesh(MeshId id, const DrawUniforms& u, const DrawState& s, float opacity) override {
        if (!recording_ || viewport_empty_) return;
        const VulkanMesh& m = meshes_.at(id);
        if (s.depth_test && s.depth_write) depth_written_.wrote_depth();
        const VkDeviceSize zero = 0;
        vk_.vkCmdBindVertexBuffers(frame_cmd_, 0, 1, m.vertices.buffer.address(), &zero);
        vk_.vkCmdBindIndexBuffer(frame_cmd_, m.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
        for (const MeshPart& p : m.parts) {
            DrawUniforms pu = u;
            pu.base_color = {p.base_color.r, p.base_color.g, p.base_color.b, p.base_color.a};
            pu.flags[0] = p.vertex_colors ? 1.0f : 0.0f;
            pu.flags[1] = p.texture >= 0 ? 1.0f : 0.0f;
            pu.flags[2] = kClipYSign;
            pu.flags[3] = opacity;
            if (!bind(Program::Mesh, part_state(s, p), pu, p.texture)) return;
            vk_.vkCmdDrawIndexed(frame_cmd_, p.index_count, 1, p.first_index, 0, 0);
        }
    }

    void draw_geometry(GeometryId id, const DrawUniforms& u, const DrawState& s) override {
        if (!recording_ || viewport_empty_) return;
        VulkanGeometry& g = geometry_.at(id);
        if (g.vertices.empty()) return;
        if (g.epoch != epoch_) {
            const VkDeviceSize bytes = g.vertices.size() * sizeof(LineVertex);
            auto at = stream_alloc(bytes, 16);
            if (!at) return fail(at.error().message);
            std::memcpy(chunks_[at->first].mapped + at->second, g.vertices.data(), bytes);
            g.epoch = epoch_;
            g.chunk = at->first;
            g.offset = at->second;
        }
        if (s.depth_test && s.depth_write) depth_written_.wrote_depth();
        DrawUniforms gu = u;
        gu.flags[2] = kClipYSign;
        gu.line[0] = viewport_size_[0], gu.line[1] = viewport_size_[1];
        if (!bind(g.topology == Topology::Lines ? Program::Lines : Program::Triangles, s, gu, -1))
            return;
        vk_.vkCmdBindVertexBuffers(frame_cmd_, 0, 1, chunks_[g.chunk].buffer.address(), &g.offset);
        vk_.vkCmdDraw(frame_cmd_, static_cast<std::uint32_t>(g.vertices.size()), 1, 0, 0);
    }

    void draw_ui(const UiDrawList& ui) override {
        if (!recording_ || ui.commands.empty() || ui.vertices.empty() || ui.indices.empty()) return;
        // With several samples, kept until end_frame draws it in the resolve
        // pass, over the resolved frame: the interface and the labels gain
        // nothing from multisampling (their edges are coverage in their
        // textures), and blending them into every sample of the whole window
        // was most of a viewer frame on lavapipe (tools/bench/README.md).
        if (targets_.samples > 1) {
            pending_ui_.push_back(ui);
            return;
        }
        draw_ui_now(ui);
    }

    void draw_ui_now(const UiDrawList& ui) {
        // A command whose indices or vertices lie past the lists is skipped
        // (render/frame_checks.hpp); the others still draw. An unknown
        // texture draws colour only, as -1 does.
        const VkDeviceSize vbytes = ui.vertices.size() * sizeof(UiVertex),
                           ibytes = ui.indices.size() * sizeof(std::uint32_t);
        auto vat = stream_alloc(vbytes, 16);
        if (!vat) return fail(vat.error().message);
        std::memcpy(chunks_[vat->first].mapped + vat->second, ui.vertices.data(), vbytes);
        auto iat = stream_alloc(ibytes, 16);
        if (!iat) return fail(iat.error().message);
        std::memcpy(chunks_[iat->first].mapped + iat->second, ui.indices.data(), ibytes);

        // Pixels to clip space (render/frame_checks.hpp); flags.z then flips
        // y for Vulkan as for every other draw.
        const float w = float(targets_.width), h = float(targets_.height);
        DrawUniforms u;
        const std::array<float, 16> identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        u.object_to_world = u.world_to_eye = u.normal_to_world = identity;
        u.eye_to_clip = pixel_to_clip(targets_.width, targets_.height);
        u.flags = {0, 0, kClipYSign, 1};
        const DrawState state{false, false, false, true};  // no depth, no culling, straight alpha

        VkViewport vp{0, 0, w, h, 0.0f, 1.0f};
        vk_.vkCmdSetViewport(frame_cmd_, 0, 1, &vp);
        vk_.vkCmdBindVertexBuffers(frame_cmd_, 0, 1, chunks_[vat->first].buffer.address(),
                                   &vat->second);
        vk_.vkCmdBindIndexBuffer(frame_cmd_, chunks_[iat->first].buffer, iat->second,
                                 VK_INDEX_TYPE_UINT32);
        int bound_texture = -2;  // none yet
        for (const UiCommand& c : ui.commands) {
            const PixelBox clip = clamped_to_frame(c.clip, targets_.width, targets_.height);
            if (clip.empty() || !ui_command_in_bounds(ui, c)) continue;
            const int x0 = clip.x0, y0 = clip.y0, x1 = clip.x1, y1 = clip.y1;
            const int texture = textures_.count(c.texture) ? c.texture : -1;
            if (texture != bound_texture) {
                // Its own uniform slot: the stream keeps every draw's block.
                u.flags[1] = texture >= 0 ? 1.0f : 0.0f;
                if (!bind(Program::Ui, state, u, texture)) return;
                bound_texture = texture;
            }
            // The clip rect is top-left based, as Vulkan's framebuffer is.
            VkRect2D scissor{
                {x0, y0},
                {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
            vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &scissor);
            vk_.vkCmdDrawIndexed(frame_cmd_, c.index_count, 1, c.first_index,
                                 static_cast<std::int32_t>(c.vertex_offset), 0);
        }
        VkRect2D all{{0, 0},
                     {static_cast<std::uint32_t>(targets_.width),
                      static_cast<std::uint32_t>(targets_.height)}};
        vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &all);
        depth_written_.set_scissor({0, 0, targets_.width, targets_.height});
    }

    void set_drawn_area(const std::vector<Rect>& rects) override { drawn_area_ = rects; }

    Result<bool> end_frame() override {
        if (!recording_) return error("Vulkan: end_frame without begin_frame");
        recording_ = false;
        vk_.vkCmdEndRenderPass(frame_cmd_);
        if (targets_.samples > 1) {
            passes_.record_resolve(frame_cmd_, targets_, clear_, drawn_area_);
            bound_pipeline_ = VK_NULL_HANDLE;
            // The interface over the resolved frame (draw_ui), in the
            // resolve pass, then the pass ends.
            in_resolve_pass_ = true;
            for (const UiDrawList& ui : pending_ui_)
                draw_ui_now(ui);
            in_resolve_pass_ = false;
            pending_ui_.clear();
            vk_.vkCmdEndRenderPass(frame_cmd_);
            bound_pipeline_ = VK_NULL_HANDLE;
        }
        // A headless frame is read (that is what it is for): the copy is
        // part of its commands. A window frame's waits for read_pixels.
        const bool read_back = !presenter_;
        if (read_back) record_read_back(frame_cmd_);
        std::optional<std::uint32_t> shown;  // the swapchain image this frame goes to
        if (presenter_) {
            auto acquired =
                presenter_->acquire_and_blit(targets_.color.image, targets_.width, targets_.height);
            if (!acquired) {
                abandon_commands();
                return acquired.error();
            }
            shown = *acquired;
        }
        if (VkResult r = vk_.vkEndCommandBuffer(frame_cmd_); r != VK_SUCCESS) {
            if (shown) presenter_->forget_acquire();
            return vk_error("vkEndCommandBuffer", r);
        }
        if (shown) {
            if (auto ok = presenter_->submit_and_present(*shown); !ok) return ok.error();
        } else if (auto ok = ctx_.submit_and_wait(frame_cmd_, ctx_.frame_fence); !ok) {
            return ok.error();
        }
        if (!deferred_.empty()) return error(deferred_);
        frame_ended_ = true;
        frame_read_back_ = read_back;
        // Shown through shared memory: the read-back frame, as headless.
        if (shared_memory_)
            if (auto ok = shared_memory_->present(targets_.readback.mapped, targets_.width,
                                                  targets_.height);
                !ok)
                return ok.error();
        return true;
    }

    // The resolved target stays in TRANSFER_SRC after the frame (the render
    // or resolve pass leaves it there; the window's blit only reads it) until
    // begin_frame draws the next.
    Result<Image> read_pixels() override {
        if (recording_) return error("Vulkan: read_pixels during a frame (end it first)");
        if (!frame_ended_) return error("Vulkan: read_pixels before a frame has ended");
        if (!frame_read_back_) {
            if (auto ok = ctx_.once([&](VkCommandBuffer cmd) { record_read_back(cmd); }); !ok)
                return ok.error();
            frame_read_back_ = true;
        }
        // Vulkan's row 0 is the top: the rows are already in image order.
        Image image{targets_.width, targets_.height, {}};
        image.rgba.assign(targets_.readback.mapped,
                          targets_.readback.mapped + targets_.readback.size);
        return image;
    }

    Result<std::vector<std::array<float, 4>>> capture_clip_positions(
        MeshId id, const DrawUniforms& u) override {
        if (!passes_.can_capture())
            return error(
                "Vulkan: capturing clip positions needs the vertexPipelineStoresAndAtomics "
                "feature, which " +
                ctx_.info.renderer + " lacks");
        const VulkanMesh& m = meshes_.at(id);
        std::vector<std::array<float, 4>> clip(m.vertex_count);
        if (m.vertex_count == 0) return clip;
        const VkDeviceSize bytes = VkDeviceSize{m.vertex_count} * 16;
        auto out = ctx_.create_buffer(bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        if (!out) return out.error();
        DrawUniforms cu = u;
        cu.flags[2] = kClipYSign;
        auto done = passes_.capture(cu, m.vertices.buffer, m.vertex_count, out->buffer, bytes);
        if (!done) return done.error();
        std::memcpy(clip.data(), out->mapped, bytes);
        return clip;
    }

  private:
    VulkanDevice() = default;

    // ---- set-up ---------------------------------------------------------------

    // The Context (instance to fences), the draw programs, a white texture,
    // the resolve and capture passes, and the window's swapchain: in this
    // order, as their Vulkan objects are made.
    Result<bool> init(const VulkanOptions& options, bool vsync) {
        if (auto ok = ctx_.init(options); !ok) return ok.error();
        if (auto ok = passes_.init_draw(); !ok) return ok.error();
        // Untextured parts still bind something at binding 1.
        const std::uint8_t white[4] = {255, 255, 255, 255};
        auto w = ctx_.make_texture({1, 1, white, Wrap::ClampToEdge, Wrap::ClampToEdge, true});
        if (!w) return w.error();
        white_ = std::move(w).value();
        if (auto ok = passes_.init_resolve(); !ok) return ok.error();

        if (ctx_.vertex_stores) {
            auto ok = passes_.init_capture();
            if (!ok) return ok.error();
        }
        if (ctx_.window) {
            using P = VulkanOptions::Present;
            std::string why_not = "Vulkan: " + ctx_.info.renderer + " is not a CPU device";
            if (options.present == P::SharedMemory ||
                (options.present == P::Auto && ctx_.cpu_device))
                shared_memory_ =
                    X11ShmPresenter::open(ctx_.window, options.present == P::Auto, vsync, why_not);
            if (shared_memory_) {
                ctx_.info.context += ", shown through X11 shared memory";
                return true;
            }
            if (options.present == P::SharedMemory)
                return error(
                    "Vulkan: the window's frames cannot be shown through X11 shared memory "
                    "(--vk-present x11-shm): " +
                    why_not);
            presenter_ = std::make_unique<Presenter>(ctx_, vsync);
            auto ok = presenter_->init();
            if (!ok) return ok.error();
            ctx_.info.context += ", shown by a swapchain";
        }
        return true;
    }

    // A frame begun and never ended: drop what it recorded.
    void abandon_frame() {
        vk_.vkCmdEndRenderPass(frame_cmd_);
        vk_.vkEndCommandBuffer(frame_cmd_);  // begin_frame's vkBeginCommandBuffer resets it
        recording_ = false;
    }

    // A frame whose render pass has ended but that cannot be submitted.
    void abandon_commands() { vk_.vkEndCommandBuffer(frame_cmd_); }

    void fail(const std::string& message) {
        if (deferred_.empty()) deferred_ = message;
    }

    // The copy of the resolved target (in TRANSFER_SRC) into the read-back
    // buffer, made visible to the host.
    void record_read_back(VkCommandBuffer cmd) {
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {static_cast<std::uint32_t>(targets_.width),
                            static_cast<std::uint32_t>(targets_.height), 1};
        vk_.vkCmdCopyImageToBuffer(cmd, targets_.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   targets_.readback.buffer, 1, &copy);
        ctx_.host_read_barrier(cmd, targets_.readback.buffer, VK_PIPELINE_STAGE_TRANSFER_BIT,
                               VK_ACCESS_TRANSFER_WRITE_BIT);
    }

    // ---- destroying what a frame may still read --------------------------------

    // Outside a frame the GPU is waited for and `object` goes now; during
    // one it is kept in `retired` until the next frame begins or the device
    // goes, after the GPU has finished with the frame that may have drawn it.
    template <class Object>
    void retire(std::vector<Object>& retired, Object&& object) {
        if (!recording_) {
            vk_.vkDeviceWaitIdle(ctx_.device);
            [[maybe_unused]] const Object gone = std::move(object);  // freed here
            return;
        }
        retired.push_back(std::move(object));
    }
    void release_retired() {
        if (retired_meshes_.empty() && retired_textures_.empty()) return;
        vk_.vkDeviceWaitIdle(ctx_.device);
        retired_meshes_.clear();
        retired_textures_.clear();
    }

    // ---- per-draw state ---------------------------------------------------------

    // Bytes in the frame's stream: (chunk, offset). Chunks stay allocated and
    // are reused from the start each frame (the previous frame has finished).
    Result<std::pair<std::size_t, VkDeviceSize>> stream_alloc(VkDeviceSize size,
                                                              VkDeviceSize align) {
        for (;;) {
            if (stream_chunk_ < chunks_.size()) {
                const VkDeviceSize offset = (stream_offset_ + align - 1) / align * align;
                if (offset + size <= chunks_[stream_chunk_].size) {
                    stream_offset_ = offset + size;
                    return std::pair{stream_chunk_, offset};
                }
                ++stream_chunk_;
                stream_offset_ = 0;
                continue;
            }
            auto chunk = ctx_.create_buffer(std::max(kStreamChunk, size),
                                            VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT |
                                                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                                                VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
            if (!chunk) return chunk.error();
            chunks_.push_back(std::move(chunk).value());
        }
    }

    // The pipeline for this program and state at the frame's sample count,
    // its uniforms in the stream and the descriptor set that points there.
    bool bind(Program program, const DrawState& s, const DrawUniforms& u, TextureId texture) {
        auto p = passes_.pipeline(program, s, targets_.samples, in_resolve_pass_);
        if (!p) return fail(p.error().message), false;
        if (*p != bound_pipeline_) {
            vk_.vkCmdBindPipeline(frame_cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, *p);
            bound_pipeline_ = *p;
        }
        auto at = stream_alloc(
            sizeof u, std::max<VkDeviceSize>(ctx_.limits.minUniformBufferOffsetAlignment, 16));
        if (!at) return fail(at.error().message), false;
        std::memcpy(chunks_[at->first].mapped + at->second, &u, sizeof u);
        auto set =
            passes_.draw_set(at->first, chunks_[at->first].buffer, texture, textures_, white_);
        if (!set) return fail(set.error().message), false;
        const auto offset = static_cast<std::uint32_t>(at->second);
        vk_.vkCmdBindDescriptorSets(frame_cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS,
                                    passes_.draw_layout(), 0, 1, &*set, 1, &offset);
        return true;
    }

    // ---- state ------------------------------------------------------------------

    // The members go in reverse order: everything made from the device
    // before the Context, which goes last (see Context).
    Context ctx_;
    // Shorthands for the verbs: the Context's entry points and frame commands.
    const Vk& vk_ = ctx_.vk;
    const VkCommandBuffer& frame_cmd_ = ctx_.frame_cmd;

    // The window device's: a swapchain's Presenter, or shared memory's (one
    // of them; both null headless).
    std::unique_ptr<Presenter> presenter_;
    std::unique_ptr<X11ShmPresenter> shared_memory_;

    Passes passes_{ctx_};
    VulkanTexture white_;

    Targets targets_;
    bool recording_ = false, viewport_empty_ = false;
    std::array<float, 2> viewport_size_{1, 1};  // the current viewport's, pixels (wide lines)
    std::vector<UiDrawList>
        pending_ui_;  // a multisampled frame's interface, drawn after the resolve
    Color clear_;     // begin_frame's, for the resolve pass's clear
    std::optional<std::vector<Rect>>
        drawn_area_;  // set_drawn_area's, this frame; none: the whole frame
    bool in_resolve_pass_ = false;
    bool frame_ended_ = false;         // targets_ hold a frame end_frame ended
    bool frame_read_back_ = false;     // ... and targets_.readback holds its pixels
    DepthWrittenRects depth_written_;  // where set_viewport must clear depth
    VkPipeline bound_pipeline_ = VK_NULL_HANDLE;
    std::string deferred_;  // the first error inside a frame, returned by end_frame
    std::vector<Buffer> chunks_;
    std::size_t stream_chunk_ = 0;
    VkDeviceSize stream_offset_ = 0;
    std::uint64_t epoch_ = 0;

    int next_id_ = 1;
    // retire(): destroyed during a frame, freed when the next begins.
    std::vector<VulkanMesh> retired_meshes_;
    std::vector<VulkanTexture> retired_textures_;
    std::map<MeshId, VulkanMesh> meshes_;
    std::map<GeometryId, VulkanGeometry> geometry_;
    std::map<TextureId, VulkanTexture> textures_;
};

}  // namespace

Result<std::unique_ptr<Device>> create_vulkan_headless(const VulkanOptions& options) {
    return VulkanDevice::create(options);
}

std::vector<std::string> vulkan_validation_messages(const Device& device) {
    if (const auto* vk = dynamic_cast<const VulkanDevice*>(&device)) return vk->messages();
    return {};
}

}  // namespace attitude::render

namespace attitude::render {
Result<std::unique_ptr<Device>> create_vulkan_window(GLFWwindow* window,
                                                     const VulkanOptions& options, bool vsync) {
    if (!window)
        return error("Vulkan: no window to draw into (open one with open_window(Backend::Vulkan))");
    return VulkanDevice::create(options, window, vsync);
}
}  // namespace attitude::render