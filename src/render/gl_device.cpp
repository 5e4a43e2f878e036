// The OpenGL 4.5 core backend. Headless: a context from EGL (the surfaceless
// or the device platform) or OSMesa, both opened with dlopen so that a machine
// without them gets a message instead of a loader error, and frames drawn into
// multisampled framebuffer objects, resolved (only where the frame's draws
// reached when told: set_drawn_area), and read back. In a window
// (GLFW): the same targets, the same pixels, and the resolved frame copied
// into the window and swapped.
//
// Map: GlDevice (resources, frames, the UI, end_frame's window copy,
// read_pixels); the factories at the bottom. The contexts it draws through are
// render/gl_context.hpp's, one kind a file: gl_context_egl.cpp,
// gl_context_osmesa.cpp, gl_context_glfw.cpp.
//
// Conventions (SPEC section 1): depth [0, 1] through glClipControl; front
// faces counter-clockwise; sRGB-encoded targets and textures, linear shading.
// GL's window origin is the lower-left corner, so clip y keeps its sign
// (flags.z = +1) and only the read-back reverses the rows.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>

#include "render/depth_rects.hpp"
#include "render/device.hpp"
#include "render/frame_checks.hpp"
#include "render/gl_api.hpp"
#include "render/gl_context.hpp"
#include "render/shaders.hpp"

namespace attitude::render {

namespace {

// OpenGL's framebuffer y points up, like NDC: clip y keeps its sign
// (shaders/pipeline.glsl, eye_to_clip).
constexpr float kClipYSign = 1.0f;

// ---- the device ----------------------------------------------------------------

// glGetError's codes by name, so that a message says what kind of mistake it was.
std::string gl_error_name(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM (1280)";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE (1281)";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION (1282)";
        case GL_STACK_OVERFLOW:
            return "GL_STACK_OVERFLOW (1283)";
        case GL_STACK_UNDERFLOW:
            return "GL_STACK_UNDERFLOW (1284)";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY (1285)";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION (1286)";
        case GL_CONTEXT_LOST:
            return "GL_CONTEXT_LOST (1287)";
        default:
            return std::to_string(e);
    }
}

// A 64-bit pixel coordinate clamped into an int (a Rect's x + width may not
// fit one).
int clamp_to_int(std::int64_t v) {
    return static_cast<int>(std::clamp<std::int64_t>(v, std::numeric_limits<int>::min(),
                                                     std::numeric_limits<int>::max()));
}

struct GlMesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    std::uint32_t vertex_count = 0;
    std::vector<MeshPart> parts;
};
struct GlGeometry {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
    Topology topology = Topology::Lines;
};

class GlDevice : public Device {
  public:
    static Result<std::unique_ptr<Device>> create(std::unique_ptr<Context> context) {
        auto d = std::unique_ptr<GlDevice>(new GlDevice(std::move(context)));
        if (const char* missing = gl::load(d->gl_, d->context_->proc()))
            return error("OpenGL: " + std::string(missing) + " is missing (OpenGL 4.5 is needed)");
        d->loaded_ = true;
        auto ok = d->init();
        if (!ok) return ok.error();
        return std::unique_ptr<Device>(std::move(d));
    }

    ~GlDevice() override {
        // Nothing was made without the entry points; with them, the objects
        // are this context's, so it must be the current one.
        if (!loaded_ || !context_->make_current()) return;
        for (auto& [id, m] : meshes_) {
            gl_.DeleteVertexArrays(1, &m.vao);
            gl_.DeleteBuffers(1, &m.vbo);
            gl_.DeleteBuffers(1, &m.ibo);
        }
        for (auto& [id, g] : geometry_) {
            gl_.DeleteVertexArrays(1, &g.vao);
            gl_.DeleteBuffers(1, &g.vbo);
        }
        for (auto& [id, t] : textures_)
            gl_.DeleteTextures(1, &t);
        release_targets();
        gl_.DeleteBuffers(1, &ubo_);
        gl_.DeleteVertexArrays(1, &ui_vao_);
        gl_.DeleteBuffers(1, &ui_buffer_);
        gl_.DeleteProgram(ui_program_);
        gl_.DeleteProgram(mesh_program_);
        gl_.DeleteProgram(overlay_program_);
        gl_.DeleteProgram(line_program_);
        gl_.DeleteProgram(capture_program_);
        gl_.DeleteProgram(resolve_program_);
        gl_.DeleteVertexArrays(1, &empty_vao_);
    }

    const DeviceInfo& info() const override { return info_; }

    Result<MeshId> create_mesh(const MeshUpload& mesh) override {
        context_->make_current();
        GlMesh m;
        m.vertex_count = static_cast<std::uint32_t>(mesh.vertices.size());
        m.parts = mesh.parts;
        gl_.GenVertexArrays(1, &m.vao);
        gl_.BindVertexArray(m.vao);
        gl_.GenBuffers(1, &m.vbo);
        gl_.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
        gl_.BufferData(GL_ARRAY_BUFFER,
                       static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
                       mesh.vertices.data(), GL_STATIC_DRAW);
        gl_.GenBuffers(1, &m.ibo);
        gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
        gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                       static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                       mesh.indices.data(), GL_STATIC_DRAW);
        const auto attrib = [&](GLuint loc, GLint n, std::size_t offset) {
            gl_.EnableVertexAttribArray(loc);
            gl_.VertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                                    reinterpret_cast<const void*>(offset));
        };
        attrib(0, 3, offsetof(MeshVertex, position));
        attrib(1, 3, offsetof(MeshVertex, normal));
        attrib(2, 4, offsetof(MeshVertex, color));
        attrib(3, 2, offsetof(MeshVertex, texcoord));
        gl_.BindVertexArray(0);
        const MeshId id = next_id_++;
        meshes_[id] = m;
        return id;
    }

    void destroy_mesh(MeshId id) override {
        const auto it = meshes_.find(id);
        if (it == meshes_.end() || !context_->make_current()) return;
        // GL orders the deletion after the draws already issued with them.
        gl_.DeleteVertexArrays(1, &it->second.vao);
        gl_.DeleteBuffers(1, &it->second.vbo);
        gl_.DeleteBuffers(1, &it->second.ibo);
        meshes_.erase(it);
    }

    Result<TextureId> create_texture(const TextureDesc& desc) override {
        context_->make_current();
        GLuint t = 0;
        gl_.GenTextures(1, &t);
        gl_.BindTexture(GL_TEXTURE_2D, t);
        gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, desc.width, desc.height, 0, GL_RGBA,
                       GL_UNSIGNED_BYTE, desc.srgb_rgba);
        // Mipmaps only where they are sampled (trilinear): a nearest texture
        // (the labels' atlas) is read texel for pixel, and llvmpipe's
        // glGenerateMipmap blits level after level through shaders it
        // compiles, a quarter of a single shot's time.
        if (!desc.nearest) gl_.GenerateMipmap(GL_TEXTURE_2D);
        const auto wrap = [](Wrap w) -> GLint {
            switch (w) {
                case Wrap::Repeat:
                    return GL_REPEAT;
                case Wrap::ClampToEdge:
                    return GL_CLAMP_TO_EDGE;
                case Wrap::MirroredRepeat:
                    return GL_MIRRORED_REPEAT;
            }
            return GL_REPEAT;
        };
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap(desc.wrap_s));
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap(desc.wrap_t));
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                          desc.nearest ? GL_NEAREST : GL_LINEAR_MIPMAP_LINEAR);
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER,
                          desc.nearest ? GL_NEAREST : GL_LINEAR);
        const TextureId id = next_id_++;
        textures_[id] = t;
        return id;
    }

    void destroy_texture(TextureId id) override {
        const auto it = textures_.find(id);
        if (it == textures_.end() || !context_->make_current()) return;
        gl_.DeleteTextures(1, &it->second);
        textures_.erase(it);
    }

    GeometryId create_geometry(Topology topology) override {
        context_->make_current();
        GlGeometry g;
        g.topology = topology;
        gl_.GenVertexArrays(1, &g.vao);
        gl_.BindVertexArray(g.vao);
        gl_.GenBuffers(1, &g.vbo);
        gl_.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
        gl_.EnableVertexAttribArray(0);
        gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                                reinterpret_cast<const void*>(offsetof(LineVertex, position)));
        gl_.EnableVertexAttribArray(1);
        gl_.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                                reinterpret_cast<const void*>(offsetof(LineVertex, color)));
        gl_.BindVertexArray(0);
        const GeometryId id = next_id_++;
        geometry_[id] = g;
        return id;
    }

    void update_geometry(GeometryId id, const std::vector<LineVertex>& vertices) override {
        context_->make_current();
        GlGeometry& g = geometry_.at(id);
        gl_.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
        gl_.BufferData(GL_ARRAY_BUFFER,
                       static_cast<GLsizeiptr>(vertices.size() * sizeof(LineVertex)),
                       vertices.data(), GL_DYNAMIC_DRAW);
        g.count = static_cast<GLsizei>(vertices.size());
    }

    void destroy_geometry(GeometryId id) override {
        const auto it = geometry_.find(id);
        if (it == geometry_.end() || !context_->make_current()) return;
        gl_.DeleteVertexArrays(1, &it->second.vao);
        gl_.DeleteBuffers(1, &it->second.vbo);
        geometry_.erase(it);
    }

    LiveObjects live_objects() const override {
        return {meshes_.size(), textures_.size(), geometry_.size()};
    }

    Result<bool> begin_frame(int width, int height, int samples, Color clear) override {
        if (!context_->make_current())
            return error("OpenGL: cannot make the " + context_->kind() +
                         " context current on this thread (one thread per device)");
        frame_ = Frame::None;  // the last frame's pixels are drawn over from here
        pending_ui_.clear();   // an abandoned frame's
        if (width <= 0 || height <= 0)
            return error("OpenGL: a frame needs a positive size, not " + std::to_string(width) +
                         "x" + std::to_string(height));
        // Larger than the driver's targets: refused here, with the limit, not
        // left to an incomplete framebuffer.
        GLint max_renderbuffer = 0, max_width = 0, max_height = 0;
        gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
        gl_.GetIntegerv(GL_MAX_FRAMEBUFFER_WIDTH, &max_width);
        gl_.GetIntegerv(GL_MAX_FRAMEBUFFER_HEIGHT, &max_height);
        if (width > std::min(max_renderbuffer, max_width) ||
            height > std::min(max_renderbuffer, max_height))
            return error("OpenGL: a frame of " + std::to_string(width) + "x" +
                         std::to_string(height) + " is larger than " + info_.renderer +
                         " allows (GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_renderbuffer) +
                         ", GL_MAX_FRAMEBUFFER_WIDTH " + std::to_string(max_width) +
                         ", GL_MAX_FRAMEBUFFER_HEIGHT " + std::to_string(max_height) + ")");
        // The colour is a multisample texture and the depth a renderbuffer:
        // both limits apply.
        GLint max_samples = 1, max_texture_samples = 1;
        gl_.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
        gl_.GetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &max_texture_samples);
        max_samples = std::min(max_samples, max_texture_samples);
        samples = std::max(1, std::min(samples, static_cast<int>(max_samples)));
        if (width != width_ || height != height_ || samples != samples_) {
            // The size is remembered only once its targets are complete: a
            // failed size is tried again next time, not taken as made.
            release_targets();
            // The frame is drawn into msaa_fbo_ and read from resolve_fbo_'s
            // single-sampled colour. With several samples the colour is a
            // multisample texture, for end_frame's resolve shader to read;
            // with one, msaa_fbo_ draws straight into the resolve colour.
            gl_.GenRenderbuffers(1, &resolve_color_);
            gl_.BindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
            gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_SRGB8_ALPHA8, width, height);
            if (samples > 1) {
                gl_.GenTextures(1, &msaa_color_);
                gl_.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, msaa_color_);
                gl_.TexStorage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples, GL_SRGB8_ALPHA8,
                                            width, height, GL_TRUE);
                gl_.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
            }
            gl_.GenRenderbuffers(1, &msaa_depth_);
            gl_.BindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
            // 0, not 1, asks for a single-sampled buffer: an implementation may
            // treat 1 as multisampled.
            gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0,
                                               GL_DEPTH_COMPONENT32F, width, height);
            gl_.GenFramebuffers(1, &msaa_fbo_);
            gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
            if (samples > 1)
                gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0,
                                         GL_TEXTURE_2D_MULTISAMPLE, msaa_color_, 0);
            else
                gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                            resolve_color_);
            gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                        msaa_depth_);
            if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
                release_targets();
                return error("OpenGL: the multisampled framebuffer is incomplete (" +
                             std::to_string(width) + "x" + std::to_string(height) + ", " +
                             std::to_string(samples) + " samples)");
            }
            gl_.GenFramebuffers(1, &resolve_fbo_);
            gl_.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
            gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                        resolve_color_);
            if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
                release_targets();
                return error("OpenGL: the resolve framebuffer is incomplete (" +
                             std::to_string(width) + "x" + std::to_string(height) + ")");
            }
            width_ = width;
            height_ = height;
            samples_ = samples;
        }
        gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
        gl_.Enable(GL_FRAMEBUFFER_SRGB);
        gl_.Disable(GL_SCISSOR_TEST);
        gl_.Viewport(0, 0, width, height);
        viewport_size_ = {float(width), float(height)};
        gl_.ClearColor(clear.r, clear.g, clear.b, clear.a);
        gl_.ClearDepth(1.0);
        gl_.DepthMask(GL_TRUE);
        gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        depth_written_.begin_frame(width, height);
        drawn_area_.reset();
        frame_ = Frame::Drawing;
        return true;
    }

    void set_viewport(Rect r) override {
        context_->make_current();
        // Rect is top-left based; GL's window origin is the lower-left
        // corner. In 64 bits: r.y + r.height may not fit an int.
        gl_.Enable(GL_SCISSOR_TEST);
        if (r.width <= 0 || r.height <= 0) {
            // Nothing drawn, as on Vulkan (glViewport refuses a negative size).
            gl_.Scissor(0, 0, 0, 0);
            depth_written_.set_viewport({});
            return;
        }
        // The size clamped to GL_MAX_VIEWPORT_DIMS before the flip (GL would
        // clamp it after, moving the top edge), so that the viewport's top
        // stays at r.y as on Vulkan; the scissor is the viewport clamped to
        // the frame.
        const int viewport_width = std::min(r.width, max_viewport_[0]),
                  viewport_height = std::min(r.height, max_viewport_[1]);
        gl_.Viewport(r.x, clamp_to_int(std::int64_t{height_} - r.y - viewport_height),
                     viewport_width, viewport_height);
        viewport_size_ = {float(viewport_width), float(viewport_height)};
        const std::int64_t x0 = std::max<std::int64_t>(r.x, 0),
                           x1 = std::min<std::int64_t>(std::int64_t{r.x} + r.width, width_);
        const std::int64_t top = std::max<std::int64_t>(r.y, 0),
                           bottom = std::min<std::int64_t>(std::int64_t{r.y} + r.height, height_);
        const std::int64_t y0 = height_ - bottom, y1 = height_ - top;  // GL's rows, from the bottom
        if (x1 <= x0 || y1 <= y0) {
            gl_.Scissor(0, 0, 0, 0);
            depth_written_.set_viewport({});
            return;
        }
        gl_.Scissor(static_cast<GLint>(x0), static_cast<GLint>(y0), static_cast<GLsizei>(x1 - x0),
                    static_cast<GLsizei>(y1 - y0));
        // Cleared only where this frame wrote depth already (depth_rects.hpp).
        if (depth_written_.set_viewport({static_cast<int>(x0), static_cast<int>(top),
                                         static_cast<int>(x1), static_cast<int>(bottom)})) {
            gl_.DepthMask(GL_TRUE);
            gl_.Clear(GL_DEPTH_BUFFER_BIT);
        }
    }

    void draw_mesh(MeshId id, const DrawUniforms& u, const DrawState& s, float opacity) override {
        context_->make_current();
        const GlMesh& m = meshes_.at(id);
        if (s.depth_test && s.depth_write) depth_written_.wrote_depth();
        gl_.UseProgram(mesh_program_);
        gl_.BindVertexArray(m.vao);
        for (const MeshPart& p : m.parts) {
            DrawUniforms pu = u;
            pu.base_color = {p.base_color.r, p.base_color.g, p.base_color.b, p.base_color.a};
            pu.flags[0] = p.vertex_colors ? 1.0f : 0.0f;
            pu.flags[1] = p.texture >= 0 ? 1.0f : 0.0f;
            pu.flags[2] = kClipYSign;
            pu.flags[3] = opacity;
            if (p.texture >= 0) {
                gl_.ActiveTexture(GL_TEXTURE1);
                gl_.BindTexture(GL_TEXTURE_2D, textures_.at(p.texture));
            }
            apply(part_state(s, p));
            upload(pu);
            gl_.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(p.index_count), GL_UNSIGNED_INT,
                             reinterpret_cast<const void*>(static_cast<std::size_t>(p.first_index) *
                                                           sizeof(std::uint32_t)));
        }
        gl_.BindVertexArray(0);
    }

    void draw_geometry(GeometryId id, const DrawUniforms& u, const DrawState& s) override {
        context_->make_current();
        const GlGeometry& g = geometry_.at(id);
        if (g.count == 0) return;
        if (s.depth_test && s.depth_write) depth_written_.wrote_depth();
        const bool lines = g.topology == Topology::Lines;
        // Lines through wide_line.geom, blended: their edges are a coverage ramp.
        gl_.UseProgram(lines ? line_program_ : overlay_program_);
        gl_.BindVertexArray(g.vao);
        DrawState state = s;
        state.blend = state.blend || lines;
        apply(state);
        DrawUniforms gu = u;
        gu.flags[2] = kClipYSign;
        gu.line[0] = viewport_size_[0], gu.line[1] = viewport_size_[1];
        upload(gu);
        gl_.DrawArrays(g.topology == Topology::Lines ? GL_LINES : GL_TRIANGLES, 0, g.count);
        gl_.BindVertexArray(0);
    }

    void draw_ui(const UiDrawList& ui) override {
        if (ui.commands.empty() || ui.vertices.empty() || ui.indices.empty()) return;
        // With several samples, kept until end_frame draws it over the
        // resolved frame: the interface and the labels gain nothing from
        // multisampling (their edges are coverage in their textures), and
        // blending them into every sample of the whole window was most of a
        // viewer frame on llvmpipe (tools/bench/README.md, viewer benchmark).
        if (samples_ > 1) {
            pending_ui_.push_back(ui);
            return;
        }
        draw_ui_now(ui);
    }

    void draw_ui_now(const UiDrawList& ui) {
        context_->make_current();
        // One buffer, the vertices then the indices (UiVertex is 20 bytes, so
        // the indices stay 4-byte aligned), refilled every call. Orphaning it
        // first lets the driver hand out fresh storage instead of waiting for
        // the last frame's draws.
        const std::size_t vertex_bytes = ui.vertices.size() * sizeof(UiVertex);
        const std::size_t index_bytes = ui.indices.size() * sizeof(std::uint32_t);
        if (vertex_bytes + index_bytes > ui_capacity_)
            ui_capacity_ = std::max(vertex_bytes + index_bytes, 2 * ui_capacity_);
        gl_.BindVertexArray(ui_vao_);
        gl_.BindBuffer(GL_ARRAY_BUFFER, ui_buffer_);
        gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ui_capacity_), nullptr,
                       GL_STREAM_DRAW);
        gl_.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(vertex_bytes),
                          ui.vertices.data());
        gl_.BufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(vertex_bytes),
                          static_cast<GLsizeiptr>(index_bytes), ui.indices.data());

        // Pixels to clip space (render/frame_checks.hpp); every other stage
        // is the identity.
        DrawUniforms du;
        du.object_to_world = du.world_to_eye =
            du.normal_to_world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        du.eye_to_clip = pixel_to_clip(width_, height_);
        du.flags = {0, 0, kClipYSign, 1};

        gl_.UseProgram(ui_program_);
        gl_.Viewport(0, 0, width_, height_);
        gl_.Enable(GL_SCISSOR_TEST);
        apply(DrawState{
            .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = true});
        bool uploaded = false;
        for (const UiCommand& c : ui.commands) {
            // A command that reaches past the lists is the caller's mistake;
            // skipping it keeps GL from reading outside the buffer. The
            // scissor is clamped to the frame (render/frame_checks.hpp), then
            // turned from the top-left origin to GL's bottom-left one.
            const PixelBox clip = clamped_to_frame(c.clip, width_, height_);
            if (clip.empty() || !ui_command_in_bounds(ui, c)) continue;
            const int x0 = clip.x0, y0 = clip.y0, x1 = clip.x1, y1 = clip.y1;
            gl_.Scissor(x0, height_ - y1, x1 - x0, y1 - y0);
            const auto texture = textures_.find(c.texture);
            const float textured = texture != textures_.end() ? 1.0f : 0.0f;
            if (!uploaded || du.flags[1] != textured) {
                du.flags[1] = textured;
                upload(du);
                uploaded = true;
            }
            if (texture != textures_.end()) {
                gl_.ActiveTexture(GL_TEXTURE1);
                gl_.BindTexture(GL_TEXTURE_2D, texture->second);
            }
            gl_.DrawElementsBaseVertex(
                GL_TRIANGLES, static_cast<GLsizei>(c.index_count), GL_UNSIGNED_INT,
                reinterpret_cast<const void*>(vertex_bytes +
                                              std::size_t{c.first_index} * sizeof(std::uint32_t)),
                static_cast<GLint>(c.vertex_offset));
        }
        // The whole frame again, as Vulkan leaves it: a draw after the UI is
        // not clipped to its last command.
        gl_.Scissor(0, 0, width_, height_);
        depth_written_.set_scissor({0, 0, width_, height_});
        gl_.BindVertexArray(0);
    }

    void set_drawn_area(const std::vector<Rect>& rects) override { drawn_area_ = rects; }

    Result<bool> end_frame() override {
        if (!context_->make_current())
            return error("OpenGL: cannot make the " + context_->kind() +
                         " context current on this thread (one thread per device)");
        if (frame_ != Frame::Drawing) return error("OpenGL: end_frame without a begun frame");
        frame_ = Frame::None;
        // Off for the resolve and for a window's copy (a blit is scissored).
        gl_.Disable(GL_SCISSOR_TEST);
        if (samples_ > 1) {
            resolve();
            // The interface over the resolved frame (draw_ui).
            gl_.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
            for (const UiDrawList& ui : pending_ui_)
                draw_ui_now(ui);
            pending_ui_.clear();
            gl_.Disable(GL_SCISSOR_TEST);
        }
        if (context_->has_window()) show_in_window();
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR)
            return error("OpenGL error " + gl_error_name(e) + " while drawing the frame");
        frame_ = Frame::Ended;
        return true;
    }

    // resolve_fbo_ keeps the ended frame (a window's copy reads it, never
    // writes it) until begin_frame draws the next.
    Result<Image> read_pixels() override {
        if (frame_ == Frame::Drawing)
            return error("OpenGL: read_pixels during a frame (end it first)");
        if (frame_ != Frame::Ended) return error("OpenGL: read_pixels before a frame has ended");
        if (!context_->make_current())
            return error("OpenGL: cannot make the " + context_->kind() +
                         " context current on this thread (one thread per device)");
        Image image =
            context_->has_window() ? read_resolved_without_framebuffers() : read_resolved();
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR)
            return error("OpenGL error " + gl_error_name(e) + " while reading the frame");
        return image;
    }

    Result<std::vector<std::array<float, 4>>> capture_clip_positions(
        MeshId id, const DrawUniforms& u) override {
        context_->make_current();
        const GlMesh& m = meshes_.at(id);
        // A surfaceless context has no default framebuffer, and a draw needs
        // a complete one even with rasterisation discarded.
        if (!msaa_fbo_) {
            auto made = begin_frame(16, 16, 1, {});
            if (!made) return made.error();
            frame_ = Frame::None;  // targets for the draw, not a frame of the caller's
        }
        if (!capture_program_) {
            auto capture = program("aircraft.vert", "aircraft.frag", true);
            if (!capture) return capture.error();
            capture_program_ = *capture;
        }
        gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
        GLuint out = 0;
        gl_.GenBuffers(1, &out);
        gl_.BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, out);
        gl_.BufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * 16),
                       nullptr, GL_STATIC_READ);
        gl_.BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, out);
        gl_.UseProgram(capture_program_);
        gl_.BindVertexArray(m.vao);
        DrawUniforms cu = u;
        cu.flags[2] = kClipYSign;
        upload(cu);
        gl_.Enable(GL_RASTERIZER_DISCARD);
        gl_.BeginTransformFeedback(GL_POINTS);
        gl_.DrawArrays(GL_POINTS, 0, static_cast<GLsizei>(m.vertex_count));
        gl_.EndTransformFeedback();
        gl_.Disable(GL_RASTERIZER_DISCARD);
        std::vector<std::array<float, 4>> clip(m.vertex_count);
        gl_.GetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                             static_cast<GLsizeiptr>(m.vertex_count * 16), clip.data());
        gl_.DeleteBuffers(1, &out);
        gl_.BindVertexArray(0);
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR)
            return error("OpenGL error " + gl_error_name(e) + " in transform feedback");
        return clip;
    }

  private:
    explicit GlDevice(std::unique_ptr<Context> c) : context_(std::move(c)) {}

    Result<bool> init() {
        const auto str = [&](GLenum e) {
            const auto* s = reinterpret_cast<const char*>(gl_.GetString(e));
            return std::string(s ? s : "?");
        };
        info_ = {"OpenGL", str(GL_RENDERER), str(GL_VERSION), context_->kind()};
        GLint major = 0, minor = 0;
        gl_.GetIntegerv(GL_MAJOR_VERSION, &major);
        gl_.GetIntegerv(GL_MINOR_VERSION, &minor);
        if (major * 10 + minor < 45)
            return error("OpenGL 4.5 is needed, the driver offers " + info_.version);
        gl_.GetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport_);

        auto mesh = program("aircraft.vert", "aircraft.frag", false);
        if (!mesh) return mesh.error();
        mesh_program_ = *mesh;
        auto line = program("overlay.vert", "wide_line.frag", false, "wide_line.geom");
        if (!line) return line.error();
        line_program_ = *line;
        auto overlay = program("overlay.vert", "overlay.frag", false);
        if (!overlay) return overlay.error();
        overlay_program_ = *overlay;
        // The transform-feedback program (capture_clip_positions) is linked
        // on first use: only the tests and the pipeline check ask for it.
        auto ui = program("ui.vert", "ui.frag", false);
        if (!ui) return ui.error();
        ui_program_ = *ui;
        auto resolving = program("resolve.vert", "resolve.frag", false);
        if (!resolving) return resolving.error();
        resolve_program_ = *resolving;
        gl_.GenVertexArrays(1, &empty_vao_);

        // The panels' vertex array: UiVertex from the one streamed buffer,
        // which is also the index buffer (draw_ui).
        gl_.GenVertexArrays(1, &ui_vao_);
        gl_.BindVertexArray(ui_vao_);
        gl_.GenBuffers(1, &ui_buffer_);
        gl_.BindBuffer(GL_ARRAY_BUFFER, ui_buffer_);
        gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ui_buffer_);
        gl_.EnableVertexAttribArray(0);
        gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(UiVertex),
                                reinterpret_cast<const void*>(offsetof(UiVertex, x)));
        gl_.EnableVertexAttribArray(1);
        gl_.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(UiVertex),
                                reinterpret_cast<const void*>(offsetof(UiVertex, u)));
        gl_.EnableVertexAttribArray(2);
        // r in the low byte: in memory r, g, b, a on a little-endian machine.
        gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(UiVertex),
                                reinterpret_cast<const void*>(offsetof(UiVertex, rgba)));
        gl_.BindVertexArray(0);

        gl_.GenBuffers(1, &ubo_);
        gl_.BindBuffer(GL_UNIFORM_BUFFER, ubo_);
        gl_.BufferData(GL_UNIFORM_BUFFER, sizeof(DrawUniforms), nullptr, GL_DYNAMIC_DRAW);
        gl_.BindBufferBase(GL_UNIFORM_BUFFER, 0, ubo_);
        // Depth in [0, 1] as on Vulkan (SPEC section 1).
        gl_.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
        gl_.FrontFace(GL_CCW);
        gl_.CullFace(GL_BACK);
        gl_.DepthFunc(GL_LESS);
        gl_.Enable(GL_MULTISAMPLE);
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR)
            return error("OpenGL error " + gl_error_name(e) + " during set-up");
        return true;
    }

    Result<GLuint> program(const char* vs_name, const char* fs_name, bool capture,
                           const char* gs_name = nullptr) {
        const auto compile = [&](GLenum stage, const char* name) -> Result<GLuint> {
            const auto source = find_shader(name);
            if (!source) return error(std::string("shader ") + name + " is not built in");
            const GLuint s = gl_.CreateShader(stage);
            gl_.ShaderSource(s, 1, &source->glsl, nullptr);
            gl_.CompileShader(s);
            GLint ok = 0;
            gl_.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
            if (!ok) {
                char log[4096] = {};
                gl_.GetShaderInfoLog(s, sizeof log, nullptr, log);
                gl_.DeleteShader(s);
                return error(std::string("OpenGL: ") + name + " does not compile: " + log);
            }
            return s;
        };
        auto vs = compile(GL_VERTEX_SHADER, vs_name);
        if (!vs) return vs.error();
        auto fs = compile(GL_FRAGMENT_SHADER, fs_name);
        if (!fs) {
            gl_.DeleteShader(*vs);
            return fs.error();
        }
        GLuint gs = 0;
        if (gs_name) {
            auto compiled = compile(GL_GEOMETRY_SHADER, gs_name);
            if (!compiled) {
                gl_.DeleteShader(*vs);
                gl_.DeleteShader(*fs);
                return compiled.error();
            }
            gs = *compiled;
        }
        const GLuint p = gl_.CreateProgram();
        gl_.AttachShader(p, *vs);
        gl_.AttachShader(p, *fs);
        if (gs) gl_.AttachShader(p, gs);
        if (capture) {
            const char* varyings[] = {"gl_Position"};
            gl_.TransformFeedbackVaryings(p, 1, varyings, GL_INTERLEAVED_ATTRIBS);
        }
        gl_.LinkProgram(p);
        gl_.DeleteShader(*vs);
        gl_.DeleteShader(*fs);
        if (gs) gl_.DeleteShader(gs);
        GLint ok = 0;
        gl_.GetProgramiv(p, GL_LINK_STATUS, &ok);
        if (!ok) {
            char log[4096] = {};
            gl_.GetProgramInfoLog(p, sizeof log, nullptr, log);
            gl_.DeleteProgram(p);
            return error(std::string("OpenGL: ") + vs_name + " + " + fs_name +
                         " do not link: " + log);
        }
        return p;
    }

    void apply(const DrawState& s) {
        if (s.depth_test)
            gl_.Enable(GL_DEPTH_TEST);
        else
            gl_.Disable(GL_DEPTH_TEST);
        gl_.DepthMask(s.depth_write ? GL_TRUE : GL_FALSE);
        if (s.cull_back_faces)
            gl_.Enable(GL_CULL_FACE);
        else
            gl_.Disable(GL_CULL_FACE);
        if (s.blend) {
            gl_.Enable(GL_BLEND);
            gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE,
                                  GL_ONE_MINUS_SRC_ALPHA);
        } else {
            gl_.Disable(GL_BLEND);
        }
    }

    // The samples' mean into the resolve colour, drawn by resolve.vert/.frag:
    // one triangle over the frame, no depth, no blending. With a drawn area
    // (set_drawn_area), the clear colour everywhere (begin_frame's
    // glClearColor, through the same sRGB encoding as the samples' clear)
    // and the triangle scissored to each rectangle.
    void resolve() {
        gl_.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
        gl_.Viewport(0, 0, width_, height_);
        apply(DrawState{
            .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = false});
        gl_.UseProgram(resolve_program_);
        gl_.ActiveTexture(GL_TEXTURE2);
        gl_.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, msaa_color_);
        gl_.BindVertexArray(empty_vao_);
        if (!drawn_area_) {
            gl_.DrawArrays(GL_TRIANGLES, 0, 3);
        } else {
            gl_.Clear(GL_COLOR_BUFFER_BIT);
            gl_.Enable(GL_SCISSOR_TEST);
            for (const Rect& r : *drawn_area_) {
                const PixelBox box = clamped_to_frame(r, width_, height_);
                if (box.empty()) continue;
                gl_.Scissor(box.x0, height_ - box.y1, box.x1 - box.x0, box.y1 - box.y0);
                gl_.DrawArrays(GL_TRIANGLES, 0, 3);
            }
            gl_.Disable(GL_SCISSOR_TEST);
        }
        gl_.BindVertexArray(0);
        gl_.BindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
    }

    // The resolved frame, top row first.
    Image read_resolved() {
        gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
        gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
        gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
        Image image{width_, height_,
                    std::vector<std::uint8_t>(static_cast<std::size_t>(width_) *
                                              static_cast<std::size_t>(height_) * 4)};
        gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
        flip_rows(image);
        return image;
    }

    // The same pixels read without touching a framebuffer, for a window
    // frame read after its swap: the renderbuffer copied into a texture
    // and the texture read. glReadPixels would have the driver look at the
    // window's buffers, and Mesa's software rasteriser under X, which hears
    // of a resize only at a swap, would keep the size it saw then: after a
    // read followed by a resize, the next frame would be shown cropped to
    // the old size. Copies and texture reads leave the window alone.
    Image read_resolved_without_framebuffers() {
        GLuint texture = 0;
        gl_.GenTextures(1, &texture);
        gl_.BindTexture(GL_TEXTURE_2D, texture);
        gl_.TexStorage2D(GL_TEXTURE_2D, 1, GL_SRGB8_ALPHA8, width_, height_);
        gl_.BindTexture(GL_TEXTURE_2D, 0);
        gl_.CopyImageSubData(resolve_color_, GL_RENDERBUFFER, 0, 0, 0, 0, texture, GL_TEXTURE_2D, 0,
                             0, 0, 0, width_, height_, 1);
        gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
        Image image{width_, height_,
                    std::vector<std::uint8_t>(static_cast<std::size_t>(width_) *
                                              static_cast<std::size_t>(height_) * 4)};
        gl_.GetTextureImage(texture, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                            static_cast<GLsizei>(image.rgba.size()), image.rgba.data());
        gl_.DeleteTextures(1, &texture);
        flip_rows(image);
        return image;
    }

    // GL's row 0 is the bottom; images are top row first: swap rows in place.
    static void flip_rows(Image& image) {
        const std::size_t stride = static_cast<std::size_t>(image.width) * 4;
        std::vector<std::uint8_t> row(stride);
        for (int y = 0; y < image.height / 2; ++y) {
            std::uint8_t* top = &image.rgba[static_cast<std::size_t>(y) * stride];
            std::uint8_t* bottom =
                &image.rgba[static_cast<std::size_t>(image.height - 1 - y) * stride];
            std::memcpy(row.data(), top, stride);
            std::memcpy(top, bottom, stride);
            std::memcpy(bottom, row.data(), stride);
        }
    }

    // Copies the resolved frame into the window's default framebuffer and
    // swaps. The frame's bytes are already sRGB-encoded and the window shows
    // bytes as they are, so the copy converts nothing (GL_FRAMEBUFFER_SRGB
    // off: no decode on read, no encode on write); a window of another size
    // gets the frame scaled. That relies on GL 4.4+'s rule that a blit with
    // GL_FRAMEBUFFER_SRGB off converts nothing; Mesa follows it, but some
    // older drivers decode an sRGB source regardless (the frame then shows
    // too dark). Not done yet: reading the resolved frame through an RGBA8
    // texture view (glTextureView) would be immune to that.
    void show_in_window() {
        // Minimised: nothing to show (GLFW on X11 keeps reporting the old
        // size then), and a swap could wait for a display that never comes.
        if (context_->window_hidden()) return;
        int window_width = 0, window_height = 0;
        context_->window_framebuffer_size(window_width, window_height);
        if (window_width > 0 && window_height > 0) {  // 0 x 0 while minimised
            gl_.Disable(GL_FRAMEBUFFER_SRGB);
            gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
            gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
            const bool same_size = window_width == width_ && window_height == height_;
            gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, window_width, window_height,
                                GL_COLOR_BUFFER_BIT, same_size ? GL_NEAREST : GL_LINEAR);
            gl_.Enable(GL_FRAMEBUFFER_SRGB);
        }
        context_->present();
    }

    void upload(const DrawUniforms& u) {
        gl_.BindBuffer(GL_UNIFORM_BUFFER, ubo_);
        gl_.BufferData(GL_UNIFORM_BUFFER, sizeof u, &u, GL_DYNAMIC_DRAW);
        gl_.BindBufferBase(GL_UNIFORM_BUFFER, 0, ubo_);
    }

    void release_targets() {
        if (msaa_fbo_) gl_.DeleteFramebuffers(1, &msaa_fbo_);
        if (resolve_fbo_) gl_.DeleteFramebuffers(1, &resolve_fbo_);
        if (msaa_color_) gl_.DeleteTextures(1, &msaa_color_);
        if (msaa_depth_) gl_.DeleteRenderbuffers(1, &msaa_depth_);
        if (resolve_color_) gl_.DeleteRenderbuffers(1, &resolve_color_);
        msaa_fbo_ = resolve_fbo_ = msaa_color_ = msaa_depth_ = resolve_color_ = 0;
        width_ = height_ = samples_ = 0;
    }

    std::unique_ptr<Context> context_;
    gl::Api gl_;
    bool loaded_ = false;  // every entry point in gl_ is there
    DeviceInfo info_;
    GLuint line_program_ = 0;
    std::vector<UiDrawList>
        pending_ui_;  // a multisampled frame's interface, drawn after the resolve
    std::optional<std::vector<Rect>>
        drawn_area_;  // set_drawn_area's, this frame; none: the whole frame
    std::array<float, 2> viewport_size_{1, 1};  // the current viewport's, pixels (wide lines)
    GLuint mesh_program_ = 0, overlay_program_ = 0, capture_program_ = 0, ui_program_ = 0,
           resolve_program_ = 0, ubo_ = 0;
    GLuint empty_vao_ =
        0;  // the resolve triangle's: a core context draws only with a vertex array bound
    GLuint ui_vao_ = 0, ui_buffer_ = 0;
    std::size_t ui_capacity_ = 0;  // bytes of ui_buffer_'s storage
    // Where the frame is: read_pixels reads an ended one only.
    enum class Frame { None, Drawing, Ended } frame_ = Frame::None;
    // msaa_color_ is a multisample texture, made only when samples_ > 1.
    GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0, resolve_fbo_ = 0, resolve_color_ = 0;
    int width_ = 0, height_ = 0, samples_ = 0;
    DepthWrittenRects depth_written_;             // where set_viewport must clear depth
    GLint max_viewport_[2] = {1 << 14, 1 << 14};  // GL_MAX_VIEWPORT_DIMS
    int next_id_ = 1;
    std::map<MeshId, GlMesh> meshes_;
    std::map<GeometryId, GlGeometry> geometry_;
    std::map<TextureId, GLuint> textures_;
};

}  // namespace

Result<std::unique_ptr<Device>> create_gl_headless(GlContextKind kind) {
    // Auto: OSMesa, then EGL surfaceless, then the EGL device platform; the
    // error lists what each attempt said. OSMesa first: it is always Mesa's
    // llvmpipe, the renderer the goldens are made with, even on a machine
    // with a GPU, and it starts about 18 ms sooner than EGL (a bare context:
    // 122 against 140 ms a process here; libEGL_mesa brings 26 libraries, and
    // glvnd its dispatch). Mesa 25.1 removed OSMesa: there Auto is EGL.
    // A context whose device cannot be made (an old GL, a missing entry
    // point) is an attempt that failed too: the next kind is tried.
    std::string tried;
    const auto attempt = [&](GlContextKind k, Result<std::unique_ptr<Context>> (
                                                  *make)()) -> std::unique_ptr<Device> {
        if (kind != GlContextKind::Auto && kind != k) return nullptr;
        auto c = make();
        if (!c) {
            tried += (tried.empty() ? "" : "; ") + c.error().message;
            return nullptr;
        }
        const std::string context_kind = (*c)->kind();
        auto d = GlDevice::create(std::move(c).value());
        if (d) return std::move(d).value();
        tried += (tried.empty() ? "" : "; ") + context_kind + ": " + d.error().message;
        return nullptr;
    };
    if (auto d = attempt(GlContextKind::OsMesa, &make_osmesa_context)) return d;
    if (auto d = attempt(GlContextKind::Egl, &make_egl_surfaceless_context)) return d;
    if (auto d = attempt(GlContextKind::EglDevice, &make_egl_device_context)) return d;
    if (kind != GlContextKind::Auto)
        return error(tried + " (try --gl-context auto, or --backend vulkan)");
    return error("no headless OpenGL: " + tried +
                 ". Install Mesa (tools/setup.sh does), or try --backend vulkan");
}

Result<std::unique_ptr<Device>> create_gl_window(GLFWwindow* window, bool vsync) {
    auto c = make_glfw_context(window, vsync);
    if (!c) return c.error();
    return GlDevice::create(std::move(c).value());
}

}  // namespace attitude::render
