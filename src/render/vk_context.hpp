// The Vulkan backend's context: the instance with its debug messenger (and the
// window's surface), the physical device chosen and what it offers, the
// logical device with its one queue, command buffers and fences
// (vk_context.cpp); and what every other part makes with them: memory,
// buffers, images, textures, barriers and one-off commands (vk_resources.cpp).
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "render/device.hpp"
#include "render/vk_loader.hpp"

namespace attitude::render::vk {

constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// ---- validation messages ----------------------------------------------------------

struct Messages {
    std::mutex mutex;
    std::vector<std::string> list;
};

// What the validation layer reports (the debug messenger appends to it),
// kept until after the instance has gone.
class ValidationLog {
  public:
    ValidationLog() = default;
    ValidationLog(const ValidationLog&) = delete;
    ValidationLog& operator=(const ValidationLog&) = delete;
    ~ValidationLog();  // prints what came after mark_teardown

    std::vector<std::string> messages() const;
    // The device starts to go: what comes from here on is printed at the end.
    void mark_teardown();
    Messages* sink() { return &messages_; }  // the messenger's user data

  private:
    mutable Messages messages_;
    std::size_t reported_before_teardown_ = 0;
};

// ---- resources --------------------------------------------------------------------

// Each owns its objects (VkOwned): they go with it, in reverse order of
// declaration (the view before the image before its memory). Whoever drops
// one makes sure no submitted frame still reads it (VulkanDevice::retire).
struct Buffer {
    OwnedMemory memory;
    OwnedBuffer buffer;
    std::uint8_t* mapped = nullptr;  // host-visible, coherent, mapped for life
    VkDeviceSize size = 0;
};
struct ImageRes {
    OwnedMemory memory;
    OwnedImage image;
    OwnedImageView view;
};
struct VulkanTexture {
    ImageRes image;
    OwnedSampler sampler;
};

// ---- the context ------------------------------------------------------------------

// Made once by the device (init) and read by every part of the backend; it
// stays where it was made (owners point at its table). Its members go in
// reverse order: the fences and the command pool, then the device (after
// everything made from it: VulkanDevice declares its Context first, so the
// swapchain, pipelines and the rest have gone by then), the surface, the
// messenger, the instance, and last the log.
struct Context {
    Context() = default;
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    // With vk.vkGetInstanceProcAddr and window set: the instance (validation
    // as asked, or always in debug builds, when the layer is there), the
    // surface, the physical device (options.device_name, or the default
    // choice), the logical device with every entry point, the command buffers
    // and the fences. On an error what was made goes with the Context.
    Result<bool> init(const VulkanOptions& options);

    // ---- memory (vk_resources.cpp) ----

    Result<std::uint32_t> memory_type(std::uint32_t bits, VkMemoryPropertyFlags need,
                                      VkMemoryPropertyFlags prefer) const;
    // Memory for `req` of a type with `need` (and `prefer` where there is one).
    Result<OwnedMemory> allocate_memory(const VkMemoryRequirements& req, VkMemoryPropertyFlags need,
                                        VkMemoryPropertyFlags prefer) const;
    Result<Buffer> create_buffer(VkDeviceSize size, VkBufferUsageFlags usage) const;
    Result<ImageRes> create_image(int width, int height, VkFormat format, VkImageUsageFlags usage,
                                  int samples, std::uint32_t levels,
                                  VkImageAspectFlags aspect) const;
    Result<VulkanTexture> make_texture(const TextureDesc& desc) const;

    // ---- commands (vk_resources.cpp) ----

    Result<bool> submit_and_wait(VkCommandBuffer cmd, VkFence fence) const;

    // Records with `record` into the one-off command buffer, submits, waits.
    template <class F>
    Result<bool> once(F&& record) const {
        VkCommandBufferBeginInfo begin{};
        begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        if (VkResult r = vk.vkBeginCommandBuffer(once_cmd, &begin); r != VK_SUCCESS)
            return vk_error("vkBeginCommandBuffer", r);
        record(once_cmd);
        if (VkResult r = vk.vkEndCommandBuffer(once_cmd); r != VK_SUCCESS)
            return vk_error("vkEndCommandBuffer", r);
        return submit_and_wait(once_cmd, once_fence);
    }

    void host_read_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags stage,
                           VkAccessFlags access) const;
    void image_barrier(VkCommandBuffer cmd, VkImage image, std::uint32_t level, std::uint32_t count,
                       VkImageLayout from, VkImageLayout to, VkAccessFlags src_access,
                       VkAccessFlags dst_access, VkPipelineStageFlags src,
                       VkPipelineStageFlags dst) const;

    // ---- state ----

    Vk vk;
    ValidationLog log;             // outlives the instance (destroyed after it)
    GLFWwindow* window = nullptr;  // the window device's window (null headless)
    OwnedInstance instance;
    OwnedMessenger messenger;
    // The window device's. The surface after the swapchain and the device,
    // before the instance.
    OwnedSurface surface;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkPhysicalDeviceLimits limits{};
    VkPhysicalDeviceMemoryProperties memory{};
    DeviceInfo info;
    bool can_mipmap = false;
    bool can_blit_linear = false;
    bool vertex_stores = false;  // vertexPipelineStoresAndAtomics, enabled: the capture can run
    bool cpu_device = false;     // VK_PHYSICAL_DEVICE_TYPE_CPU (lavapipe)
    OwnedDevice device;
    bool device_loaded = false;  // every device-level entry point is there
    VkQueue queue = VK_NULL_HANDLE;

    OwnedCommandPool command_pool;
    VkCommandBuffer frame_cmd = VK_NULL_HANDLE, once_cmd = VK_NULL_HANDLE;
    OwnedFence frame_fence, once_fence;

  private:
    // init's steps, in its order (vk_context.cpp says what each makes).
    Result<bool> load_global_entry_points();
    // Whether the validation layer goes on.
    Result<bool> validation_wanted(const VulkanOptions& options) const;
    Result<bool> create_instance(bool validation);
    Result<bool> create_messenger();
    Result<bool> create_surface();
    Result<bool> choose_physical_device(const VulkanOptions& options, bool validation);
    Result<std::uint32_t> queue_family() const;
    Result<bool> create_device(std::uint32_t family);
    Result<bool> check_formats();
    Result<bool> create_commands(std::uint32_t family);
};

}  // namespace attitude::render::vk
