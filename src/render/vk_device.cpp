// The Vulkan 1.1 backend, headless: the loader (libvulkan.so.1) opened with
// dlopen and every entry point fetched through vkGetInstanceProcAddr and
// vkGetDeviceProcAddr, so that a machine without Vulkan gets a message
// instead of a loader error. Frames are drawn into a multisampled sRGB colour
// target with a D32 depth target, resolved by the render pass, copied to a
// host-visible buffer and read back. It mirrors gl_device.cpp draw for draw.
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
#include <dlfcn.h>

#define VK_NO_PROTOTYPES
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <tuple>
#include <utility>

#include "render/device.hpp"
#include "render/shaders.hpp"

namespace attitude::render {

namespace {

// Vulkan's framebuffer y points down: clip y is negated in the vertex shader
// (shaders/pipeline.glsl, eye_to_clip). gl_device.cpp has +1.
constexpr float kClipYSign = -1.0f;

constexpr const char* kNoLoader = "no Vulkan loader: install libvulkan1 and mesa-vulkan-drivers, or try --backend gl";
constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkDeviceSize kStreamChunk = 1 << 20;  // per-frame uniforms and overlay vertices
constexpr std::uint32_t kSetsPerPool = 64;

// ---- entry points ---------------------------------------------------------------

#define ATTITUDE_VK_GLOBAL(X)                  \
    X(vkCreateInstance)                        \
    X(vkEnumerateInstanceVersion)              \
    X(vkEnumerateInstanceLayerProperties)      \
    X(vkEnumerateInstanceExtensionProperties)

#define ATTITUDE_VK_INSTANCE(X)                   \
    X(vkDestroyInstance)                          \
    X(vkEnumeratePhysicalDevices)                 \
    X(vkGetPhysicalDeviceProperties)              \
    X(vkGetPhysicalDeviceProperties2)             \
    X(vkGetPhysicalDeviceFeatures)                \
    X(vkGetPhysicalDeviceQueueFamilyProperties)   \
    X(vkGetPhysicalDeviceMemoryProperties)        \
    X(vkGetPhysicalDeviceFormatProperties)        \
    X(vkEnumerateDeviceExtensionProperties)       \
    X(vkCreateDevice)                             \
    X(vkGetDeviceProcAddr)

#define ATTITUDE_VK_DEVICE(X)          \
    X(vkDestroyDevice)                 \
    X(vkGetDeviceQueue)                \
    X(vkQueueSubmit)                   \
    X(vkDeviceWaitIdle)                \
    X(vkCreateBuffer)                  \
    X(vkDestroyBuffer)                 \
    X(vkGetBufferMemoryRequirements)   \
    X(vkAllocateMemory)                \
    X(vkFreeMemory)                    \
    X(vkBindBufferMemory)              \
    X(vkMapMemory)                     \
    X(vkCreateImage)                   \
    X(vkDestroyImage)                  \
    X(vkGetImageMemoryRequirements)    \
    X(vkBindImageMemory)               \
    X(vkCreateImageView)               \
    X(vkDestroyImageView)              \
    X(vkCreateSampler)                 \
    X(vkDestroySampler)                \
    X(vkCreateRenderPass)              \
    X(vkDestroyRenderPass)             \
    X(vkCreateFramebuffer)             \
    X(vkDestroyFramebuffer)            \
    X(vkCreateShaderModule)            \
    X(vkDestroyShaderModule)           \
    X(vkCreatePipelineLayout)          \
    X(vkDestroyPipelineLayout)         \
    X(vkCreateGraphicsPipelines)       \
    X(vkDestroyPipeline)               \
    X(vkCreateDescriptorSetLayout)     \
    X(vkDestroyDescriptorSetLayout)    \
    X(vkCreateDescriptorPool)          \
    X(vkDestroyDescriptorPool)         \
    X(vkAllocateDescriptorSets)        \
    X(vkUpdateDescriptorSets)          \
    X(vkCreateCommandPool)             \
    X(vkDestroyCommandPool)            \
    X(vkAllocateCommandBuffers)        \
    X(vkBeginCommandBuffer)            \
    X(vkEndCommandBuffer)              \
    X(vkCreateFence)                   \
    X(vkDestroyFence)                  \
    X(vkWaitForFences)                 \
    X(vkResetFences)                   \
    X(vkCmdBeginRenderPass)            \
    X(vkCmdEndRenderPass)              \
    X(vkCmdBindPipeline)               \
    X(vkCmdBindDescriptorSets)         \
    X(vkCmdBindVertexBuffers)          \
    X(vkCmdBindIndexBuffer)            \
    X(vkCmdDraw)                       \
    X(vkCmdDrawIndexed)                \
    X(vkCmdSetViewport)                \
    X(vkCmdSetScissor)                 \
    X(vkCmdClearAttachments)           \
    X(vkCmdPipelineBarrier)            \
    X(vkCmdCopyBufferToImage)          \
    X(vkCmdCopyImageToBuffer)          \
    X(vkCmdBlitImage)

struct Vk {
    PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
#define ATTITUDE_VK_DECLARE(name) PFN_##name name = nullptr;
    ATTITUDE_VK_GLOBAL(ATTITUDE_VK_DECLARE)
    ATTITUDE_VK_INSTANCE(ATTITUDE_VK_DECLARE)
    ATTITUDE_VK_DEVICE(ATTITUDE_VK_DECLARE)
#undef ATTITUDE_VK_DECLARE
    PFN_vkCreateDebugUtilsMessengerEXT vkCreateDebugUtilsMessengerEXT = nullptr;
    PFN_vkDestroyDebugUtilsMessengerEXT vkDestroyDebugUtilsMessengerEXT = nullptr;
};

// The loader stays open for the life of the process (as libEGL does in
// gl_device.cpp): layers may register exit handlers.
struct Loader {
    PFN_vkGetInstanceProcAddr get_instance_proc_addr;
};
Result<Loader> open_loader() {
    static void* handle = nullptr;
    if (!handle) handle = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!handle) return error(std::string(kNoLoader) + " (libvulkan.so.1 not found)");
    auto gipa = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(handle, "vkGetInstanceProcAddr"));
    if (!gipa) return error(std::string(kNoLoader) + " (libvulkan.so.1 has no vkGetInstanceProcAddr)");
    return Loader{gipa};
}

std::string result_name(VkResult r) {
    switch (r) {
        case VK_SUCCESS: return "VK_SUCCESS";
        case VK_NOT_READY: return "VK_NOT_READY";
        case VK_TIMEOUT: return "VK_TIMEOUT";
        case VK_INCOMPLETE: return "VK_INCOMPLETE";
        case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
        case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
        case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
        case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
        case VK_ERROR_MEMORY_MAP_FAILED: return "VK_ERROR_MEMORY_MAP_FAILED";
        case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
        case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
        case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
        case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
        case VK_ERROR_TOO_MANY_OBJECTS: return "VK_ERROR_TOO_MANY_OBJECTS";
        case VK_ERROR_FORMAT_NOT_SUPPORTED: return "VK_ERROR_FORMAT_NOT_SUPPORTED";
        case VK_ERROR_OUT_OF_POOL_MEMORY: return "VK_ERROR_OUT_OF_POOL_MEMORY";
        default: return "VkResult " + std::to_string(static_cast<int>(r));
    }
}

Error vk_error(const char* call, VkResult r) { return error(std::string("Vulkan: ") + call + " failed (" + result_name(r) + ")"); }

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string version_string(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

// What the loader had to go on, for the "no device" message: the driver
// manifests in its search path, and any environment override.
std::string installed_drivers() {
    std::set<std::string> found;
    std::vector<std::filesystem::path> dirs;
    const auto split = [&](const char* list, const char* fallback) {
        const std::string s = list && *list ? list : fallback;
        std::size_t start = 0;
        while (start <= s.size()) {
            const std::size_t end = std::min(s.find(':', start), s.size());
            if (end > start) dirs.emplace_back(std::filesystem::path(s.substr(start, end - start)) / "vulkan/icd.d");
            start = end + 1;
        }
    };
    split(std::getenv("XDG_CONFIG_DIRS"), "/etc/xdg");
    dirs.emplace_back("/etc/vulkan/icd.d");
    split(std::getenv("XDG_DATA_DIRS"), "/usr/local/share:/usr/share");
    if (const char* home = std::getenv("HOME")) dirs.emplace_back(std::filesystem::path(home) / ".local/share/vulkan/icd.d");
    for (const auto& d : dirs) {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(d, ec))
            if (e.path().extension() == ".json") found.insert(e.path().filename().string());
    }
    std::string text;
    if (found.empty()) {
        text = "no Vulkan driver is installed (no manifest in */vulkan/icd.d)";
    } else {
        text = "driver manifests installed: ";
        bool first = true;
        for (const auto& f : found) text += (first ? "" : ", ") + f, first = false;
    }
    for (const char* env : {"VK_DRIVER_FILES", "VK_ICD_FILENAMES"})
        if (const char* v = std::getenv(env); v && *v) text += std::string("; ") + env + "=" + v + " overrides the search";
    return text;
}

Error no_device() {
    return error("no Vulkan device: the loader found none (" + installed_drivers() +
                 "). Install mesa-vulkan-drivers (lavapipe, the CPU device), or try --backend gl");
}

// ---- validation messages ----------------------------------------------------------

struct Messages {
    std::mutex mutex;
    std::vector<std::string> list;
};

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
    auto* m = static_cast<Messages*>(user);
    std::string text = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ";
    if (data && data->pMessageIdName) text += std::string(data->pMessageIdName) + ": ";
    if (data && data->pMessage) text += data->pMessage;
    const std::lock_guard lock(m->mutex);
    m->list.push_back(std::move(text));
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Messages* m) {
    VkDebugUtilsMessengerCreateInfoEXT i{};
    i.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    // Every warning and error; info and verbose are the loader's chatter.
    i.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    i.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    i.pfnUserCallback = &debug_callback;
    i.pUserData = m;
    return i;
}

// ---- resources --------------------------------------------------------------------

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    std::uint8_t* mapped = nullptr;  // host-visible, coherent, mapped for life
    VkDeviceSize size = 0;
};
struct ImageRes {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
};
struct VulkanMesh {
    Buffer vertices, indices;
    std::uint32_t vertex_count = 0;
    std::vector<MeshPart> parts;
};
struct VulkanTexture {
    ImageRes image;
    VkSampler sampler = VK_NULL_HANDLE;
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
struct Targets {
    int width = 0, height = 0, samples = 0;
    ImageRes msaa_color, depth, color;  // color: the resolve target, or the only one with 1 sample
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    VkRenderPass pass = VK_NULL_HANDLE;
    Buffer readback;
};

enum class Program { Mesh = 0, Lines = 1, Triangles = 2 };

class VulkanDevice : public Device {
public:
    static Result<std::unique_ptr<Device>> create(const VulkanOptions& options) {
        auto gipa = open_loader();
        if (!gipa) return gipa.error();
        auto d = std::unique_ptr<VulkanDevice>(new VulkanDevice());
        d->vk_.vkGetInstanceProcAddr = gipa->get_instance_proc_addr;
        auto ok = d->init(options);
        if (!ok) return ok.error();
        return std::unique_ptr<Device>(std::move(d));
    }

    ~VulkanDevice() override {
        if (device_ && !device_loaded_ && vk_.vkDestroyDevice) vk_.vkDestroyDevice(device_, nullptr);
        if (device_ && device_loaded_) {
            vk_.vkDeviceWaitIdle(device_);
            for (auto& [id, m] : meshes_) {
                destroy(m.vertices);
                destroy(m.indices);
            }
            for (auto& [id, t] : textures_) {
                destroy(t.image);
                vk_.vkDestroySampler(device_, t.sampler, nullptr);
            }
            destroy(white_.image);
            vk_.vkDestroySampler(device_, white_.sampler, nullptr);
            release_targets();
            for (auto& c : chunks_) destroy(c);
            destroy(capture_ubo_);
            for (auto& [key, p] : pipelines_) vk_.vkDestroyPipeline(device_, p, nullptr);
            for (auto& [samples, p] : passes_) vk_.vkDestroyRenderPass(device_, p, nullptr);
            if (capture_pipeline_) vk_.vkDestroyPipeline(device_, capture_pipeline_, nullptr);
            if (capture_framebuffer_) vk_.vkDestroyFramebuffer(device_, capture_framebuffer_, nullptr);
            if (capture_pass_) vk_.vkDestroyRenderPass(device_, capture_pass_, nullptr);
            for (VkShaderModule m : {mesh_vs_, mesh_fs_, overlay_vs_, overlay_fs_, capture_vs_})
                if (m) vk_.vkDestroyShaderModule(device_, m, nullptr);
            for (VkDescriptorPool p : pools_) vk_.vkDestroyDescriptorPool(device_, p, nullptr);
            if (layout_) vk_.vkDestroyPipelineLayout(device_, layout_, nullptr);
            if (capture_layout_) vk_.vkDestroyPipelineLayout(device_, capture_layout_, nullptr);
            if (set_layout_) vk_.vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
            if (capture_set_layout_) vk_.vkDestroyDescriptorSetLayout(device_, capture_set_layout_, nullptr);
            if (frame_fence_) vk_.vkDestroyFence(device_, frame_fence_, nullptr);
            if (once_fence_) vk_.vkDestroyFence(device_, once_fence_, nullptr);
            if (command_pool_) vk_.vkDestroyCommandPool(device_, command_pool_, nullptr);
            vk_.vkDestroyDevice(device_, nullptr);
        }
        if (messenger_) vk_.vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
        if (instance_) vk_.vkDestroyInstance(instance_, nullptr);
    }

    const DeviceInfo& info() const override { return info_; }

    std::vector<std::string> messages() const {
        const std::lock_guard lock(messages_->mutex);
        return messages_->list;
    }

    Result<MeshId> create_mesh(const MeshUpload& mesh) override {
        VulkanMesh m;
        m.vertex_count = static_cast<std::uint32_t>(mesh.vertices.size());
        m.parts = mesh.parts;
        const VkDeviceSize vbytes = mesh.vertices.size() * sizeof(MeshVertex);
        const VkDeviceSize ibytes = mesh.indices.size() * sizeof(std::uint32_t);
        auto vb = create_buffer(std::max<VkDeviceSize>(vbytes, 16), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
        if (!vb) return vb.error();
        m.vertices = *vb;
        auto ib = create_buffer(std::max<VkDeviceSize>(ibytes, 16), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
        if (!ib) {
            destroy(m.vertices);
            return ib.error();
        }
        m.indices = *ib;
        if (vbytes) std::memcpy(m.vertices.mapped, mesh.vertices.data(), vbytes);
        if (ibytes) std::memcpy(m.indices.mapped, mesh.indices.data(), ibytes);
        const MeshId id = next_id_++;
        meshes_[id] = std::move(m);
        return id;
    }

    Result<TextureId> create_texture(int width, int height, const std::uint8_t* rgba, bool repeat, bool nearest) override {
        auto t = make_texture(width, height, rgba, repeat, nearest);
        if (!t) return t.error();
        const TextureId id = next_id_++;
        textures_[id] = *t;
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
        if (width <= 0 || height <= 0) return error("Vulkan: a frame needs a positive size, not " + std::to_string(width) + "x" + std::to_string(height));
        if (recording_) abandon_frame();
        samples = clamp_samples(samples);
        if (width != targets_.width || height != targets_.height || samples != targets_.samples) {
            release_targets();
            auto made = make_targets(width, height, samples);
            if (!made) {
                release_targets();
                return made.error();
            }
        }
        deferred_.clear();
        ++epoch_;
        stream_chunk_ = 0;
        stream_offset_ = 0;
        bound_pipeline_ = VK_NULL_HANDLE;

        VkCommandBufferBeginInfo begin{};
        begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        if (VkResult r = vk_.vkBeginCommandBuffer(frame_cmd_, &begin); r != VK_SUCCESS) return vk_error("vkBeginCommandBuffer", r);
        recording_ = true;
        VkClearValue clears[3]{};
        clears[0].color = {{clear.r, clear.g, clear.b, clear.a}};
        clears[1].depthStencil = {1.0f, 0};
        clears[2].color = clears[0].color;
        VkRenderPassBeginInfo rp{};
        rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
        rp.renderPass = targets_.pass;
        rp.framebuffer = targets_.framebuffer;
        rp.renderArea = {{0, 0}, {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height)}};
        rp.clearValueCount = samples > 1 ? 3 : 2;
        rp.pClearValues = clears;
        vk_.vkCmdBeginRenderPass(frame_cmd_, &rp, VK_SUBPASS_CONTENTS_INLINE);
        // The whole frame, no scissor to speak of (GL: glViewport, scissor off).
        VkViewport vp{0, 0, float(width), float(height), 0.0f, 1.0f};
        vk_.vkCmdSetViewport(frame_cmd_, 0, 1, &vp);
        VkRect2D all{{0, 0}, {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height)}};
        vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &all);
        viewport_empty_ = false;
        return true;
    }

    void set_viewport(Rect r) override {
        if (!recording_) return;
        // Rect is top-left based, as Vulkan's framebuffer is: used as it is,
        // with a positive height (y is flipped in clip space instead).
        viewport_empty_ = r.width <= 0 || r.height <= 0;
        if (viewport_empty_) return;  // glViewport(0 wide) draws nothing either
        VkViewport vp{float(r.x), float(r.y), float(r.width), float(r.height), 0.0f, 1.0f};
        vk_.vkCmdSetViewport(frame_cmd_, 0, 1, &vp);
        const int x0 = std::clamp(r.x, 0, targets_.width), x1 = std::clamp(r.x + r.width, 0, targets_.width);
        const int y0 = std::clamp(r.y, 0, targets_.height), y1 = std::clamp(r.y + r.height, 0, targets_.height);
        VkRect2D scissor{{x0, y0}, {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
        vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &scissor);
        if (x1 > x0 && y1 > y0) {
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
        const VkDeviceSize zero = 0;
        vk_.vkCmdBindVertexBuffers(frame_cmd_, 0, 1, &m.vertices.buffer, &zero);
        vk_.vkCmdBindIndexBuffer(frame_cmd_, m.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
        for (const MeshPart& p : m.parts) {
            DrawUniforms pu = u;
            pu.base_color = {p.base_color.r, p.base_color.g, p.base_color.b, p.base_color.a};
            pu.flags[0] = p.vertex_colors ? 1.0f : 0.0f;
            pu.flags[1] = p.texture >= 0 ? 1.0f : 0.0f;
            pu.flags[2] = kClipYSign;
            pu.flags[3] = opacity;
            DrawState ps = s;
            if (p.double_sided) ps.cull_back_faces = false;
            if (!bind(Program::Mesh, ps, pu, p.texture)) return;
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
        DrawUniforms gu = u;
        gu.flags[2] = kClipYSign;
        if (!bind(g.topology == Topology::Lines ? Program::Lines : Program::Triangles, s, gu, -1)) return;
        vk_.vkCmdBindVertexBuffers(frame_cmd_, 0, 1, &chunks_[g.chunk].buffer, &g.offset);
        vk_.vkCmdDraw(frame_cmd_, static_cast<std::uint32_t>(g.vertices.size()), 1, 0, 0);
    }

    void draw_ui(const UiDrawList&) override {}  // not drawn yet: the window work implements it

    Result<Image> end_frame() override {
        if (!recording_) return error("Vulkan: end_frame without begin_frame");
        recording_ = false;
        vk_.vkCmdEndRenderPass(frame_cmd_);
        // The render pass left the single-sampled image in TRANSFER_SRC.
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {static_cast<std::uint32_t>(targets_.width), static_cast<std::uint32_t>(targets_.height), 1};
        vk_.vkCmdCopyImageToBuffer(frame_cmd_, targets_.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   targets_.readback.buffer, 1, &copy);
        host_read_barrier(frame_cmd_, targets_.readback.buffer, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
        if (VkResult r = vk_.vkEndCommandBuffer(frame_cmd_); r != VK_SUCCESS) return vk_error("vkEndCommandBuffer", r);
        if (auto ok = submit_and_wait(frame_cmd_, frame_fence_); !ok) return ok.error();
        if (!deferred_.empty()) return error(deferred_);
        // Vulkan's row 0 is the top: the rows are already in image order.
        Image image{targets_.width, targets_.height, {}};
        image.rgba.assign(targets_.readback.mapped, targets_.readback.mapped + targets_.readback.size);
        return image;
    }

    Result<std::vector<std::array<float, 4>>> capture_clip_positions(MeshId id, const DrawUniforms& u) override {
        if (!capture_pipeline_)
            return error("Vulkan: capturing clip positions needs the vertexPipelineStoresAndAtomics feature, which " +
                         info_.renderer + " lacks");
        const VulkanMesh& m = meshes_.at(id);
        std::vector<std::array<float, 4>> clip(m.vertex_count);
        if (m.vertex_count == 0) return clip;
        const VkDeviceSize bytes = VkDeviceSize{m.vertex_count} * 16;
        auto out = create_buffer(bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        if (!out) return out.error();
        DrawUniforms cu = u;
        cu.flags[2] = kClipYSign;
        std::memcpy(capture_ubo_.mapped, &cu, sizeof cu);
        VkDescriptorBufferInfo ubo{capture_ubo_.buffer, 0, sizeof(DrawUniforms)};
        VkDescriptorBufferInfo ssbo{out->buffer, 0, bytes};
        VkWriteDescriptorSet writes[2]{};
        for (auto& w : writes) {
            w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w.dstSet = capture_set_;
            w.descriptorCount = 1;
        }
        writes[0].dstBinding = 0;
        writes[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        writes[0].pBufferInfo = &ubo;
        writes[1].dstBinding = 2;
        writes[1].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[1].pBufferInfo = &ssbo;
        vk_.vkUpdateDescriptorSets(device_, 2, writes, 0, nullptr);
        auto done = once([&](VkCommandBuffer cmd) {
            VkRenderPassBeginInfo rp{};
            rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
            rp.renderPass = capture_pass_;
            rp.framebuffer = capture_framebuffer_;
            rp.renderArea = {{0, 0}, {1, 1}};
            vk_.vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
            vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, capture_pipeline_);
            vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, capture_layout_, 0, 1, &capture_set_, 0, nullptr);
            const VkDeviceSize zero = 0;
            vk_.vkCmdBindVertexBuffers(cmd, 0, 1, &m.vertices.buffer, &zero);
            vk_.vkCmdDraw(cmd, m.vertex_count, 1, 0, 0);
            vk_.vkCmdEndRenderPass(cmd);
            host_read_barrier(cmd, out->buffer, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
        });
        if (done) std::memcpy(clip.data(), out->mapped, bytes);
        destroy(out.value());
        if (!done) return done.error();
        return clip;
    }

private:
    VulkanDevice() : messages_(std::make_unique<Messages>()) {}

    // ---- set-up ---------------------------------------------------------------

    Result<bool> init(const VulkanOptions& options) {
#define ATTITUDE_VK_LOAD_GLOBAL(name) vk_.name = reinterpret_cast<PFN_##name>(vk_.vkGetInstanceProcAddr(nullptr, #name));
        ATTITUDE_VK_GLOBAL(ATTITUDE_VK_LOAD_GLOBAL)
#undef ATTITUDE_VK_LOAD_GLOBAL
        if (!vk_.vkCreateInstance || !vk_.vkEnumerateInstanceLayerProperties || !vk_.vkEnumerateInstanceExtensionProperties)
            return error(std::string(kNoLoader) + " (libvulkan.so.1 lacks vkCreateInstance)");
        std::uint32_t loader_version = VK_API_VERSION_1_0;
        if (vk_.vkEnumerateInstanceVersion) vk_.vkEnumerateInstanceVersion(&loader_version);
        if (loader_version < VK_API_VERSION_1_1)
            return error("Vulkan 1.1 is needed; the loader offers " + version_string(loader_version) +
                         " (install a newer libvulkan1, or try --backend gl)");

        bool validation = options.validation;
        bool required = options.validation;
#ifndef NDEBUG
        validation = true;  // debug builds validate whenever the layer is installed
#endif
        if (validation) {
            std::uint32_t n = 0;
            vk_.vkEnumerateInstanceLayerProperties(&n, nullptr);
            std::vector<VkLayerProperties> layers(n);
            vk_.vkEnumerateInstanceLayerProperties(&n, layers.data());
            const bool present = std::any_of(layers.begin(), layers.end(), [](const VkLayerProperties& l) {
                return std::strcmp(l.layerName, kValidationLayer) == 0;
            });
            if (!present && required)
                return error(std::string("Vulkan: validation asked for, but ") + kValidationLayer +
                             " is not installed (install vulkan-validationlayers)");
            validation = present;
        }

        VkApplicationInfo app{};
        app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
        app.pApplicationName = "attitude";
        app.pEngineName = "attitude";
        app.apiVersion = VK_API_VERSION_1_1;
        VkInstanceCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
        ci.pApplicationInfo = &app;
        const char* layer = kValidationLayer;
        const char* debug_ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        // Also catches what instance creation and destruction report.
        VkDebugUtilsMessengerCreateInfoEXT mi = messenger_info(messages_.get());
        if (validation) {
            ci.enabledLayerCount = 1;
            ci.ppEnabledLayerNames = &layer;
            ci.enabledExtensionCount = 1;
            ci.ppEnabledExtensionNames = &debug_ext;
            ci.pNext = &mi;
        }
        if (VkResult r = vk_.vkCreateInstance(&ci, nullptr, &instance_); r != VK_SUCCESS) {
            instance_ = VK_NULL_HANDLE;
            if (r == VK_ERROR_INCOMPATIBLE_DRIVER) return no_device();
            return vk_error("vkCreateInstance", r);
        }
#define ATTITUDE_VK_LOAD_INSTANCE(name) \
    vk_.name = reinterpret_cast<PFN_##name>(vk_.vkGetInstanceProcAddr(instance_, #name)); \
    if (!vk_.name) return error("Vulkan: the loader lacks " #name);
        ATTITUDE_VK_INSTANCE(ATTITUDE_VK_LOAD_INSTANCE)
#undef ATTITUDE_VK_LOAD_INSTANCE
        if (validation) {
            vk_.vkCreateDebugUtilsMessengerEXT = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
                vk_.vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
            vk_.vkDestroyDebugUtilsMessengerEXT = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vk_.vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
            if (!vk_.vkCreateDebugUtilsMessengerEXT || !vk_.vkDestroyDebugUtilsMessengerEXT)
                return error("Vulkan: VK_EXT_debug_utils is missing from the validation layer");
            if (VkResult r = vk_.vkCreateDebugUtilsMessengerEXT(instance_, &mi, nullptr, &messenger_); r != VK_SUCCESS) {
                messenger_ = VK_NULL_HANDLE;
                return vk_error("vkCreateDebugUtilsMessengerEXT", r);
            }
        }

        auto picked = pick_physical_device(options.device_name);
        if (!picked) return picked.error();
        physical_ = *picked;
        VkPhysicalDeviceProperties props{};
        vk_.vkGetPhysicalDeviceProperties(physical_, &props);
        limits_ = props.limits;
        vk_.vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
        if (props.apiVersion < VK_API_VERSION_1_1)
            return error(std::string("Vulkan 1.1 is needed; ") + props.deviceName + " offers " + version_string(props.apiVersion));
        info_.api = "Vulkan";
        info_.renderer = props.deviceName;
        info_.version = "Vulkan " + version_string(props.apiVersion) + ", " + driver_description(props);
        info_.context = validation ? "headless, validation on" : "headless";

        std::uint32_t nq = 0;
        vk_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, nullptr);
        std::vector<VkQueueFamilyProperties> families(nq);
        vk_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, families.data());
        std::uint32_t family = nq;
        for (std::uint32_t i = 0; i < nq; ++i)
            if (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
                family = i;
                break;
            }
        if (family == nq) return error("Vulkan: " + info_.renderer + " has no graphics queue");

        VkPhysicalDeviceFeatures available{};
        vk_.vkGetPhysicalDeviceFeatures(physical_, &available);
        VkPhysicalDeviceFeatures enabled{};
        enabled.vertexPipelineStoresAndAtomics = available.vertexPipelineStoresAndAtomics;
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        qi.queueFamilyIndex = family;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        VkDeviceCreateInfo di{};
        di.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        di.pEnabledFeatures = &enabled;
        if (VkResult r = vk_.vkCreateDevice(physical_, &di, nullptr, &device_); r != VK_SUCCESS) {
            device_ = VK_NULL_HANDLE;
            return vk_error("vkCreateDevice", r);
        }
#define ATTITUDE_VK_LOAD_DEVICE(name) \
    vk_.name = reinterpret_cast<PFN_##name>(vk_.vkGetDeviceProcAddr(device_, #name)); \
    if (!vk_.name) return error("Vulkan: the driver lacks " #name);
        ATTITUDE_VK_DEVICE(ATTITUDE_VK_LOAD_DEVICE)
#undef ATTITUDE_VK_LOAD_DEVICE
        device_loaded_ = true;
        vk_.vkGetDeviceQueue(device_, family, 0, &queue_);

        for (const auto& [format, features, what] :
             {std::tuple{kColorFormat, VkFormatFeatureFlags{VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT |
                                                            VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT},
                         "R8G8B8A8_SRGB as a blended colour target and a texture"},
              std::tuple{kDepthFormat, VkFormatFeatureFlags{VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT}, "D32_SFLOAT depth"}}) {
            VkFormatProperties fp{};
            vk_.vkGetPhysicalDeviceFormatProperties(physical_, format, &fp);
            if ((fp.optimalTilingFeatures & features) != features) return error("Vulkan: " + info_.renderer + " lacks " + what);
        }
        VkFormatProperties srgb{};
        vk_.vkGetPhysicalDeviceFormatProperties(physical_, kColorFormat, &srgb);
        const VkFormatFeatureFlags mip_features = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                                  VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
        can_mipmap_ = (srgb.optimalTilingFeatures & mip_features) == mip_features;

        VkCommandPoolCreateInfo pool{};
        pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
        pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pool.queueFamilyIndex = family;
        if (VkResult r = vk_.vkCreateCommandPool(device_, &pool, nullptr, &command_pool_); r != VK_SUCCESS)
            return vk_error("vkCreateCommandPool", r);
        VkCommandBufferAllocateInfo cba{};
        cba.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        cba.commandPool = command_pool_;
        cba.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        cba.commandBufferCount = 2;
        VkCommandBuffer cmds[2]{};
        if (VkResult r = vk_.vkAllocateCommandBuffers(device_, &cba, cmds); r != VK_SUCCESS) return vk_error("vkAllocateCommandBuffers", r);
        frame_cmd_ = cmds[0];
        once_cmd_ = cmds[1];
        VkFenceCreateInfo fi{};
        fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        if (VkResult r = vk_.vkCreateFence(device_, &fi, nullptr, &frame_fence_); r != VK_SUCCESS) return vk_error("vkCreateFence", r);
        if (VkResult r = vk_.vkCreateFence(device_, &fi, nullptr, &once_fence_); r != VK_SUCCESS) return vk_error("vkCreateFence", r);

        // Set 0: the Draw block (dynamic offset into the frame's stream) and
        // the base-colour texture.
        VkDescriptorSetLayoutBinding bindings[2]{};
        bindings[0] = {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
        bindings[1] = {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
        auto sl = set_layout(bindings, 2);
        if (!sl) return sl.error();
        set_layout_ = *sl;
        auto pl = pipeline_layout(set_layout_);
        if (!pl) return pl.error();
        layout_ = *pl;

        for (auto [name, module] : {std::pair{"aircraft.vert", &mesh_vs_}, std::pair{"aircraft.frag", &mesh_fs_},
                                    std::pair{"overlay.vert", &overlay_vs_}, std::pair{"overlay.frag", &overlay_fs_}}) {
            auto m = shader_module(name);
            if (!m) return m.error();
            *module = *m;
        }
        // Untextured parts still bind something at binding 1.
        const std::uint8_t white[4] = {255, 255, 255, 255};
        auto w = make_texture(1, 1, white, false, true);
        if (!w) return w.error();
        white_ = *w;

        if (enabled.vertexPipelineStoresAndAtomics) {
            auto ok = init_capture();
            if (!ok) return ok.error();
        }
        return true;
    }

    Result<VkPhysicalDevice> pick_physical_device(const std::string& wanted) {
        std::uint32_t n = 0;
        VkResult r = vk_.vkEnumeratePhysicalDevices(instance_, &n, nullptr);
        if (r != VK_SUCCESS && r != VK_INCOMPLETE) return vk_error("vkEnumeratePhysicalDevices", r);
        std::vector<VkPhysicalDevice> devices(n);
        if (n) vk_.vkEnumeratePhysicalDevices(instance_, &n, devices.data());
        devices.resize(n);
        if (devices.empty()) return no_device();
        std::vector<VkPhysicalDeviceProperties> props(devices.size());
        for (std::size_t i = 0; i < devices.size(); ++i) vk_.vkGetPhysicalDeviceProperties(devices[i], &props[i]);
        if (!wanted.empty()) {
            for (std::size_t i = 0; i < devices.size(); ++i)
                if (lower(props[i].deviceName).find(lower(wanted)) != std::string::npos) return devices[i];
            std::string names;
            for (const auto& p : props) names += std::string(names.empty() ? "" : ", ") + "'" + p.deviceName + "'";
            return error("no Vulkan device matches '" + wanted + "'; available: " + names);
        }
        // Lavapipe, the CPU device, by default: the same pixels on every machine.
        for (std::size_t i = 0; i < devices.size(); ++i)
            if (props[i].deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU || lower(props[i].deviceName).find("llvmpipe") != std::string::npos)
                return devices[i];
        return devices.front();
    }

    std::string driver_description(const VkPhysicalDeviceProperties& props) {
        std::uint32_t n = 0;
        vk_.vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, nullptr);
        std::vector<VkExtensionProperties> exts(n);
        vk_.vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, exts.data());
        const bool has_driver_props = std::any_of(exts.begin(), exts.end(), [](const VkExtensionProperties& e) {
            return std::strcmp(e.extensionName, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME) == 0;
        });
        if (has_driver_props) {
            VkPhysicalDeviceDriverProperties driver{};
            driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
            VkPhysicalDeviceProperties2 p2{};
            p2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
            p2.pNext = &driver;
            vk_.vkGetPhysicalDeviceProperties2(physical_, &p2);
            if (driver.driverInfo[0]) return std::string(driver.driverName) + " " + driver.driverInfo;
        }
        return "driver " + version_string(props.driverVersion);
    }

    Result<bool> init_capture() {
        VkDescriptorSetLayoutBinding bindings[2]{};
        bindings[0] = {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr};
        bindings[1] = {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr};
        auto sl = set_layout(bindings, 2);
        if (!sl) return sl.error();
        capture_set_layout_ = *sl;
        auto pl = pipeline_layout(capture_set_layout_);
        if (!pl) return pl.error();
        capture_layout_ = *pl;
        auto vs = shader_module("capture.vert");
        if (!vs) return vs.error();
        capture_vs_ = *vs;
        auto ubo = create_buffer(sizeof(DrawUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
        if (!ubo) return ubo.error();
        capture_ubo_ = *ubo;
        VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
        VkDescriptorPoolCreateInfo dp{};
        dp.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        dp.maxSets = 1;
        dp.poolSizeCount = 2;
        dp.pPoolSizes = sizes;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkCreateDescriptorPool(device_, &dp, nullptr, &pool); r != VK_SUCCESS) return vk_error("vkCreateDescriptorPool", r);
        pools_.push_back(pool);
        VkDescriptorSetAllocateInfo da{};
        da.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        da.descriptorPool = pool;
        da.descriptorSetCount = 1;
        da.pSetLayouts = &capture_set_layout_;
        if (VkResult r = vk_.vkAllocateDescriptorSets(device_, &da, &capture_set_); r != VK_SUCCESS) return vk_error("vkAllocateDescriptorSets", r);

        // A render pass with no attachments: the capture draws nothing.
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        VkRenderPassCreateInfo rp{};
        rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
        rp.subpassCount = 1;
        rp.pSubpasses = &sub;
        if (VkResult r = vk_.vkCreateRenderPass(device_, &rp, nullptr, &capture_pass_); r != VK_SUCCESS) return vk_error("vkCreateRenderPass", r);
        VkFramebufferCreateInfo fb{};
        fb.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
        fb.renderPass = capture_pass_;
        fb.width = fb.height = fb.layers = 1;
        if (VkResult r = vk_.vkCreateFramebuffer(device_, &fb, nullptr, &capture_framebuffer_); r != VK_SUCCESS)
            return vk_error("vkCreateFramebuffer", r);

        VkPipelineShaderStageCreateInfo stage{};
        stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        stage.stage = VK_SHADER_STAGE_VERTEX_BIT;
        stage.module = capture_vs_;
        stage.pName = "main";
        VkVertexInputBindingDescription binding{0, sizeof(MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX};
        VkVertexInputAttributeDescription position{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)};
        VkPipelineVertexInputStateCreateInfo vi{};
        vi.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = 1;
        vi.pVertexAttributeDescriptions = &position;
        VkPipelineInputAssemblyStateCreateInfo ia{};
        ia.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
        ia.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
        VkPipelineRasterizationStateCreateInfo rs{};
        rs.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
        rs.rasterizerDiscardEnable = VK_TRUE;
        rs.lineWidth = 1.0f;
        VkGraphicsPipelineCreateInfo gp{};
        gp.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
        gp.stageCount = 1;
        gp.pStages = &stage;
        gp.pVertexInputState = &vi;
        gp.pInputAssemblyState = &ia;
        gp.pRasterizationState = &rs;
        gp.layout = capture_layout_;
        gp.renderPass = capture_pass_;
        if (VkResult r = vk_.vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &capture_pipeline_); r != VK_SUCCESS) {
            capture_pipeline_ = VK_NULL_HANDLE;
            return vk_error("vkCreateGraphicsPipelines (capture)", r);
        }
        return true;
    }

    Result<VkDescriptorSetLayout> set_layout(const VkDescriptorSetLayoutBinding* bindings, std::uint32_t n) {
        VkDescriptorSetLayoutCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
        ci.bindingCount = n;
        ci.pBindings = bindings;
        VkDescriptorSetLayout l = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkCreateDescriptorSetLayout(device_, &ci, nullptr, &l); r != VK_SUCCESS) return vk_error("vkCreateDescriptorSetLayout", r);
        return l;
    }

    Result<VkPipelineLayout> pipeline_layout(VkDescriptorSetLayout set) {
        VkPipelineLayoutCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        ci.setLayoutCount = 1;
        ci.pSetLayouts = &set;
        VkPipelineLayout l = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkCreatePipelineLayout(device_, &ci, nullptr, &l); r != VK_SUCCESS) return vk_error("vkCreatePipelineLayout", r);
        return l;
    }

    Result<VkShaderModule> shader_module(const char* name) {
        const auto source = find_shader(name);
        if (!source) return error(std::string("shader ") + name + " is not built in");
        // SPIR-V is words; the embedded bytes need not be aligned for them.
        std::vector<std::uint32_t> words((source->spirv.size() + 3) / 4);
        std::memcpy(words.data(), source->spirv.data(), source->spirv.size());
        VkShaderModuleCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
        ci.codeSize = source->spirv.size();
        ci.pCode = words.data();
        VkShaderModule m = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkCreateShaderModule(device_, &ci, nullptr, &m); r != VK_SUCCESS)
            return error(std::string("Vulkan: ") + name + " is rejected (" + result_name(r) + ")");
        return m;
    }

    // ---- memory -----------------------------------------------------------------

    Result<std::uint32_t> memory_type(std::uint32_t bits, VkMemoryPropertyFlags need, VkMemoryPropertyFlags prefer) {
        for (VkMemoryPropertyFlags want : {need | prefer, need})
            for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
                if ((bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) return i;
        return error("Vulkan: no suitable memory type on " + info_.renderer);
    }

    // Host-visible, coherent and mapped: uploads are memcpy (lavapipe's memory
    // is all of one kind; a discrete GPU reads it over the bus, which is fine
    // for models of this size).
    Result<Buffer> create_buffer(VkDeviceSize size, VkBufferUsageFlags usage) {
        Buffer b;
        b.size = size;
        VkBufferCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        ci.size = size;
        ci.usage = usage;
        ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        if (VkResult r = vk_.vkCreateBuffer(device_, &ci, nullptr, &b.buffer); r != VK_SUCCESS) return vk_error("vkCreateBuffer", r);
        VkMemoryRequirements req{};
        vk_.vkGetBufferMemoryRequirements(device_, b.buffer, &req);
        auto type = memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
        if (!type) {
            destroy(b);
            return type.error();
        }
        VkMemoryAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = *type;
        VkResult r = vk_.vkAllocateMemory(device_, &ai, nullptr, &b.memory);
        if (r == VK_SUCCESS) r = vk_.vkBindBufferMemory(device_, b.buffer, b.memory, 0);
        void* mapped = nullptr;
        if (r == VK_SUCCESS) r = vk_.vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &mapped);
        if (r != VK_SUCCESS) {
            destroy(b);
            return vk_error("allocating a buffer", r);
        }
        b.mapped = static_cast<std::uint8_t*>(mapped);
        return b;
    }

    Result<ImageRes> create_image(int width, int height, VkFormat format, VkImageUsageFlags usage, int samples,
                                  std::uint32_t levels, VkImageAspectFlags aspect) {
        ImageRes im;
        VkImageCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
        ci.imageType = VK_IMAGE_TYPE_2D;
        ci.format = format;
        ci.extent = {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), 1};
        ci.mipLevels = levels;
        ci.arrayLayers = 1;
        ci.samples = static_cast<VkSampleCountFlagBits>(samples);
        ci.tiling = VK_IMAGE_TILING_OPTIMAL;
        ci.usage = usage;
        ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        if (VkResult r = vk_.vkCreateImage(device_, &ci, nullptr, &im.image); r != VK_SUCCESS) return vk_error("vkCreateImage", r);
        VkMemoryRequirements req{};
        vk_.vkGetImageMemoryRequirements(device_, im.image, &req);
        auto type = memory_type(req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        if (!type) {
            destroy(im);
            return type.error();
        }
        VkMemoryAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = *type;
        VkResult r = vk_.vkAllocateMemory(device_, &ai, nullptr, &im.memory);
        if (r == VK_SUCCESS) r = vk_.vkBindImageMemory(device_, im.image, im.memory, 0);
        if (r == VK_SUCCESS) {
            VkImageViewCreateInfo vi{};
            vi.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
            vi.image = im.image;
            vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
            vi.format = format;
            vi.subresourceRange = {aspect, 0, levels, 0, 1};
            r = vk_.vkCreateImageView(device_, &vi, nullptr, &im.view);
        }
        if (r != VK_SUCCESS) {
            destroy(im);
            return vk_error("allocating an image", r);
        }
        return im;
    }

    void destroy(Buffer& b) {
        if (b.buffer) vk_.vkDestroyBuffer(device_, b.buffer, nullptr);
        if (b.memory) vk_.vkFreeMemory(device_, b.memory, nullptr);  // unmaps
        b = {};
    }
    void destroy(ImageRes& im) {
        if (im.view) vk_.vkDestroyImageView(device_, im.view, nullptr);
        if (im.image) vk_.vkDestroyImage(device_, im.image, nullptr);
        if (im.memory) vk_.vkFreeMemory(device_, im.memory, nullptr);
        im = {};
    }

    // ---- commands ---------------------------------------------------------------

    Result<bool> submit_and_wait(VkCommandBuffer cmd, VkFence fence) {
        VkSubmitInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmd;
        if (VkResult r = vk_.vkQueueSubmit(queue_, 1, &si, fence); r != VK_SUCCESS) return vk_error("vkQueueSubmit", r);
        VkResult r = vk_.vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
        vk_.vkResetFences(device_, 1, &fence);
        if (r != VK_SUCCESS) return vk_error("vkWaitForFences", r);
        return true;
    }

    // Records with `record` into the one-off command buffer, submits, waits.
    template <class F>
    Result<bool> once(F&& record) {
        VkCommandBufferBeginInfo begin{};
        begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        if (VkResult r = vk_.vkBeginCommandBuffer(once_cmd_, &begin); r != VK_SUCCESS) return vk_error("vkBeginCommandBuffer", r);
        record(once_cmd_);
        if (VkResult r = vk_.vkEndCommandBuffer(once_cmd_); r != VK_SUCCESS) return vk_error("vkEndCommandBuffer", r);
        return submit_and_wait(once_cmd_, once_fence_);
    }

    void host_read_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags stage, VkAccessFlags access) {
        VkBufferMemoryBarrier b{};
        b.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
        b.srcAccessMask = access;
        b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.buffer = buffer;
        b.size = VK_WHOLE_SIZE;
        vk_.vkCmdPipelineBarrier(cmd, stage, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &b, 0, nullptr);
    }

    void image_barrier(VkCommandBuffer cmd, VkImage image, std::uint32_t level, std::uint32_t count, VkImageLayout from,
                       VkImageLayout to, VkAccessFlags src_access, VkAccessFlags dst_access, VkPipelineStageFlags src,
                       VkPipelineStageFlags dst) {
        VkImageMemoryBarrier b{};
        b.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
        b.srcAccessMask = src_access;
        b.dstAccessMask = dst_access;
        b.oldLayout = from;
        b.newLayout = to;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = image;
        b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, level, count, 0, 1};
        vk_.vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, 0, nullptr, 1, &b);
    }

    // A frame begun and never ended: drop what it recorded.
    void abandon_frame() {
        vk_.vkCmdEndRenderPass(frame_cmd_);
        vk_.vkEndCommandBuffer(frame_cmd_);  // begin_frame's vkBeginCommandBuffer resets it
        recording_ = false;
    }

    void fail(const std::string& message) {
        if (deferred_.empty()) deferred_ = message;
    }

    // ---- textures ---------------------------------------------------------------

    // sRGB texels, mipmapped with linear filtering (glGenerateMipmap and
    // GL_LINEAR_MIPMAP_LINEAR), or nearest with no mipmaps (GL_NEAREST).
    Result<VulkanTexture> make_texture(int width, int height, const std::uint8_t* rgba, bool repeat, bool nearest) {
        if (width <= 0 || height <= 0 || !rgba) return error("Vulkan: a texture needs pixels and a positive size");
        std::uint32_t levels = 1;
        if (!nearest && can_mipmap_)
            while ((std::max(width, height) >> levels) > 0) ++levels;
        VulkanTexture t;
        auto im = create_image(width, height, kColorFormat,
                               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, 1,
                               levels, VK_IMAGE_ASPECT_COLOR_BIT);
        if (!im) return im.error();
        t.image = *im;
        const VkDeviceSize bytes = VkDeviceSize(width) * VkDeviceSize(height) * 4;
        auto staging = create_buffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
        if (!staging) {
            destroy(t.image);
            return staging.error();
        }
        std::memcpy(staging->mapped, rgba, bytes);
        const VkImage image = t.image.image;
        auto done = once([&](VkCommandBuffer cmd) {
            image_barrier(cmd, image, 0, levels, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                          VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
            VkBufferImageCopy copy{};
            copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            copy.imageExtent = {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), 1};
            vk_.vkCmdCopyBufferToImage(cmd, staging->buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
            int w = width, h = height;
            for (std::uint32_t level = 1; level < levels; ++level) {
                image_barrier(cmd, image, level - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                              VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                              VK_PIPELINE_STAGE_TRANSFER_BIT);
                const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
                VkImageBlit blit{};
                blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 0, 1};
                blit.srcOffsets[1] = {w, h, 1};
                blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
                blit.dstOffsets[1] = {nw, nh, 1};
                // sRGB texels are decoded, averaged linearly and encoded again.
                vk_.vkCmdBlitImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                                   &blit, VK_FILTER_LINEAR);
                w = nw;
                h = nh;
            }
            if (levels > 1)
                image_barrier(cmd, image, 0, levels - 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                              VK_ACCESS_TRANSFER_READ_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                              VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
            image_barrier(cmd, image, levels - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                          VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                          VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
        });
        destroy(staging.value());
        if (!done) {
            destroy(t.image);
            return done.error();
        }
        VkSamplerCreateInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
        si.magFilter = nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
        si.minFilter = nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
        si.mipmapMode = nearest ? VK_SAMPLER_MIPMAP_MODE_NEAREST : VK_SAMPLER_MIPMAP_MODE_LINEAR;
        const VkSamplerAddressMode wrap = repeat ? VK_SAMPLER_ADDRESS_MODE_REPEAT : VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        si.addressModeU = si.addressModeV = si.addressModeW = wrap;
        si.minLod = 0.0f;
        si.maxLod = nearest ? 0.0f : VK_LOD_CLAMP_NONE;  // GL_NEAREST samples the base level only
        if (VkResult r = vk_.vkCreateSampler(device_, &si, nullptr, &t.sampler); r != VK_SUCCESS) {
            destroy(t.image);
            return vk_error("vkCreateSampler", r);
        }
        return t;
    }

    // ---- frame targets ------------------------------------------------------------

    // As GL does: at most the device's maximum, and a count the device has
    // (GL allocates at least the samples asked for).
    int clamp_samples(int samples) const {
        const VkSampleCountFlags counts = limits_.framebufferColorSampleCounts & limits_.framebufferDepthSampleCounts;
        int max = 1;
        for (int s = 64; s > 1; s /= 2)
            if (counts & static_cast<VkSampleCountFlags>(s)) {
                max = s;
                break;
            }
        samples = std::max(1, std::min(samples, max));
        for (int s = samples; s <= max; ++s)
            if ((counts & static_cast<VkSampleCountFlags>(s)) && (s & (s - 1)) == 0) return s;
        return max;
    }

    Result<VkRenderPass> render_pass(int samples) {
        if (auto it = passes_.find(samples); it != passes_.end()) return it->second;
        const bool msaa = samples > 1;
        const auto count = static_cast<VkSampleCountFlagBits>(samples);
        VkAttachmentDescription a[3]{};
        // 0: colour (multisampled, or the only one)
        a[0].format = kColorFormat;
        a[0].samples = count;
        a[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        a[0].storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
        a[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        a[0].finalLayout = msaa ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        // 1: depth
        a[1] = a[0];
        a[1].format = kDepthFormat;
        a[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        // 2: the resolve target
        a[2] = a[0];
        a[2].samples = VK_SAMPLE_COUNT_1_BIT;
        a[2].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a[2].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a[2].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        VkAttachmentReference color{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkAttachmentReference depth{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        VkAttachmentReference resolve{2, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sub.colorAttachmentCount = 1;
        sub.pColorAttachments = &color;
        sub.pResolveAttachments = msaa ? &resolve : nullptr;
        sub.pDepthStencilAttachment = &depth;
        const VkPipelineStageFlags attachment_stages = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                                       VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
        VkSubpassDependency deps[2]{};
        // The previous frame's copy and attachment writes before this one's.
        deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
        deps[0].dstSubpass = 0;
        deps[0].srcStageMask = attachment_stages | VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[0].dstStageMask = attachment_stages;
        deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        // The resolved (or only) colour before end_frame copies it.
        deps[1].srcSubpass = 0;
        deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
        deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        VkRenderPassCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
        ci.attachmentCount = msaa ? 3 : 2;
        ci.pAttachments = a;
        ci.subpassCount = 1;
        ci.pSubpasses = &sub;
        ci.dependencyCount = 2;
        ci.pDependencies = deps;
        VkRenderPass pass = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkCreateRenderPass(device_, &ci, nullptr, &pass); r != VK_SUCCESS) return vk_error("vkCreateRenderPass", r);
        passes_[samples] = pass;
        return pass;
    }

    Result<bool> make_targets(int width, int height, int samples) {
        auto pass = render_pass(samples);
        if (!pass) return pass.error();
        Targets& t = targets_;
        t.pass = *pass;
        const auto where = [&] { return " (" + std::to_string(width) + "x" + std::to_string(height) + ", " + std::to_string(samples) + " samples)"; };
        if (samples > 1) {
            auto c = create_image(width, height, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
                                  samples, 1, VK_IMAGE_ASPECT_COLOR_BIT);
            if (!c) return error(c.error().message + where());
            t.msaa_color = *c;
        }
        auto d = create_image(width, height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, samples, 1,
                              VK_IMAGE_ASPECT_DEPTH_BIT);
        if (!d) return error(d.error().message + where());
        t.depth = *d;
        auto c = create_image(width, height, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, 1, 1,
                              VK_IMAGE_ASPECT_COLOR_BIT);
        if (!c) return error(c.error().message + where());
        t.color = *c;
        VkImageView views[3] = {samples > 1 ? t.msaa_color.view : t.color.view, t.depth.view, t.color.view};
        VkFramebufferCreateInfo fb{};
        fb.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
        fb.renderPass = t.pass;
        fb.attachmentCount = samples > 1 ? 3 : 2;
        fb.pAttachments = views;
        fb.width = static_cast<std::uint32_t>(width);
        fb.height = static_cast<std::uint32_t>(height);
        fb.layers = 1;
        if (VkResult r = vk_.vkCreateFramebuffer(device_, &fb, nullptr, &t.framebuffer); r != VK_SUCCESS) {
            t.framebuffer = VK_NULL_HANDLE;
            return error(vk_error("vkCreateFramebuffer", r).message + where());
        }
        auto rb = create_buffer(VkDeviceSize(width) * VkDeviceSize(height) * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
        if (!rb) return rb.error();
        t.readback = *rb;
        t.width = width;
        t.height = height;
        t.samples = samples;
        return true;
    }

    void release_targets() {
        Targets& t = targets_;
        if (t.framebuffer) vk_.vkDestroyFramebuffer(device_, t.framebuffer, nullptr);
        destroy(t.msaa_color);
        destroy(t.depth);
        destroy(t.color);
        destroy(t.readback);
        t = {};  // the render pass stays cached in passes_
    }

    // ---- per-draw state ---------------------------------------------------------

    // Bytes in the frame's stream: (chunk, offset). Chunks stay allocated and
    // are reused from the start each frame (the previous frame has finished).
    Result<std::pair<std::size_t, VkDeviceSize>> stream_alloc(VkDeviceSize size, VkDeviceSize align) {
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
            auto chunk = create_buffer(std::max(kStreamChunk, size), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
            if (!chunk) return chunk.error();
            chunks_.push_back(*chunk);
        }
    }

    Result<VkDescriptorSet> descriptor_set(std::size_t chunk, TextureId texture) {
        const auto key = std::pair{chunk, texture};
        if (auto it = sets_.find(key); it != sets_.end()) return it->second;
        if (pools_.empty() || sets_in_pool_ == kSetsPerPool) {
            VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, kSetsPerPool},
                                             {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kSetsPerPool}};
            VkDescriptorPoolCreateInfo ci{};
            ci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
            ci.maxSets = kSetsPerPool;
            ci.poolSizeCount = 2;
            ci.pPoolSizes = sizes;
            VkDescriptorPool pool = VK_NULL_HANDLE;
            if (VkResult r = vk_.vkCreateDescriptorPool(device_, &ci, nullptr, &pool); r != VK_SUCCESS) return vk_error("vkCreateDescriptorPool", r);
            pools_.push_back(pool);
            sets_in_pool_ = 0;
        }
        VkDescriptorSetAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        ai.descriptorPool = pools_.back();
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = &set_layout_;
        VkDescriptorSet set = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkAllocateDescriptorSets(device_, &ai, &set); r != VK_SUCCESS) return vk_error("vkAllocateDescriptorSets", r);
        ++sets_in_pool_;
        const VulkanTexture& t = texture >= 0 ? textures_.at(texture) : white_;
        VkDescriptorBufferInfo ubo{chunks_[chunk].buffer, 0, sizeof(DrawUniforms)};
        VkDescriptorImageInfo image{t.sampler, t.image.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkWriteDescriptorSet writes[2]{};
        for (auto& w : writes) {
            w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w.dstSet = set;
            w.descriptorCount = 1;
        }
        writes[0].dstBinding = 0;
        writes[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
        writes[0].pBufferInfo = &ubo;
        writes[1].dstBinding = 1;
        writes[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        writes[1].pImageInfo = &image;
        vk_.vkUpdateDescriptorSets(device_, 2, writes, 0, nullptr);
        sets_[key] = set;
        return set;
    }

    // The pipeline for this program and state at the frame's sample count,
    // its uniforms in the stream and the descriptor set that points there.
    bool bind(Program program, const DrawState& s, const DrawUniforms& u, TextureId texture) {
        auto p = pipeline(program, s, targets_.samples);
        if (!p) return fail(p.error().message), false;
        if (*p != bound_pipeline_) {
            vk_.vkCmdBindPipeline(frame_cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, *p);
            bound_pipeline_ = *p;
        }
        auto at = stream_alloc(sizeof u, std::max<VkDeviceSize>(limits_.minUniformBufferOffsetAlignment, 16));
        if (!at) return fail(at.error().message), false;
        std::memcpy(chunks_[at->first].mapped + at->second, &u, sizeof u);
        auto set = descriptor_set(at->first, texture);
        if (!set) return fail(set.error().message), false;
        const auto offset = static_cast<std::uint32_t>(at->second);
        vk_.vkCmdBindDescriptorSets(frame_cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &*set, 1, &offset);
        return true;
    }

    Result<VkPipeline> pipeline(Program program, const DrawState& s, int samples) {
        const std::uint32_t key = static_cast<std::uint32_t>(program) | (s.depth_test ? 4u : 0u) | (s.depth_write ? 8u : 0u) |
                                  (s.cull_back_faces ? 16u : 0u) | (s.blend ? 32u : 0u) | (static_cast<std::uint32_t>(samples) << 8);
        if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second;
        auto pass = render_pass(samples);
        if (!pass) return pass.error();
        const bool mesh = program == Program::Mesh;

        VkPipelineShaderStageCreateInfo stages[2]{};
        for (auto& st : stages) {
            st.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
            st.pName = "main";
        }
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = mesh ? mesh_vs_ : overlay_vs_;
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = mesh ? mesh_fs_ : overlay_fs_;

        VkVertexInputBindingDescription binding{0, mesh ? std::uint32_t{sizeof(MeshVertex)} : std::uint32_t{sizeof(LineVertex)},
                                                VK_VERTEX_INPUT_RATE_VERTEX};
        const VkVertexInputAttributeDescription mesh_attributes[4] = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)},
            {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(MeshVertex, color)},
            {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, texcoord)}};
        const VkVertexInputAttributeDescription line_attributes[2] = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(LineVertex, position)},
            {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(LineVertex, color)}};
        VkPipelineVertexInputStateCreateInfo vi{};
        vi.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = mesh ? 4 : 2;
        vi.pVertexAttributeDescriptions = mesh ? mesh_attributes : line_attributes;

        VkPipelineInputAssemblyStateCreateInfo ia{};
        ia.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
        ia.topology = program == Program::Lines ? VK_PRIMITIVE_TOPOLOGY_LINE_LIST : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

        VkPipelineViewportStateCreateInfo vp{};
        vp.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
        vp.viewportCount = 1;
        vp.scissorCount = 1;

        VkPipelineRasterizationStateCreateInfo rs{};
        rs.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = s.cull_back_faces ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // see the top of this file
        rs.lineWidth = 1.0f;

        VkPipelineMultisampleStateCreateInfo ms{};
        ms.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
        ms.rasterizationSamples = static_cast<VkSampleCountFlagBits>(samples);

        VkPipelineDepthStencilStateCreateInfo ds{};
        ds.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
        ds.depthTestEnable = s.depth_test ? VK_TRUE : VK_FALSE;
        // Like GL, no depth writes without the depth test.
        ds.depthWriteEnable = s.depth_test && s.depth_write ? VK_TRUE : VK_FALSE;
        ds.depthCompareOp = VK_COMPARE_OP_LESS;
        ds.maxDepthBounds = 1.0f;

        VkPipelineColorBlendAttachmentState blend{};
        blend.blendEnable = s.blend ? VK_TRUE : VK_FALSE;
        blend.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
        blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        blend.colorBlendOp = VK_BLEND_OP_ADD;
        blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        blend.alphaBlendOp = VK_BLEND_OP_ADD;
        blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
        VkPipelineColorBlendStateCreateInfo cb{};
        cb.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
        cb.attachmentCount = 1;
        cb.pAttachments = &blend;

        const VkDynamicState dynamic[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
        VkPipelineDynamicStateCreateInfo dy{};
        dy.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO;
        dy.dynamicStateCount = 2;
        dy.pDynamicStates = dynamic;

        VkGraphicsPipelineCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
        ci.stageCount = 2;
        ci.pStages = stages;
        ci.pVertexInputState = &vi;
        ci.pInputAssemblyState = &ia;
        ci.pViewportState = &vp;
        ci.pRasterizationState = &rs;
        ci.pMultisampleState = &ms;
        ci.pDepthStencilState = &ds;
        ci.pColorBlendState = &cb;
        ci.pDynamicState = &dy;
        ci.layout = layout_;
        ci.renderPass = *pass;
        VkPipeline p = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &p); r != VK_SUCCESS)
            return vk_error("vkCreateGraphicsPipelines", r);
        pipelines_[key] = p;
        return p;
    }

    // ---- state ------------------------------------------------------------------

    Vk vk_;
    std::unique_ptr<Messages> messages_;  // outlives the instance (destroyed after it)
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkPhysicalDeviceLimits limits_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    VkDevice device_ = VK_NULL_HANDLE;
    bool device_loaded_ = false;  // every device-level entry point is there
    VkQueue queue_ = VK_NULL_HANDLE;
    DeviceInfo info_;
    bool can_mipmap_ = false;

    VkCommandPool command_pool_ = VK_NULL_HANDLE;
    VkCommandBuffer frame_cmd_ = VK_NULL_HANDLE, once_cmd_ = VK_NULL_HANDLE;
    VkFence frame_fence_ = VK_NULL_HANDLE, once_fence_ = VK_NULL_HANDLE;

    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkShaderModule mesh_vs_ = VK_NULL_HANDLE, mesh_fs_ = VK_NULL_HANDLE, overlay_vs_ = VK_NULL_HANDLE, overlay_fs_ = VK_NULL_HANDLE;
    std::map<int, VkRenderPass> passes_;
    std::map<std::uint32_t, VkPipeline> pipelines_;
    std::vector<VkDescriptorPool> pools_;
    std::uint32_t sets_in_pool_ = 0;
    std::map<std::pair<std::size_t, TextureId>, VkDescriptorSet> sets_;
    VulkanTexture white_;

    VkDescriptorSetLayout capture_set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout capture_layout_ = VK_NULL_HANDLE;
    VkShaderModule capture_vs_ = VK_NULL_HANDLE;
    VkRenderPass capture_pass_ = VK_NULL_HANDLE;
    VkFramebuffer capture_framebuffer_ = VK_NULL_HANDLE;
    VkPipeline capture_pipeline_ = VK_NULL_HANDLE;
    VkDescriptorSet capture_set_ = VK_NULL_HANDLE;
    Buffer capture_ubo_;

    Targets targets_;
    bool recording_ = false, viewport_empty_ = false;
    VkPipeline bound_pipeline_ = VK_NULL_HANDLE;
    std::string deferred_;  // the first error inside a frame, returned by end_frame
    std::vector<Buffer> chunks_;
    std::size_t stream_chunk_ = 0;
    VkDeviceSize stream_offset_ = 0;
    std::uint64_t epoch_ = 0;

    int next_id_ = 1;
    std::map<MeshId, VulkanMesh> meshes_;
    std::map<GeometryId, VulkanGeometry> geometry_;
    std::map<TextureId, VulkanTexture> textures_;
};

}  // namespace

Result<std::unique_ptr<Device>> create_vulkan_headless(const VulkanOptions& options) { return VulkanDevice::create(options); }

std::vector<std::string> vulkan_validation_messages(const Device& device) {
    if (const auto* vk = dynamic_cast<const VulkanDevice*>(&device)) return vk->messages();
    return {};
}

}  // namespace attitude::render

namespace attitude::render {
Result<std::unique_ptr<Device>> create_vulkan_window(GLFWwindow*, const VulkanOptions&, bool) {
    return error("Vulkan windows are not built yet");
}
}  // namespace attitude::render
