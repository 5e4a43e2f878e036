// The OpenGL 4.5 core backend, headless: a context from EGL (surfaceless) or
// OSMesa, both opened with dlopen so that a machine without them gets a
// message instead of a loader error, and frames drawn into multisampled
// framebuffer objects, resolved, and read back.
//
// Conventions (SPEC section 1): depth [0, 1] through glClipControl; front
// faces counter-clockwise; sRGB-encoded targets and textures, linear shading.
// GL's window origin is the lower-left corner, so clip y keeps its sign
// (flags.z = +1) and only the read-back reverses the rows.
#include <dlfcn.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include <cstring>
#include <map>

#include "render/device.hpp"
#include "render/gl_api.hpp"
#include "render/shaders.hpp"

namespace attitude::render {

namespace {

// OpenGL's framebuffer y points up, like NDC: clip y keeps its sign
// (shaders/pipeline.glsl, eye_to_clip).
constexpr float kClipYSign = 1.0f;

// ---- contexts ------------------------------------------------------------------

class Context {
public:
    virtual ~Context() = default;
    virtual gl::GetProcAddress proc() const = 0;
    virtual std::string kind() const = 0;
};

// EGL's entry points, from libEGL.so.1 at run time.
struct EglLib {
    void* handle = nullptr;
    PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
    PFNEGLINITIALIZEPROC Initialize = nullptr;
    PFNEGLTERMINATEPROC Terminate = nullptr;
    PFNEGLBINDAPIPROC BindAPI = nullptr;
    PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
    PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
    PFNEGLGETERRORPROC GetError = nullptr;
    PFNEGLQUERYSTRINGPROC QueryString = nullptr;
};
EglLib* egl_lib() {
    static EglLib lib;
    return &lib;
}
void* egl_proc(const char* name) { return reinterpret_cast<void*>(egl_lib()->GetProcAddress(name)); }

class EglContext : public Context {
public:
    static Result<std::unique_ptr<Context>> create() {
        EglLib& e = *egl_lib();
        if (!e.handle) {
            e.handle = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
            if (!e.handle) return error("EGL is not available (libEGL.so.1 not found; install libegl1 and libegl-mesa0)");
            e.GetProcAddress = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(e.handle, "eglGetProcAddress"));
        }
        if (!e.GetProcAddress) return error("EGL: eglGetProcAddress is missing");
        const auto load = [&](auto& f, const char* name) { f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(e.GetProcAddress(name)); return f != nullptr; };
        if (!load(e.Initialize, "eglInitialize") || !load(e.Terminate, "eglTerminate") || !load(e.BindAPI, "eglBindAPI") ||
            !load(e.CreateContext, "eglCreateContext") || !load(e.DestroyContext, "eglDestroyContext") ||
            !load(e.MakeCurrent, "eglMakeCurrent") || !load(e.GetError, "eglGetError") || !load(e.QueryString, "eglQueryString"))
            return error("EGL: the library lacks EGL 1.5 entry points");
        auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(e.GetProcAddress("eglGetPlatformDisplayEXT"));
        if (!get_platform_display) return error("EGL: EGL_EXT_platform_base is not supported");
        EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display == EGL_NO_DISPLAY || !e.Initialize(display, &major, &minor))
            return error("EGL: no surfaceless display (needs Mesa's EGL_MESA_platform_surfaceless; install libegl-mesa0)");
        if (!e.BindAPI(EGL_OPENGL_API)) return error("EGL: desktop OpenGL is not supported by this EGL");
        const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        EGLContext context = e.CreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
        if (context == EGL_NO_CONTEXT) {
            e.Terminate(display);
            return error("EGL: cannot create an OpenGL 4.5 core context (install libgl1-mesa-dri for llvmpipe)");
        }
        if (!e.MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            e.DestroyContext(display, context);
            e.Terminate(display);
            return error("EGL: cannot make the context current without a surface");
        }
        return std::unique_ptr<Context>(new EglContext(display, context));
    }
    ~EglContext() override {
        EglLib& e = *egl_lib();
        e.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        e.DestroyContext(display_, context_);
        e.Terminate(display_);
    }
    gl::GetProcAddress proc() const override { return &egl_proc; }
    std::string kind() const override { return "EGL surfaceless"; }

private:
    EglContext(EGLDisplay d, EGLContext c) : display_(d), context_(c) {}
    EGLDisplay display_;
    EGLContext context_;
};

struct OsMesaLib {
    void* handle = nullptr;
    decltype(&OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
    decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
    decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
    decltype(&OSMesaGetProcAddress) GetProcAddress = nullptr;
};
OsMesaLib* osmesa_lib() {
    static OsMesaLib lib;
    return &lib;
}
void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(osmesa_lib()->GetProcAddress(name)); }

class OsMesaContext : public Context {
public:
    static Result<std::unique_ptr<Context>> create() {
        OsMesaLib& o = *osmesa_lib();
        if (!o.handle) {
            o.handle = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
            if (!o.handle) return error("OSMesa is not available (libOSMesa.so.8 not found; install libosmesa6, or use EGL)");
            o.CreateContextAttribs = reinterpret_cast<decltype(o.CreateContextAttribs)>(dlsym(o.handle, "OSMesaCreateContextAttribs"));
            o.MakeCurrent = reinterpret_cast<decltype(o.MakeCurrent)>(dlsym(o.handle, "OSMesaMakeCurrent"));
            o.DestroyContext = reinterpret_cast<decltype(o.DestroyContext)>(dlsym(o.handle, "OSMesaDestroyContext"));
            o.GetProcAddress = reinterpret_cast<decltype(o.GetProcAddress)>(dlsym(o.handle, "OSMesaGetProcAddress"));
        }
        if (!o.CreateContextAttribs || !o.MakeCurrent || !o.DestroyContext || !o.GetProcAddress)
            return error("OSMesa: the library lacks OSMesaCreateContextAttribs (needs Mesa 12 or later)");
        const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
        OSMesaContext context = o.CreateContextAttribs(attributes, nullptr);
        if (!context) return error("OSMesa: cannot create an OpenGL 4.5 core context");
        auto self = std::unique_ptr<OsMesaContext>(new OsMesaContext(context));
        // OSMesa needs a buffer to be current; frames go to framebuffer objects.
        if (!o.MakeCurrent(context, self->backing_, GL_UNSIGNED_BYTE, 1, 1))
            return error("OSMesa: cannot make the context current");
        return std::unique_ptr<Context>(std::move(self));
    }
    ~OsMesaContext() override { osmesa_lib()->DestroyContext(context_); }
    gl::GetProcAddress proc() const override { return &osmesa_proc; }
    std::string kind() const override { return "OSMesa"; }

private:
    explicit OsMesaContext(OSMesaContext c) : context_(c) {}
    OSMesaContext context_;
    unsigned char backing_[4] = {};
};

// ---- the device ----------------------------------------------------------------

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
        auto ok = d->init();
        if (!ok) return ok.error();
        return std::unique_ptr<Device>(std::move(d));
    }

    ~GlDevice() override {
        for (auto& [id, m] : meshes_) {
            gl_.DeleteVertexArrays(1, &m.vao);
            gl_.DeleteBuffers(1, &m.vbo);
            gl_.DeleteBuffers(1, &m.ibo);
        }
        for (auto& [id, g] : geometry_) {
            gl_.DeleteVertexArrays(1, &g.vao);
            gl_.DeleteBuffers(1, &g.vbo);
        }
        for (auto& [id, t] : textures_) gl_.DeleteTextures(1, &t);
        release_targets();
        gl_.DeleteBuffers(1, &ubo_);
        gl_.DeleteProgram(mesh_program_);
        gl_.DeleteProgram(overlay_program_);
        gl_.DeleteProgram(capture_program_);
    }

    const DeviceInfo& info() const override { return info_; }

    Result<MeshId> create_mesh(const MeshUpload& mesh) override {
        GlMesh m;
        m.vertex_count = static_cast<std::uint32_t>(mesh.vertices.size());
        m.parts = mesh.parts;
        gl_.GenVertexArrays(1, &m.vao);
        gl_.BindVertexArray(m.vao);
        gl_.GenBuffers(1, &m.vbo);
        gl_.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
        gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)), mesh.vertices.data(), GL_STATIC_DRAW);
        gl_.GenBuffers(1, &m.ibo);
        gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
        gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)), mesh.indices.data(), GL_STATIC_DRAW);
        const auto attrib = [&](GLuint loc, GLint n, std::size_t offset) {
            gl_.EnableVertexAttribArray(loc);
            gl_.VertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), reinterpret_cast<const void*>(offset));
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

    Result<TextureId> create_texture(int width, int height, const std::uint8_t* rgba, bool repeat, bool nearest) override {
        GLuint t = 0;
        gl_.GenTextures(1, &t);
        gl_.BindTexture(GL_TEXTURE_2D, t);
        gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
        gl_.GenerateMipmap(GL_TEXTURE_2D);
        const GLint wrap = repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, nearest ? GL_NEAREST : GL_LINEAR_MIPMAP_LINEAR);
        gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, nearest ? GL_NEAREST : GL_LINEAR);
        const TextureId id = next_id_++;
        textures_[id] = t;
        return id;
    }

    GeometryId create_geometry(Topology topology) override {
        GlGeometry g;
        g.topology = topology;
        gl_.GenVertexArrays(1, &g.vao);
        gl_.BindVertexArray(g.vao);
        gl_.GenBuffers(1, &g.vbo);
        gl_.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
        gl_.EnableVertexAttribArray(0);
        gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<const void*>(offsetof(LineVertex, position)));
        gl_.EnableVertexAttribArray(1);
        gl_.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<const void*>(offsetof(LineVertex, color)));
        gl_.BindVertexArray(0);
        const GeometryId id = next_id_++;
        geometry_[id] = g;
        return id;
    }

    void update_geometry(GeometryId id, const std::vector<LineVertex>& vertices) override {
        GlGeometry& g = geometry_.at(id);
        gl_.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
        gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(LineVertex)), vertices.data(), GL_DYNAMIC_DRAW);
        g.count = static_cast<GLsizei>(vertices.size());
    }

    Result<bool> begin_frame(int width, int height, int samples, Color clear) override {
        GLint max_samples = 1;
        gl_.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
        samples = std::max(1, std::min(samples, static_cast<int>(max_samples)));
        if (width != width_ || height != height_ || samples != samples_) {
            release_targets();
            width_ = width;
            height_ = height;
            samples_ = samples;
            gl_.GenRenderbuffers(1, &msaa_color_);
            gl_.BindRenderbuffer(GL_RENDERBUFFER, msaa_color_);
            // 0, not 1, asks for a single-sampled buffer: an implementation may
            // treat 1 as multisampled.
            const GLsizei storage_samples = samples > 1 ? samples : 0;
            gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, storage_samples, GL_SRGB8_ALPHA8, width, height);
            gl_.GenRenderbuffers(1, &msaa_depth_);
            gl_.BindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
            gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, storage_samples, GL_DEPTH_COMPONENT32F, width, height);
            gl_.GenFramebuffers(1, &msaa_fbo_);
            gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
            gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color_);
            gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
            if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
                return error("OpenGL: the multisampled framebuffer is incomplete (" + std::to_string(width) + "x" +
                             std::to_string(height) + ", " + std::to_string(samples) + " samples)");
            gl_.GenRenderbuffers(1, &resolve_color_);
            gl_.BindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
            gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_SRGB8_ALPHA8, width, height);
            gl_.GenFramebuffers(1, &resolve_fbo_);
            gl_.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
            gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_);
            if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
                return error("OpenGL: the resolve framebuffer is incomplete");
        }
        gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
        gl_.Enable(GL_FRAMEBUFFER_SRGB);
        gl_.Disable(GL_SCISSOR_TEST);
        gl_.Viewport(0, 0, width, height);
        gl_.ClearColor(clear.r, clear.g, clear.b, clear.a);
        gl_.ClearDepth(1.0);
        gl_.DepthMask(GL_TRUE);
        gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        return true;
    }

    void set_viewport(Rect r) override {
        // Rect is top-left based; GL's window origin is the lower-left corner.
        const int y = height_ - r.y - r.height;
        gl_.Viewport(r.x, y, r.width, r.height);
        gl_.Enable(GL_SCISSOR_TEST);
        gl_.Scissor(r.x, y, r.width, r.height);
        gl_.DepthMask(GL_TRUE);
        gl_.Clear(GL_DEPTH_BUFFER_BIT);
    }

    void draw_mesh(MeshId id, const DrawUniforms& u, const DrawState& s, float opacity) override {
        const GlMesh& m = meshes_.at(id);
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
            DrawState ps = s;
            if (p.double_sided) ps.cull_back_faces = false;
            apply(ps);
            upload(pu);
            gl_.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(p.index_count), GL_UNSIGNED_INT,
                             reinterpret_cast<const void*>(static_cast<std::size_t>(p.first_index) * sizeof(std::uint32_t)));
        }
        gl_.BindVertexArray(0);
    }

    void draw_geometry(GeometryId id, const DrawUniforms& u, const DrawState& s) override {
        const GlGeometry& g = geometry_.at(id);
        if (g.count == 0) return;
        gl_.UseProgram(overlay_program_);
        gl_.BindVertexArray(g.vao);
        apply(s);
        DrawUniforms gu = u;
        gu.flags[2] = kClipYSign;
        upload(gu);
        gl_.DrawArrays(g.topology == Topology::Lines ? GL_LINES : GL_TRIANGLES, 0, g.count);
        gl_.BindVertexArray(0);
    }

    void draw_ui(const UiDrawList&) override {}  // not drawn yet: the window work implements it

    Result<Image> end_frame() override {
        gl_.Disable(GL_SCISSOR_TEST);
        gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
        gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
        gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
        gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
        gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
        Image image{width_, height_, std::vector<std::uint8_t>(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4)};
        gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
        // GL's row 0 is the bottom; images are top row first: swap rows in place.
        const std::size_t stride = static_cast<std::size_t>(width_) * 4;
        std::vector<std::uint8_t> row(stride);
        for (int y = 0; y < height_ / 2; ++y) {
            std::uint8_t* top = &image.rgba[static_cast<std::size_t>(y) * stride];
            std::uint8_t* bottom = &image.rgba[static_cast<std::size_t>(height_ - 1 - y) * stride];
            std::memcpy(row.data(), top, stride);
            std::memcpy(top, bottom, stride);
            std::memcpy(bottom, row.data(), stride);
        }
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR) return error("OpenGL error " + std::to_string(e) + " while drawing the frame");
        return image;
    }

    Result<std::vector<std::array<float, 4>>> capture_clip_positions(MeshId id, const DrawUniforms& u) override {
        const GlMesh& m = meshes_.at(id);
        // A surfaceless context has no default framebuffer, and a draw needs
        // a complete one even with rasterisation discarded.
        if (!msaa_fbo_) {
            auto made = begin_frame(16, 16, 1, {});
            if (!made) return made.error();
        }
        gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
        GLuint out = 0;
        gl_.GenBuffers(1, &out);
        gl_.BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, out);
        gl_.BufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(m.vertex_count * 16), nullptr, GL_STATIC_READ);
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
        gl_.GetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, static_cast<GLsizeiptr>(m.vertex_count * 16), clip.data());
        gl_.DeleteBuffers(1, &out);
        gl_.BindVertexArray(0);
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR) return error("OpenGL error " + std::to_string(e) + " in transform feedback");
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
        if (major * 10 + minor < 45) return error("OpenGL 4.5 is needed, the driver offers " + info_.version);

        auto mesh = program("aircraft.vert", "aircraft.frag", false);
        if (!mesh) return mesh.error();
        mesh_program_ = *mesh;
        auto overlay = program("overlay.vert", "overlay.frag", false);
        if (!overlay) return overlay.error();
        overlay_program_ = *overlay;
        auto capture = program("aircraft.vert", "aircraft.frag", true);
        if (!capture) return capture.error();
        capture_program_ = *capture;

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
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR) return error("OpenGL error " + std::to_string(e) + " during set-up");
        return true;
    }

    Result<GLuint> program(const char* vs_name, const char* fs_name, bool capture) {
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
        if (!fs) return fs.error();
        const GLuint p = gl_.CreateProgram();
        gl_.AttachShader(p, *vs);
        gl_.AttachShader(p, *fs);
        if (capture) {
            const char* varyings[] = {"gl_Position"};
            gl_.TransformFeedbackVaryings(p, 1, varyings, GL_INTERLEAVED_ATTRIBS);
        }
        gl_.LinkProgram(p);
        gl_.DeleteShader(*vs);
        gl_.DeleteShader(*fs);
        GLint ok = 0;
        gl_.GetProgramiv(p, GL_LINK_STATUS, &ok);
        if (!ok) {
            char log[4096] = {};
            gl_.GetProgramInfoLog(p, sizeof log, nullptr, log);
            gl_.DeleteProgram(p);
            return error(std::string("OpenGL: ") + vs_name + " + " + fs_name + " do not link: " + log);
        }
        return p;
    }

    void apply(const DrawState& s) {
        if (s.depth_test) gl_.Enable(GL_DEPTH_TEST);
        else gl_.Disable(GL_DEPTH_TEST);
        gl_.DepthMask(s.depth_write ? GL_TRUE : GL_FALSE);
        if (s.cull_back_faces) gl_.Enable(GL_CULL_FACE);
        else gl_.Disable(GL_CULL_FACE);
        if (s.blend) {
            gl_.Enable(GL_BLEND);
            gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
        } else {
            gl_.Disable(GL_BLEND);
        }
    }

    void upload(const DrawUniforms& u) {
        gl_.BindBuffer(GL_UNIFORM_BUFFER, ubo_);
        gl_.BufferData(GL_UNIFORM_BUFFER, sizeof u, &u, GL_DYNAMIC_DRAW);
        gl_.BindBufferBase(GL_UNIFORM_BUFFER, 0, ubo_);
    }

    void release_targets() {
        if (msaa_fbo_) gl_.DeleteFramebuffers(1, &msaa_fbo_);
        if (resolve_fbo_) gl_.DeleteFramebuffers(1, &resolve_fbo_);
        if (msaa_color_) gl_.DeleteRenderbuffers(1, &msaa_color_);
        if (msaa_depth_) gl_.DeleteRenderbuffers(1, &msaa_depth_);
        if (resolve_color_) gl_.DeleteRenderbuffers(1, &resolve_color_);
        msaa_fbo_ = resolve_fbo_ = msaa_color_ = msaa_depth_ = resolve_color_ = 0;
        width_ = height_ = samples_ = 0;
    }

    std::unique_ptr<Context> context_;
    gl::Api gl_;
    DeviceInfo info_;
    GLuint mesh_program_ = 0, overlay_program_ = 0, capture_program_ = 0, ubo_ = 0;
    GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0, resolve_fbo_ = 0, resolve_color_ = 0;
    int width_ = 0, height_ = 0, samples_ = 0;
    int next_id_ = 1;
    std::map<MeshId, GlMesh> meshes_;
    std::map<GeometryId, GlGeometry> geometry_;
    std::map<TextureId, GLuint> textures_;
};

}  // namespace

Result<std::unique_ptr<Device>> create_gl_headless(GlContextKind kind) {
    std::string tried;
    if (kind == GlContextKind::Auto || kind == GlContextKind::Egl) {
        auto c = EglContext::create();
        if (c) return GlDevice::create(std::move(c).value());
        if (kind == GlContextKind::Egl) return c.error();
        tried = c.error().message;
    }
    auto c = OsMesaContext::create();
    if (c) return GlDevice::create(std::move(c).value());
    if (kind == GlContextKind::OsMesa) return c.error();
    return error("no headless OpenGL: " + tried + "; " + c.error().message +
                 ". Install Mesa (tools/setup.sh does), or try --backend vulkan");
}

}  // namespace attitude::render

namespace attitude::render {
Result<std::unique_ptr<Device>> create_gl_window(GLFWwindow*, bool) { return error("OpenGL windows are not built yet"); }
}  // namespace attitude::render
