// The Vulkan 1.1 backend, headless or in a GLFW window: the loader
// (libvulkan.so.1) opened with dlopen and every entry point fetched through
// vkGetInstanceProcAddr and vkGetDeviceProcAddr, so that a machine without
// Vulkan gets a message instead of a loader error. Frames are drawn into a
// multisampled sRGB colour target with a D32 depth target, resolved by the
// render pass, copied to a host-visible buffer and read back. It mirrors
// gl_device.cpp draw for draw, the viewer's panels (draw_ui) included.
//
// The window device (create_vulkan_window) draws into exactly the same
// targets, so a window frame is a headless frame. At end_frame it acquires a
// swapchain image, blits the resolved frame into it (scaled, filtered, when
// the sizes differ), submits waiting on the acquire and signalling the
// image's own semaphore, and presents. A resized window (or the driver's
// SUBOPTIMAL / OUT_OF_DATE) gets a new swapchain; a window with no area
// (minimised) skips the present. Pixels come back only after request_capture.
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
// After vulkan.h: GLFW then declares glfwCreateWindowSurface.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include "render/depth_rects.hpp"
#include "render/device.hpp"
#include "render/frame_checks.hpp"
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

// The window device's extras: VK_KHR_surface (instance) and VK_KHR_swapchain
// (device), loaded only when there is a window.
#define ATTITUDE_VK_SURFACE(X)                      \
    X(vkDestroySurfaceKHR)                          \
    X(vkGetPhysicalDeviceSurfaceSupportKHR)         \
    X(vkGetPhysicalDeviceSurfaceCapabilitiesKHR)    \
    X(vkGetPhysicalDeviceSurfaceFormatsKHR)         \
    X(vkGetPhysicalDeviceSurfacePresentModesKHR)

#define ATTITUDE_VK_SWAPCHAIN(X)   \
    X(vkCreateSwapchainKHR)        \
    X(vkDestroySwapchainKHR)       \
    X(vkGetSwapchainImagesKHR)     \
    X(vkAcquireNextImageKHR)       \
    X(vkQueuePresentKHR)           \
    X(vkCreateSemaphore)           \
    X(vkDestroySemaphore)

struct Vk {
    PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
#define ATTITUDE_VK_DECLARE(name) PFN_##name name = nullptr;
    ATTITUDE_VK_GLOBAL(ATTITUDE_VK_DECLARE)
    ATTITUDE_VK_INSTANCE(ATTITUDE_VK_DECLARE)
    ATTITUDE_VK_DEVICE(ATTITUDE_VK_DECLARE)
    ATTITUDE_VK_SURFACE(ATTITUDE_VK_DECLARE)
    ATTITUDE_VK_SWAPCHAIN(ATTITUDE_VK_DECLARE)
#undef ATTITUDE_VK_DECLARE
    PFN_vkCreateDebugUtilsMessengerEXT vkCreateDebugUtilsMessengerEXT = nullptr;
    PFN_vkDestroyDebugUtilsMessengerEXT vkDestroyDebugUtilsMessengerEXT = nullptr;
};

// The loader stays open for the life of the process (as libEGL does in
// gl_context_egl.cpp): layers may register exit handlers.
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
        case VK_SUBOPTIMAL_KHR: return "VK_SUBOPTIMAL_KHR";
        case VK_ERROR_OUT_OF_DATE_KHR: return "VK_ERROR_OUT_OF_DATE_KHR";
        case VK_ERROR_SURFACE_LOST_KHR: return "VK_ERROR_SURFACE_LOST_KHR";
        case VK_ERROR_NATIVE_WINDOW_IN_USE_KHR: return "VK_ERROR_NATIVE_WINDOW_IN_USE_KHR";
        default: return "VkResult " + std::to_string(static_cast<int>(r));
    }
}

// The formats a window's surface is likely to offer, by name; others by number.
std::string format_name(VkFormat f) {
    switch (f) {
        case VK_FORMAT_B8G8R8A8_SRGB: return "B8G8R8A8_SRGB";
        case VK_FORMAT_B8G8R8A8_UNORM: return "B8G8R8A8_UNORM";
        case VK_FORMAT_R8G8B8A8_SRGB: return "R8G8B8A8_SRGB";
        case VK_FORMAT_R8G8B8A8_UNORM: return "R8G8B8A8_UNORM";
        case VK_FORMAT_A8B8G8R8_SRGB_PACK32: return "A8B8G8R8_SRGB_PACK32";
        case VK_FORMAT_A8B8G8R8_UNORM_PACK32: return "A8B8G8R8_UNORM_PACK32";
        case VK_FORMAT_A2R10G10B10_UNORM_PACK32: return "A2R10G10B10_UNORM_PACK32";
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32: return "A2B10G10R10_UNORM_PACK32";
        case VK_FORMAT_R16G16B16A16_SFLOAT: return "R16G16B16A16_SFLOAT";
        case VK_FORMAT_R5G6B5_UNORM_PACK16: return "R5G6B5_UNORM_PACK16";
        case VK_FORMAT_B5G6R5_UNORM_PACK16: return "B5G6R5_UNORM_PACK16";
        default: return "VkFormat " + std::to_string(static_cast<int>(f));
    }
}

// What to try when the window's swapchain cannot be made or used.
constexpr const char* kSwapchainAdvice = " (try another device with --vk-device, or --backend gl)";


Error vk_error(const char* call, VkResult r) { return error(std::string("Vulkan: ") + call + " failed (" + result_name(r) + ")"); }

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string version_string(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

// The driver manifests (*.json) in the loader's search path.
std::vector<std::filesystem::path> driver_manifests() {
    std::vector<std::filesystem::path> dirs, found;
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
            if (e.path().extension() == ".json") found.push_back(e.path());
    }
    return found;
}

// What the loader had to go on, for the "no device" message: the driver
// manifests in its search path, and any environment override.
std::string installed_drivers() {
    std::set<std::string> found;
    for (const auto& m : driver_manifests()) found.insert(m.filename().string());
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
    VkFramebuffer resolve_framebuffer = VK_NULL_HANDLE;  // with several samples: color, for the resolve pass
    VkRenderPass pass = VK_NULL_HANDLE;
    Buffer readback;
};

enum class Program { Mesh = 0, Lines = 1, Triangles = 2, Ui = 3 };

// The window's swapchain. Its images are written by a blit from the frame's
// resolved target only; each has its own "blit done" semaphore, since an
// image is acquired again only after its last present has consumed it.
struct Swapchain {
    VkSwapchainKHR swapchain = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{0, 0};
    std::vector<VkImage> images;
    std::vector<VkSemaphore> blitted;
};

// A swapchain replaced (or dropped while minimised) with its semaphores,
// waiting to be destroyed. vkDeviceWaitIdle and the frame fence cover the
// queue's batches, not vkQueuePresentKHR's wait on a `blitted` semaphore, so
// those may still be in use right after the swap. Once a later present has
// gone through and its frame's fence has signalled twice more, the old
// presents are long done (the presentation engine consumes presents in
// order); destroying them then is what the Vulkan samples do without
// VK_EXT_swapchain_maintenance1's present fences.
struct RetiredSwapchain {
    Swapchain swapchain;
    std::uint64_t free_after = 0;  // the present count at which it may go
};
constexpr std::uint64_t kPresentsBeforeFreeing = 2;

// How long end_frame waits for a swapchain image: a hidden window's FIFO
// surface may never give one (Wayland), and then the present is skipped.
constexpr std::uint64_t kAcquireTimeoutNs = 1'000'000'000;

class VulkanDevice : public Device {
public:
    // Headless when window is null; else the window device, which presents
    // every frame to `window` (opened with GLFW_NO_API).
    static Result<std::unique_ptr<Device>> create(const VulkanOptions& options, GLFWwindow* window = nullptr, bool vsync = true) {
        auto gipa = open_loader();
        if (!gipa) return gipa.error();
        const auto make = [&]() -> Result<std::unique_ptr<Device>> {
            auto d = std::unique_ptr<VulkanDevice>(new VulkanDevice());
            d->vk_.vkGetInstanceProcAddr = gipa->get_instance_proc_addr;
            d->window_ = window;
            d->vsync_ = vsync;
            auto ok = d->init(options);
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
        const bool user_drivers = std::getenv("VK_DRIVER_FILES") || std::getenv("VK_ICD_FILENAMES") || std::getenv("VK_ADD_DRIVER_FILES");
        if (window || !options.device_name.empty() || user_drivers) return make();
        std::string lavapipe;
        for (const auto& m : driver_manifests())
            if (m.filename().string().starts_with("lvp_icd")) lavapipe += (lavapipe.empty() ? "" : ":") + m.string();
        if (lavapipe.empty()) return make();
        setenv("VK_DRIVER_FILES", lavapipe.c_str(), 1);
        auto restricted = make();
        unsetenv("VK_DRIVER_FILES");
        if (restricted) return restricted;
        return make();
    }

    ~VulkanDevice() override {
        const std::size_t reported_before_teardown = messages().size();
        if (device_ && !device_loaded_ && vk_.vkDestroyDevice) vk_.vkDestroyDevice(device_, nullptr);
        if (device_ && device_loaded_) {
            vk_.vkDeviceWaitIdle(device_);
            for (auto& release : retired_objects_) release();
            retired_objects_.clear();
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
            // At teardown there is no later present to wait for: after the
            // idle wait the swapchains go with the device.
            for (auto& r : retired_) release_swapchain(r.swapchain);
            retired_.clear();
            release_swapchain(swapchain_);
            if (acquired_) vk_.vkDestroySemaphore(device_, acquired_, nullptr);
            for (auto& c : chunks_) destroy(c);
            destroy(capture_ubo_);
            for (auto& [key, p] : pipelines_) vk_.vkDestroyPipeline(device_, p, nullptr);
            for (auto& [samples, p] : passes_) vk_.vkDestroyRenderPass(device_, p, nullptr);
            if (capture_pipeline_) vk_.vkDestroyPipeline(device_, capture_pipeline_, nullptr);
            if (capture_framebuffer_) vk_.vkDestroyFramebuffer(device_, capture_framebuffer_, nullptr);
            if (capture_pass_) vk_.vkDestroyRenderPass(device_, capture_pass_, nullptr);
            if (resolve_pipeline_) vk_.vkDestroyPipeline(device_, resolve_pipeline_, nullptr);
            if (resolve_pass_) vk_.vkDestroyRenderPass(device_, resolve_pass_, nullptr);
            if (resolve_layout_) vk_.vkDestroyPipelineLayout(device_, resolve_layout_, nullptr);
            if (resolve_set_layout_) vk_.vkDestroyDescriptorSetLayout(device_, resolve_set_layout_, nullptr);
            for (VkShaderModule m : {mesh_vs_, mesh_fs_, overlay_vs_, overlay_fs_, ui_vs_, ui_fs_, capture_vs_, resolve_vs_, resolve_fs_})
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
        // The surface after the swapchain and the device, before the instance.
        if (surface_) vk_.vkDestroySurfaceKHR(instance_, surface_, nullptr);
        if (messenger_) vk_.vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
        if (instance_) vk_.vkDestroyInstance(instance_, nullptr);
        // What the layer says while the device goes (objects left alive) has
        // no one left to read it from vulkan_validation_messages: say it here.
        const std::lock_guard lock(messages_->mutex);
        for (std::size_t i = reported_before_teardown; i < messages_->list.size(); ++i)
            std::fprintf(stderr, "attitude: Vulkan validation at shutdown: %s\n", messages_->list[i].c_str());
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

    // Out of the maps at once (a later draw cannot name them); their Vulkan
    // objects once no frame can read them (retire).
    void destroy_mesh(MeshId id) override {
        auto node = meshes_.extract(id);
        if (node.empty()) return;
        retire([this, m = node.mapped()]() mutable {
            destroy(m.vertices);
            destroy(m.indices);
        });
    }

    void destroy_texture(TextureId id) override {
        auto node = textures_.extract(id);
        if (node.empty()) return;
        // Its descriptor sets stay in their pools until the device goes; ids
        // are never reused, so none is looked up again.
        std::erase_if(sets_, [id](const auto& entry) { return entry.first.second == id; });
        retire([this, t = node.mapped()]() mutable {
            destroy(t.image);
            vk_.vkDestroySampler(device_, t.sampler, nullptr);
        });
    }

    void destroy_geometry(GeometryId id) override { geometry_.erase(id); }  // its copies live in the frame's stream

    LiveObjects live_objects() const override { return {meshes_.size(), textures_.size(), geometry_.size()}; }

    Result<TextureId> create_texture(const TextureDesc& desc) override {
        auto t = make_texture(desc);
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
        release_retired();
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
        const auto lo = static_cast<double>(limits_.viewportBoundsRange[0]), hi = static_cast<double>(limits_.viewportBoundsRange[1]);
        const auto [vx, vw] = fit(r.x, r.width, limits_.maxViewportDimensions[0], lo, hi);
        const auto [vy, vh] = fit(r.y, r.height, limits_.maxViewportDimensions[1], lo, hi);
        VkViewport vp{vx, vy, vw, vh, 0.0f, 1.0f};
        vk_.vkCmdSetViewport(frame_cmd_, 0, 1, &vp);
        const PixelBox box = clamped_to_frame(r, targets_.width, targets_.height);
        const int x0 = box.x0, y0 = box.y0, x1 = box.x1, y1 = box.y1;
        VkRect2D scissor{{x0, y0}, {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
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
        if (s.depth_test && s.depth_write) depth_written_.wrote_depth();
        DrawUniforms gu = u;
        gu.flags[2] = kClipYSign;
        if (!bind(g.topology == Topology::Lines ? Program::Lines : Program::Triangles, s, gu, -1)) return;
        vk_.vkCmdBindVertexBuffers(frame_cmd_, 0, 1, &chunks_[g.chunk].buffer, &g.offset);
        vk_.vkCmdDraw(frame_cmd_, static_cast<std::uint32_t>(g.vertices.size()), 1, 0, 0);
    }

    void draw_ui(const UiDrawList& ui) override {
        if (!recording_ || ui.commands.empty() || ui.vertices.empty() || ui.indices.empty()) return;
        // A command whose indices or vertices lie past the lists is skipped
        // (render/frame_checks.hpp); the others still draw. An unknown
        // texture draws colour only, as -1 does.
        const VkDeviceSize vbytes = ui.vertices.size() * sizeof(UiVertex), ibytes = ui.indices.size() * sizeof(std::uint32_t);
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
        vk_.vkCmdBindVertexBuffers(frame_cmd_, 0, 1, &chunks_[vat->first].buffer, &vat->second);
        vk_.vkCmdBindIndexBuffer(frame_cmd_, chunks_[iat->first].buffer, iat->second, VK_INDEX_TYPE_UINT32);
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
            VkRect2D scissor{{x0, y0}, {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
            vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &scissor);
            vk_.vkCmdDrawIndexed(frame_cmd_, c.index_count, 1, c.first_index, static_cast<std::int32_t>(c.vertex_offset), 0);
        }
        VkRect2D all{{0, 0}, {static_cast<std::uint32_t>(targets_.width), static_cast<std::uint32_t>(targets_.height)}};
        vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &all);
        depth_written_.set_scissor({0, 0, targets_.width, targets_.height});
    }

    void request_capture() override { capture_requested_ = true; }

    Result<Image> end_frame() override {
        if (!recording_) return error("Vulkan: end_frame without begin_frame");
        recording_ = false;
        vk_.vkCmdEndRenderPass(frame_cmd_);
        if (targets_.samples > 1) record_resolve();
        // Headless frames are always read back; window frames when asked.
        const bool read_back = !window_ || capture_requested_;
        capture_requested_ = false;
        if (read_back) {
            // The render pass left the single-sampled image in TRANSFER_SRC.
            VkBufferImageCopy copy{};
            copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            copy.imageExtent = {static_cast<std::uint32_t>(targets_.width), static_cast<std::uint32_t>(targets_.height), 1};
            vk_.vkCmdCopyImageToBuffer(frame_cmd_, targets_.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                       targets_.readback.buffer, 1, &copy);
            host_read_barrier(frame_cmd_, targets_.readback.buffer, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
        }
        std::optional<std::uint32_t> shown;  // the swapchain image this frame goes to
        if (window_) {
            auto acquired = acquire_and_blit();
            if (!acquired) {
                abandon_commands();
                return acquired.error();
            }
            shown = *acquired;
        }
        if (VkResult r = vk_.vkEndCommandBuffer(frame_cmd_); r != VK_SUCCESS) {
            if (shown) forget_acquire();
            return vk_error("vkEndCommandBuffer", r);
        }
        if (shown) {
            if (auto ok = submit_and_present(*shown); !ok) return ok.error();
        } else if (auto ok = submit_and_wait(frame_cmd_, frame_fence_); !ok) {
            return ok.error();
        }
        if (!deferred_.empty()) return error(deferred_);
        if (!read_back) return Image{};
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
        std::vector<const char*> extensions;
        if (window_) {
            // VK_KHR_surface and the platform's surface extension (xcb, xlib, wayland).
            std::uint32_t n = 0;
            const char** names = glfwGetRequiredInstanceExtensions(&n);
            if (!names || n == 0)
                return error("Vulkan: GLFW cannot make Vulkan surfaces here (no surface extensions: install libvulkan1 "
                             "and mesa-vulkan-drivers, or try --backend gl)");
            extensions.assign(names, names + n);
        }
        if (validation) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        ci.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
        ci.ppEnabledExtensionNames = extensions.data();
        // Also catches what instance creation and destruction report.
        VkDebugUtilsMessengerCreateInfoEXT mi = messenger_info(messages_.get());
        if (validation) {
            ci.enabledLayerCount = 1;
            ci.ppEnabledLayerNames = &layer;
            ci.pNext = &mi;
        }
        if (VkResult r = vk_.vkCreateInstance(&ci, nullptr, &instance_); r != VK_SUCCESS) {
            instance_ = VK_NULL_HANDLE;
            if (r == VK_ERROR_INCOMPATIBLE_DRIVER) return no_device();
            if (r == VK_ERROR_EXTENSION_NOT_PRESENT) {
                std::string names;
                for (const char* e : extensions) names += std::string(names.empty() ? "" : ", ") + e;
                return error("Vulkan: the loader lacks an instance extension among " + names +
                             " (install libvulkan1 and mesa-vulkan-drivers, or try --backend gl)");
            }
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

        if (window_) {
#define ATTITUDE_VK_LOAD_SURFACE(name) \
    vk_.name = reinterpret_cast<PFN_##name>(vk_.vkGetInstanceProcAddr(instance_, #name)); \
    if (!vk_.name) return error("Vulkan: the loader lacks " #name);
            ATTITUDE_VK_SURFACE(ATTITUDE_VK_LOAD_SURFACE)
#undef ATTITUDE_VK_LOAD_SURFACE
            if (VkResult r = glfwCreateWindowSurface(instance_, window_, nullptr, &surface_); r != VK_SUCCESS) {
                surface_ = VK_NULL_HANDLE;
                std::string m = "Vulkan: cannot make a surface for the window (" + result_name(r) + ")";
                if (r == VK_ERROR_NATIVE_WINDOW_IN_USE_KHR) m += ": it was opened for OpenGL; open it with Backend::Vulkan";
                return error(m);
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
        // A window device says how its device was chosen (a GPU may win over lavapipe).
        const std::string how = options.device_name.empty() ? "the first device that presents to it"
                                                            : "device '" + options.device_name + "' as asked";
        info_.context = window_ ? "GLFW window, " + how + (validation ? ", validation on" : "")
                        : validation ? "headless, validation on"
                                     : "headless";

        std::uint32_t nq = 0;
        vk_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, nullptr);
        std::vector<VkQueueFamilyProperties> families(nq);
        vk_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, families.data());
        // One queue draws, copies and (with a window) presents.
        const auto presents = [&](std::uint32_t i) {
            VkBool32 ok = VK_FALSE;
            return !window_ || (vk_.vkGetPhysicalDeviceSurfaceSupportKHR(physical_, i, surface_, &ok) == VK_SUCCESS && ok);
        };
        std::uint32_t family = nq;
        bool draws = false;
        for (std::uint32_t i = 0; i < nq && family == nq; ++i)
            if (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
                draws = true;
                if (presents(i)) family = i;
            }
        if (!draws) return error("Vulkan: " + info_.renderer + " has no graphics queue");
        if (family == nq)
            return error("Vulkan: " + info_.renderer + " cannot present to this window (no graphics queue family supports "
                         "the surface); devices: " + device_names() + " (choose one by name, or try --backend gl)");

        const char* swapchain_ext = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
        if (window_) {
            std::uint32_t n = 0;
            vk_.vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, nullptr);
            std::vector<VkExtensionProperties> exts(n);
            vk_.vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, exts.data());
            if (std::none_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, swapchain_ext) == 0; }))
                return error("Vulkan: " + info_.renderer + " lacks VK_KHR_swapchain and cannot show a window; devices: " + device_names());
        }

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
        if (window_) {
            di.enabledExtensionCount = 1;
            di.ppEnabledExtensionNames = &swapchain_ext;
        }
        if (VkResult r = vk_.vkCreateDevice(physical_, &di, nullptr, &device_); r != VK_SUCCESS) {
            device_ = VK_NULL_HANDLE;
            return vk_error("vkCreateDevice", r);
        }
#define ATTITUDE_VK_LOAD_DEVICE(name) \
    vk_.name = reinterpret_cast<PFN_##name>(vk_.vkGetDeviceProcAddr(device_, #name)); \
    if (!vk_.name) return error("Vulkan: the driver lacks " #name);
        ATTITUDE_VK_DEVICE(ATTITUDE_VK_LOAD_DEVICE)
        if (window_) {
            ATTITUDE_VK_SWAPCHAIN(ATTITUDE_VK_LOAD_DEVICE)
        }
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
        can_blit_linear_ = (srgb.optimalTilingFeatures & (VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT)) ==
                           (VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
        if (window_ && !(srgb.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT))
            return error("Vulkan: " + info_.renderer + " cannot blit from R8G8B8A8_SRGB, so cannot show frames in a window");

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
                                    std::pair{"overlay.vert", &overlay_vs_}, std::pair{"overlay.frag", &overlay_fs_},
                                    std::pair{"ui.vert", &ui_vs_}, std::pair{"ui.frag", &ui_fs_}}) {
            auto m = shader_module(name);
            if (!m) return m.error();
            *module = *m;
        }
        // Untextured parts still bind something at binding 1.
        const std::uint8_t white[4] = {255, 255, 255, 255};
        auto w = make_texture({1, 1, white, Wrap::ClampToEdge, Wrap::ClampToEdge, true});
        if (!w) return w.error();
        white_ = *w;
        if (auto ok = init_resolve(); !ok) return ok.error();

        if (enabled.vertexPipelineStoresAndAtomics) {
            auto ok = init_capture();
            if (!ok) return ok.error();
        }
        if (window_) {
            VkSemaphoreCreateInfo si{};
            si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
            if (VkResult r = vk_.vkCreateSemaphore(device_, &si, nullptr, &acquired_); r != VK_SUCCESS) {
                acquired_ = VK_NULL_HANDLE;
                return vk_error("vkCreateSemaphore", r);
            }
            auto ok = remake_swapchain();
            if (!ok) return ok.error();
        }
        return true;
    }

    std::string device_names() {
        std::uint32_t n = 0;
        vk_.vkEnumeratePhysicalDevices(instance_, &n, nullptr);
        std::vector<VkPhysicalDevice> devices(n);
        if (n) vk_.vkEnumeratePhysicalDevices(instance_, &n, devices.data());
        std::string names;
        for (std::uint32_t i = 0; i < n; ++i) {
            VkPhysicalDeviceProperties p{};
            vk_.vkGetPhysicalDeviceProperties(devices[i], &p);
            names += std::string(names.empty() ? "" : ", ") + "'" + p.deviceName + "'";
        }
        return names.empty() ? "none" : names;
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
        if (window_) {
            // A window: the first device that can show it (a graphics queue
            // that presents to the surface, and VK_KHR_swapchain), GPUs
            // before CPU devices: a desktop user wants the GPU.
            std::vector<std::size_t> order;
            for (bool cpu : {false, true})
                for (std::size_t i = 0; i < devices.size(); ++i)
                    if ((props[i].deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) == cpu) order.push_back(i);
            for (std::size_t i : order)
                if (can_show_window(devices[i])) return devices[i];
            return error("Vulkan: no device can present to this window; devices: " + device_names() +
                         " (install mesa-vulkan-drivers, or try --backend gl)");
        }
        // Lavapipe, the CPU device, by default: the same pixels on every machine.
        for (std::size_t i = 0; i < devices.size(); ++i)
            if (props[i].deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU || lower(props[i].deviceName).find("llvmpipe") != std::string::npos)
                return devices[i];
        return devices.front();
    }

    // Whether a device has a graphics queue family that presents to the
    // window's surface, and the swapchain extension.
    bool can_show_window(VkPhysicalDevice device) {
        std::uint32_t n = 0;
        vk_.vkEnumerateDeviceExtensionProperties(device, nullptr, &n, nullptr);
        std::vector<VkExtensionProperties> exts(n);
        if (n) vk_.vkEnumerateDeviceExtensionProperties(device, nullptr, &n, exts.data());
        exts.resize(n);
        if (std::none_of(exts.begin(), exts.end(),
                         [](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, VK_KHR_SWAPCHAIN_EXTENSION_NAME) == 0; }))
            return false;
        std::uint32_t nq = 0;
        vk_.vkGetPhysicalDeviceQueueFamilyProperties(device, &nq, nullptr);
        std::vector<VkQueueFamilyProperties> families(nq);
        vk_.vkGetPhysicalDeviceQueueFamilyProperties(device, &nq, families.data());
        for (std::uint32_t i = 0; i < nq; ++i) {
            VkBool32 ok = VK_FALSE;
            if ((families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) &&
                vk_.vkGetPhysicalDeviceSurfaceSupportKHR(device, i, surface_, &ok) == VK_SUCCESS && ok)
                return true;
        }
        return false;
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

    // The multisample resolve as a draw of ours (shaders/resolve.*), as on
    // OpenGL, not the render pass's resolve attachment: lavapipe resolves
    // those with blit shaders that LLVM compiles again in every process,
    // about 50 ms of a one-shot frame, where this pipeline's shaders come
    // out of Mesa's cache. A pass of its own after the frame's: the
    // multisampled colour, sampled (texelFetch per sample), into the
    // single-sampled target. Same bytes as before on lavapipe.
    Result<bool> init_resolve() {
        VkDescriptorSetLayoutBinding binding{2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
        auto sl = set_layout(&binding, 1);
        if (!sl) return sl.error();
        resolve_set_layout_ = *sl;
        auto pl = pipeline_layout(resolve_set_layout_);
        if (!pl) return pl.error();
        resolve_layout_ = *pl;
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
        VkDescriptorPoolCreateInfo dp{};
        dp.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        dp.maxSets = 1;
        dp.poolSizeCount = 1;
        dp.pPoolSizes = &size;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        if (VkResult r = vk_.vkCreateDescriptorPool(device_, &dp, nullptr, &pool); r != VK_SUCCESS) return vk_error("vkCreateDescriptorPool", r);
        pools_.push_back(pool);
        VkDescriptorSetAllocateInfo da{};
        da.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        da.descriptorPool = pool;
        da.descriptorSetCount = 1;
        da.pSetLayouts = &resolve_set_layout_;
        if (VkResult r = vk_.vkAllocateDescriptorSets(device_, &da, &resolve_set_); r != VK_SUCCESS) return vk_error("vkAllocateDescriptorSets", r);
        for (auto [name, module] : {std::pair{"resolve.vert", &resolve_vs_}, std::pair{"resolve.frag", &resolve_fs_}}) {
            auto m = shader_module(name);
            if (!m) return m.error();
            *module = *m;
        }

        // One single-sampled colour attachment, every pixel written, left
        // in TRANSFER_SRC for end_frame's copy or blit.
        VkAttachmentDescription a{};
        a.format = kColorFormat;
        a.samples = VK_SAMPLE_COUNT_1_BIT;
        a.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        a.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        VkAttachmentReference color{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sub.colorAttachmentCount = 1;
        sub.pColorAttachments = &color;
        VkSubpassDependency deps[2]{};
        // The previous frame's copy or blit of this image before the writes.
        deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
        deps[0].dstSubpass = 0;
        deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[0].srcAccessMask = 0;
        deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        // The resolved colour before end_frame copies it.
        deps[1].srcSubpass = 0;
        deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
        deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        VkRenderPassCreateInfo rp{};
        rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
        rp.attachmentCount = 1;
        rp.pAttachments = &a;
        rp.subpassCount = 1;
        rp.pSubpasses = &sub;
        rp.dependencyCount = 2;
        rp.pDependencies = deps;
        if (VkResult r = vk_.vkCreateRenderPass(device_, &rp, nullptr, &resolve_pass_); r != VK_SUCCESS) return vk_error("vkCreateRenderPass", r);

        VkPipelineShaderStageCreateInfo stages[2]{};
        for (auto& st : stages) {
            st.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
            st.pName = "main";
        }
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = resolve_vs_;
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = resolve_fs_;
        VkPipelineVertexInputStateCreateInfo vi{};
        vi.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
        VkPipelineInputAssemblyStateCreateInfo ia{};
        ia.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        VkPipelineViewportStateCreateInfo vp{};
        vp.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
        vp.viewportCount = 1;
        vp.scissorCount = 1;
        VkPipelineRasterizationStateCreateInfo rs{};
        rs.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = VK_CULL_MODE_NONE;
        rs.lineWidth = 1.0f;
        VkPipelineMultisampleStateCreateInfo ms{};
        ms.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
        ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        VkPipelineColorBlendAttachmentState blend{};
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
        VkGraphicsPipelineCreateInfo gp{};
        gp.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
        gp.stageCount = 2;
        gp.pStages = stages;
        gp.pVertexInputState = &vi;
        gp.pInputAssemblyState = &ia;
        gp.pViewportState = &vp;
        gp.pRasterizationState = &rs;
        gp.pMultisampleState = &ms;
        gp.pColorBlendState = &cb;
        gp.pDynamicState = &dy;
        gp.layout = resolve_layout_;
        gp.renderPass = resolve_pass_;
        if (VkResult r = vk_.vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &resolve_pipeline_); r != VK_SUCCESS) {
            resolve_pipeline_ = VK_NULL_HANDLE;
            return vk_error("vkCreateGraphicsPipelines (resolve)", r);
        }
        return true;
    }

    // Records the resolve pass (init_resolve) into the frame's commands.
    void record_resolve() {
        VkRenderPassBeginInfo rp{};
        rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
        rp.renderPass = resolve_pass_;
        rp.framebuffer = targets_.resolve_framebuffer;
        rp.renderArea = {{0, 0}, {static_cast<std::uint32_t>(targets_.width), static_cast<std::uint32_t>(targets_.height)}};
        vk_.vkCmdBeginRenderPass(frame_cmd_, &rp, VK_SUBPASS_CONTENTS_INLINE);
        vk_.vkCmdBindPipeline(frame_cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_pipeline_);
        const VkViewport viewport{0, 0, float(targets_.width), float(targets_.height), 0.0f, 1.0f};
        vk_.vkCmdSetViewport(frame_cmd_, 0, 1, &viewport);
        vk_.vkCmdSetScissor(frame_cmd_, 0, 1, &rp.renderArea);
        vk_.vkCmdBindDescriptorSets(frame_cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_layout_, 0, 1, &resolve_set_, 0, nullptr);
        vk_.vkCmdDraw(frame_cmd_, 3, 1, 0, 0);
        vk_.vkCmdEndRenderPass(frame_cmd_);
        bound_pipeline_ = VK_NULL_HANDLE;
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

    // A frame whose render pass has ended but that cannot be submitted.
    void abandon_commands() { vk_.vkEndCommandBuffer(frame_cmd_); }

    void fail(const std::string& message) {
        if (deferred_.empty()) deferred_ = message;
    }

    // ---- the window ---------------------------------------------------------------

    // A swapchain for the window's size now, replacing the old one (kept as
    // oldSwapchain while the new one is made, then retired). False when the
    // window has no area (minimised): end_frame then skips the present.
    Result<bool> remake_swapchain() {
        vk_.vkDeviceWaitIdle(device_);
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        made_for_ = {static_cast<std::uint32_t>(std::max(fw, 0)), static_cast<std::uint32_t>(std::max(fh, 0))};
        stale_ = false;
        VkSurfaceCapabilitiesKHR caps{};
        if (VkResult r = vk_.vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps); r != VK_SUCCESS)
            return vk_error("vkGetPhysicalDeviceSurfaceCapabilitiesKHR", r);
        VkExtent2D extent = caps.currentExtent;
        if (extent.width == 0xFFFFFFFFu)  // the surface takes the swapchain's size: the framebuffer's
            extent = {std::clamp(made_for_.width, caps.minImageExtent.width, caps.maxImageExtent.width),
                      std::clamp(made_for_.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
        if (extent.width == 0 || extent.height == 0 || made_for_.width == 0 || made_for_.height == 0) {
            // Kept, not destroyed: it is the oldSwapchain of the next one (a
            // surface with a live swapchain takes no new one without it).
            stale_ = true;
            return false;
        }
        if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
            return error("Vulkan: " + info_.renderer + "'s window images cannot be written by a transfer (no TRANSFER_DST usage)");

        std::uint32_t n = 0;
        vk_.vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &n, nullptr);
        std::vector<VkSurfaceFormatKHR> formats(n);
        if (n) vk_.vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &n, formats.data());
        formats.resize(n);
        if (formats.empty()) return error("Vulkan: the window's surface offers no format");
        // An sRGB format, so that the blit copies the encoded frame as it is;
        // with none, the first format (colours then shown linear, too dark).
        VkSurfaceFormatKHR format = formats.front();
        for (VkFormat want : {VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB}) {
            const auto it = std::find_if(formats.begin(), formats.end(), [&](const VkSurfaceFormatKHR& f) {
                return f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
            });
            if (it != formats.end()) {
                format = *it;
                break;
            }
        }
        VkFormatProperties fp{};
        vk_.vkGetPhysicalDeviceFormatProperties(physical_, format.format, &fp);
        if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT))
            return error("Vulkan: " + info_.renderer + " cannot blit into the window's format (" + format_name(format.format) + ")" +
                         kSwapchainAdvice);

        vk_.vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &n, nullptr);
        std::vector<VkPresentModeKHR> modes(n);
        if (n) vk_.vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &n, modes.data());
        modes.resize(n);
        const auto offered = [&](VkPresentModeKHR m) { return std::find(modes.begin(), modes.end(), m) != modes.end(); };
        // FIFO waits for the display and is always there; without vsync the
        // newest frame wins (MAILBOX) or tears in (IMMEDIATE).
        VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;
        if (!vsync_) {
            if (offered(VK_PRESENT_MODE_MAILBOX_KHR)) mode = VK_PRESENT_MODE_MAILBOX_KHR;
            else if (offered(VK_PRESENT_MODE_IMMEDIATE_KHR)) mode = VK_PRESENT_MODE_IMMEDIATE_KHR;
        }

        VkSwapchainCreateInfoKHR ci{};
        ci.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
        ci.surface = surface_;
        ci.minImageCount = caps.maxImageCount ? std::min(caps.minImageCount + 1, caps.maxImageCount) : caps.minImageCount + 1;
        ci.imageFormat = format.format;
        ci.imageColorSpace = format.colorSpace;
        ci.imageExtent = extent;
        ci.imageArrayLayers = 1;
        ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
        ci.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR) ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                                                                                            : caps.currentTransform;
        ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
        for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                              VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR, VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
            if (caps.supportedCompositeAlpha & a) {
                ci.compositeAlpha = a;
                break;
            }
        ci.presentMode = mode;
        ci.clipped = VK_TRUE;
        ci.oldSwapchain = swapchain_.swapchain;
        Swapchain made;
        made.format = format.format;
        made.extent = extent;
        VkResult r = vk_.vkCreateSwapchainKHR(device_, &ci, nullptr, &made.swapchain);
        retire_swapchain(swapchain_);  // retired either way
        if (r != VK_SUCCESS) {
            made.swapchain = VK_NULL_HANDLE;
            return error(vk_error("vkCreateSwapchainKHR", r).message + " for a " + std::to_string(extent.width) + "x" +
                         std::to_string(extent.height) + " " + format_name(format.format) + " window" + kSwapchainAdvice);
        }
        vk_.vkGetSwapchainImagesKHR(device_, made.swapchain, &n, nullptr);
        made.images.resize(n);
        vk_.vkGetSwapchainImagesKHR(device_, made.swapchain, &n, made.images.data());
        VkSemaphoreCreateInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
        for (std::uint32_t i = 0; i < n; ++i) {
            VkSemaphore sem = VK_NULL_HANDLE;
            if (VkResult sr = vk_.vkCreateSemaphore(device_, &si, nullptr, &sem); sr != VK_SUCCESS) {
                release_swapchain(made);
                return vk_error("vkCreateSemaphore", sr);
            }
            made.blitted.push_back(sem);
        }
        swapchain_ = std::move(made);
        return true;
    }

    void release_swapchain(Swapchain& s) {
        for (VkSemaphore sem : s.blitted) vk_.vkDestroySemaphore(device_, sem, nullptr);
        if (s.swapchain) vk_.vkDestroySwapchainKHR(device_, s.swapchain, nullptr);
        s = {};
    }

    // Acquires a swapchain image and records the blit of the resolved frame
    // into it (scaled, filtered, when the sizes differ). No image (nothing to
    // present) when the window has no area or stays out of date.
    Result<std::optional<std::uint32_t>> acquire_and_blit() {
        // Minimised: GLFW on X11 keeps reporting the old size, so the
        // attribute decides; elsewhere the framebuffer has no area.
        if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED) == GLFW_TRUE) return std::optional<std::uint32_t>{};
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        if (fw <= 0 || fh <= 0) return std::optional<std::uint32_t>{};  // minimised
        if (!acquired_) return error(std::string("Vulkan: no acquire semaphore (an earlier frame failed to submit)") + kSwapchainAdvice);
        // A resized window gets a swapchain of its new size at once: not
        // every driver reports the old one out of date.
        if (stale_ || !swapchain_.swapchain || made_for_.width != std::uint32_t(fw) || made_for_.height != std::uint32_t(fh)) {
            auto ok = remake_swapchain();
            if (!ok) return ok.error();
            if (!*ok) return std::optional<std::uint32_t>{};
        }
        std::uint32_t index = 0;
        for (int attempt = 0;; ++attempt) {
            if (!swapchain_.swapchain) return std::optional<std::uint32_t>{};
            const VkResult r =
                vk_.vkAcquireNextImageKHR(device_, swapchain_.swapchain, kAcquireTimeoutNs, acquired_, VK_NULL_HANDLE, &index);
            if (r == VK_SUCCESS) break;
            // No image within the timeout (a hidden window): skip this
            // present; the semaphore was not signalled.
            if (r == VK_TIMEOUT || r == VK_NOT_READY) return std::optional<std::uint32_t>{};
            if (r == VK_SUBOPTIMAL_KHR) {  // acquired, semaphore pending: show it, then re-create
                stale_ = true;
                break;
            }
            if (r != VK_ERROR_OUT_OF_DATE_KHR) return error(vk_error("vkAcquireNextImageKHR", r).message + kSwapchainAdvice);
            if (attempt == 2) return std::optional<std::uint32_t>{};  // still changing: skip this present
            auto ok = remake_swapchain();
            if (!ok) return ok.error();
            if (!*ok) return std::optional<std::uint32_t>{};
        }
        const VkImage dst = swapchain_.images[index];
        const VkExtent2D e = swapchain_.extent;
        // The semaphore wait is at the transfer stage; the transition chains to it.
        image_barrier(frame_cmd_, dst, 0, 1, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                      VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        VkImageBlit blit{};
        blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        blit.srcOffsets[1] = {targets_.width, targets_.height, 1};
        blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        blit.dstOffsets[1] = {static_cast<std::int32_t>(e.width), static_cast<std::int32_t>(e.height), 1};
        const bool same_size = e.width == std::uint32_t(targets_.width) && e.height == std::uint32_t(targets_.height);
        // Same size: texel for texel (sRGB decoded and encoded again, exact).
        vk_.vkCmdBlitImage(frame_cmd_, targets_.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst,
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                           same_size || !can_blit_linear_ ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
        image_barrier(frame_cmd_, dst, 0, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                      VK_ACCESS_TRANSFER_WRITE_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
        return std::optional<std::uint32_t>{index};
    }

    // Submits the frame after the acquire, presents once the blit is done,
    // and waits for the frame (one frame in flight, as headless).
    Result<bool> submit_and_present(std::uint32_t index) {
        const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
        VkSubmitInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        si.waitSemaphoreCount = 1;
        si.pWaitSemaphores = &acquired_;
        si.pWaitDstStageMask = &wait_stage;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &frame_cmd_;
        si.signalSemaphoreCount = 1;
        si.pSignalSemaphores = &swapchain_.blitted[index];
        if (VkResult r = vk_.vkQueueSubmit(queue_, 1, &si, frame_fence_); r != VK_SUCCESS) {
            forget_acquire();
            return vk_error("vkQueueSubmit", r);
        }
        VkPresentInfoKHR pi{};
        pi.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
        pi.waitSemaphoreCount = 1;
        pi.pWaitSemaphores = &swapchain_.blitted[index];
        pi.swapchainCount = 1;
        pi.pSwapchains = &swapchain_.swapchain;
        pi.pImageIndices = &index;
        const VkResult presented = vk_.vkQueuePresentKHR(queue_, &pi);
        const VkResult waited = vk_.vkWaitForFences(device_, 1, &frame_fence_, VK_TRUE, UINT64_MAX);
        vk_.vkResetFences(device_, 1, &frame_fence_);
        if (waited != VK_SUCCESS) return vk_error("vkWaitForFences", waited);
        ++presents_;
        free_retired_swapchains();
        if (presented == VK_SUBOPTIMAL_KHR || presented == VK_ERROR_OUT_OF_DATE_KHR) stale_ = true;  // re-made next frame
        else if (presented != VK_SUCCESS) return error(vk_error("vkQueuePresentKHR", presented).message + kSwapchainAdvice);
        return true;
    }

    // An image was acquired but its frame cannot be submitted: the acquire
    // semaphore stays signalled (or pending) and the image acquired. A new
    // semaphore replaces it, so the next acquire does not signal one that is
    // already signalled, and the swapchain is re-made (retiring the image).
    void forget_acquire() {
        vk_.vkDeviceWaitIdle(device_);
        vk_.vkDestroySemaphore(device_, acquired_, nullptr);
        acquired_ = VK_NULL_HANDLE;
        VkSemaphoreCreateInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
        if (vk_.vkCreateSemaphore(device_, &si, nullptr, &acquired_) != VK_SUCCESS) acquired_ = VK_NULL_HANDLE;
        stale_ = true;
    }

    // Retires a swapchain that may still have presents waiting on its
    // semaphores (see RetiredSwapchain).
    void retire_swapchain(Swapchain& s) {
        if (s.swapchain) retired_.push_back({std::move(s), presents_ + kPresentsBeforeFreeing});
        s = {};
    }

    void free_retired_swapchains() {
        for (auto it = retired_.begin(); it != retired_.end();)
            if (presents_ >= it->free_after) {
                release_swapchain(it->swapchain);
                it = retired_.erase(it);
            } else {
                ++it;
            }
    }

    // ---- destroying what a frame may still read --------------------------------

    // Outside a frame the GPU is waited for and `release` runs now; during
    // one it runs when the next frame begins or the device goes, after the
    // GPU has finished with the frame that may have drawn the object.
    void retire(std::function<void()> release) {
        if (!recording_) {
            vk_.vkDeviceWaitIdle(device_);
            release();
            return;
        }
        retired_objects_.push_back(std::move(release));
    }
    void release_retired() {
        if (retired_objects_.empty()) return;
        vk_.vkDeviceWaitIdle(device_);
        for (auto& release : retired_objects_) release();
        retired_objects_.clear();
    }

    // ---- textures ---------------------------------------------------------------

    // sRGB texels, mipmapped with linear filtering (glGenerateMipmap and
    // GL_LINEAR_MIPMAP_LINEAR), or nearest with no mipmaps (GL_NEAREST).
    Result<VulkanTexture> make_texture(const TextureDesc& desc) {
        const int width = desc.width, height = desc.height;
        const std::uint8_t* rgba = desc.srgb_rgba;
        const bool nearest = desc.nearest;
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
        const auto wrap = [](Wrap w) {
            switch (w) {
                case Wrap::Repeat: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
                case Wrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
                case Wrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
            }
            return VK_SAMPLER_ADDRESS_MODE_REPEAT;
        };
        si.addressModeU = wrap(desc.wrap_s);
        si.addressModeV = wrap(desc.wrap_t);
        si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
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
        a[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        // Multisampled, it is read by the resolve pass (init_resolve).
        a[0].finalLayout = msaa ? VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        // 1: depth
        a[1] = a[0];
        a[1].format = kDepthFormat;
        a[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        VkAttachmentReference color{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkAttachmentReference depth{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sub.colorAttachmentCount = 1;
        sub.pColorAttachments = &color;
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
        // The only colour before end_frame copies it, or the multisampled
        // one before the resolve pass samples it.
        deps[1].srcSubpass = 0;
        deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
        deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].dstStageMask = msaa ? VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT : VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        deps[1].dstAccessMask = msaa ? VK_ACCESS_SHADER_READ_BIT : VK_ACCESS_TRANSFER_READ_BIT;
        VkRenderPassCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
        ci.attachmentCount = 2;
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
        // Larger than the device's images or framebuffers: refused with the
        // limit, before anything is made (vkCreateImage's behaviour is
        // undefined past maxImageDimension2D).
        const std::uint32_t max_width = std::min(limits_.maxImageDimension2D, limits_.maxFramebufferWidth);
        const std::uint32_t max_height = std::min(limits_.maxImageDimension2D, limits_.maxFramebufferHeight);
        if (std::uint32_t(width) > max_width || std::uint32_t(height) > max_height)
            return error("Vulkan: a frame of " + std::to_string(width) + "x" + std::to_string(height) + " is larger than " +
                         info_.renderer + " allows (maxImageDimension2D " + std::to_string(limits_.maxImageDimension2D) +
                         ", maxFramebufferWidth " + std::to_string(limits_.maxFramebufferWidth) + ", maxFramebufferHeight " +
                         std::to_string(limits_.maxFramebufferHeight) + ")");
        auto pass = render_pass(samples);
        if (!pass) return pass.error();
        Targets& t = targets_;
        t.pass = *pass;
        const auto where = [&] { return " (" + std::to_string(width) + "x" + std::to_string(height) + ", " + std::to_string(samples) + " samples)"; };
        if (samples > 1) {
            auto c = create_image(width, height, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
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
        VkImageView views[2] = {samples > 1 ? t.msaa_color.view : t.color.view, t.depth.view};
        VkFramebufferCreateInfo fb{};
        fb.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
        fb.renderPass = t.pass;
        fb.attachmentCount = 2;
        fb.pAttachments = views;
        fb.width = static_cast<std::uint32_t>(width);
        fb.height = static_cast<std::uint32_t>(height);
        fb.layers = 1;
        if (VkResult r = vk_.vkCreateFramebuffer(device_, &fb, nullptr, &t.framebuffer); r != VK_SUCCESS) {
            t.framebuffer = VK_NULL_HANDLE;
            return error(vk_error("vkCreateFramebuffer", r).message + where());
        }
        if (samples > 1) {
            fb.renderPass = resolve_pass_;
            fb.attachmentCount = 1;
            fb.pAttachments = &t.color.view;
            if (VkResult r = vk_.vkCreateFramebuffer(device_, &fb, nullptr, &t.resolve_framebuffer); r != VK_SUCCESS) {
                t.resolve_framebuffer = VK_NULL_HANDLE;
                return error(vk_error("vkCreateFramebuffer", r).message + where());
            }
            // No frame is in flight here (begin_frame), so the set may change.
            VkDescriptorImageInfo image{white_.sampler, t.msaa_color.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
            VkWriteDescriptorSet w{};
            w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w.dstSet = resolve_set_;
            w.dstBinding = 2;
            w.descriptorCount = 1;
            w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            w.pImageInfo = &image;
            vk_.vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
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
        if (t.resolve_framebuffer) vk_.vkDestroyFramebuffer(device_, t.resolve_framebuffer, nullptr);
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
            auto chunk = create_buffer(std::max(kStreamChunk, size), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                                                                             VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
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
        const bool mesh = program == Program::Mesh, ui = program == Program::Ui;

        VkPipelineShaderStageCreateInfo stages[2]{};
        for (auto& st : stages) {
            st.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
            st.pName = "main";
        }
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = mesh ? mesh_vs_ : ui ? ui_vs_ : overlay_vs_;
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = mesh ? mesh_fs_ : ui ? ui_fs_ : overlay_fs_;

        const std::uint32_t stride = mesh ? std::uint32_t{sizeof(MeshVertex)} : ui ? std::uint32_t{sizeof(UiVertex)} : std::uint32_t{sizeof(LineVertex)};
        VkVertexInputBindingDescription binding{0, stride, VK_VERTEX_INPUT_RATE_VERTEX};
        const VkVertexInputAttributeDescription mesh_attributes[4] = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)},
            {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(MeshVertex, color)},
            {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, texcoord)}};
        const VkVertexInputAttributeDescription line_attributes[2] = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(LineVertex, position)},
            {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(LineVertex, color)}};
        // ImGui's packed colour: r in the low byte, i.e. R8G8B8A8 in memory.
        const VkVertexInputAttributeDescription ui_attributes[3] = {{0, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(UiVertex, x)},
                                                                     {1, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(UiVertex, u)},
                                                                     {2, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(UiVertex, rgba)}};
        VkPipelineVertexInputStateCreateInfo vi{};
        vi.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = mesh ? 4 : ui ? 3 : 2;
        vi.pVertexAttributeDescriptions = mesh ? mesh_attributes : ui ? ui_attributes : line_attributes;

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
    bool can_blit_linear_ = false;

    // The window device (null headless).
    GLFWwindow* window_ = nullptr;
    bool vsync_ = true;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    Swapchain swapchain_;
    VkExtent2D made_for_{0, 0};      // the framebuffer size the swapchain was made for
    bool stale_ = false;             // suboptimal or out of date: re-make before the next acquire
    VkSemaphore acquired_ = VK_NULL_HANDLE;
    std::vector<RetiredSwapchain> retired_;  // freed kPresentsBeforeFreeing presents later
    std::uint64_t presents_ = 0;             // frames presented and waited for
    bool capture_requested_ = false;

    VkCommandPool command_pool_ = VK_NULL_HANDLE;
    VkCommandBuffer frame_cmd_ = VK_NULL_HANDLE, once_cmd_ = VK_NULL_HANDLE;
    VkFence frame_fence_ = VK_NULL_HANDLE, once_fence_ = VK_NULL_HANDLE;

    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkShaderModule mesh_vs_ = VK_NULL_HANDLE, mesh_fs_ = VK_NULL_HANDLE, overlay_vs_ = VK_NULL_HANDLE, overlay_fs_ = VK_NULL_HANDLE;
    VkShaderModule ui_vs_ = VK_NULL_HANDLE, ui_fs_ = VK_NULL_HANDLE;
    std::map<int, VkRenderPass> passes_;
    std::map<std::uint32_t, VkPipeline> pipelines_;
    std::vector<VkDescriptorPool> pools_;
    std::uint32_t sets_in_pool_ = 0;
    std::map<std::pair<std::size_t, TextureId>, VkDescriptorSet> sets_;
    VulkanTexture white_;

    // The resolve pass (init_resolve).
    VkRenderPass resolve_pass_ = VK_NULL_HANDLE;
    VkPipeline resolve_pipeline_ = VK_NULL_HANDLE;
    VkPipelineLayout resolve_layout_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout resolve_set_layout_ = VK_NULL_HANDLE;
    VkDescriptorSet resolve_set_ = VK_NULL_HANDLE;
    VkShaderModule resolve_vs_ = VK_NULL_HANDLE, resolve_fs_ = VK_NULL_HANDLE;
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
    DepthWrittenRects depth_written_;  // where set_viewport must clear depth
    VkPipeline bound_pipeline_ = VK_NULL_HANDLE;
    std::string deferred_;  // the first error inside a frame, returned by end_frame
    std::vector<Buffer> chunks_;
    std::size_t stream_chunk_ = 0;
    VkDeviceSize stream_offset_ = 0;
    std::uint64_t epoch_ = 0;

    int next_id_ = 1;
    std::vector<std::function<void()>> retired_objects_;  // retire(): released at the next frame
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
Result<std::unique_ptr<Device>> create_vulkan_window(GLFWwindow* window, const VulkanOptions& options, bool vsync) {
    if (!window) return error("Vulkan: no window to draw into (open one with open_window(Backend::Vulkan))");
    return VulkanDevice::create(options, window, vsync);
}
}  // namespace attitude::render
