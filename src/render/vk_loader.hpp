// The base of the Vulkan backend (vk_*.cpp; the backend's map is at the top
// of vk_device.cpp): the entry points it loads (the X-macro lists and the Vk
// table), opening the loader, the driver manifests, the error names, and
// VkOwned, the owner of one handle (every object the backend makes is held
// by one: what goes frees itself).
#pragma once

#define VK_NO_PROTOTYPES
#include <vulkan/vulkan.h>

#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/result.hpp"

namespace attitude::render::vk {

constexpr const char* kNoLoader =
    "no Vulkan loader: install libvulkan1 and mesa-vulkan-drivers, or try --backend gl";

// ---- entry points ---------------------------------------------------------------

#define ATTITUDE_VK_GLOBAL(X)             \
    X(vkCreateInstance)                   \
    X(vkEnumerateInstanceVersion)         \
    X(vkEnumerateInstanceLayerProperties) \
    X(vkEnumerateInstanceExtensionProperties)

#define ATTITUDE_VK_INSTANCE(X)                 \
    X(vkDestroyInstance)                        \
    X(vkEnumeratePhysicalDevices)               \
    X(vkGetPhysicalDeviceProperties)            \
    X(vkGetPhysicalDeviceProperties2)           \
    X(vkGetPhysicalDeviceFeatures)              \
    X(vkGetPhysicalDeviceQueueFamilyProperties) \
    X(vkGetPhysicalDeviceMemoryProperties)      \
    X(vkGetPhysicalDeviceFormatProperties)      \
    X(vkEnumerateDeviceExtensionProperties)     \
    X(vkCreateDevice)                           \
    X(vkGetDeviceProcAddr)

#define ATTITUDE_VK_DEVICE(X)        \
    X(vkDestroyDevice)               \
    X(vkGetDeviceQueue)              \
    X(vkQueueSubmit)                 \
    X(vkDeviceWaitIdle)              \
    X(vkCreateBuffer)                \
    X(vkDestroyBuffer)               \
    X(vkGetBufferMemoryRequirements) \
    X(vkAllocateMemory)              \
    X(vkFreeMemory)                  \
    X(vkBindBufferMemory)            \
    X(vkMapMemory)                   \
    X(vkCreateImage)                 \
    X(vkDestroyImage)                \
    X(vkGetImageMemoryRequirements)  \
    X(vkBindImageMemory)             \
    X(vkCreateImageView)             \
    X(vkDestroyImageView)            \
    X(vkCreateSampler)               \
    X(vkDestroySampler)              \
    X(vkCreateRenderPass)            \
    X(vkDestroyRenderPass)           \
    X(vkCreateFramebuffer)           \
    X(vkDestroyFramebuffer)          \
    X(vkCreateShaderModule)          \
    X(vkDestroyShaderModule)         \
    X(vkCreatePipelineLayout)        \
    X(vkDestroyPipelineLayout)       \
    X(vkCreateGraphicsPipelines)     \
    X(vkDestroyPipeline)             \
    X(vkCreateDescriptorSetLayout)   \
    X(vkDestroyDescriptorSetLayout)  \
    X(vkCreateDescriptorPool)        \
    X(vkDestroyDescriptorPool)       \
    X(vkAllocateDescriptorSets)      \
    X(vkUpdateDescriptorSets)        \
    X(vkCreateCommandPool)           \
    X(vkDestroyCommandPool)          \
    X(vkAllocateCommandBuffers)      \
    X(vkBeginCommandBuffer)          \
    X(vkEndCommandBuffer)            \
    X(vkCreateFence)                 \
    X(vkDestroyFence)                \
    X(vkWaitForFences)               \
    X(vkResetFences)                 \
    X(vkCmdBeginRenderPass)          \
    X(vkCmdEndRenderPass)            \
    X(vkCmdBindPipeline)             \
    X(vkCmdBindDescriptorSets)       \
    X(vkCmdBindVertexBuffers)        \
    X(vkCmdBindIndexBuffer)          \
    X(vkCmdDraw)                     \
    X(vkCmdDrawIndexed)              \
    X(vkCmdSetViewport)              \
    X(vkCmdSetScissor)               \
    X(vkCmdClearAttachments)         \
    X(vkCmdPipelineBarrier)          \
    X(vkCmdCopyBufferToImage)        \
    X(vkCmdCopyImageToBuffer)        \
    X(vkCmdBlitImage)

// The window device's extras: VK_KHR_surface (instance) and VK_KHR_swapchain
// (device), loaded only when there is a window.
#define ATTITUDE_VK_SURFACE(X)                   \
    X(vkDestroySurfaceKHR)                       \
    X(vkGetPhysicalDeviceSurfaceSupportKHR)      \
    X(vkGetPhysicalDeviceSurfaceCapabilitiesKHR) \
    X(vkGetPhysicalDeviceSurfaceFormatsKHR)      \
    X(vkGetPhysicalDeviceSurfacePresentModesKHR)

#define ATTITUDE_VK_SWAPCHAIN(X) \
    X(vkCreateSwapchainKHR)      \
    X(vkDestroySwapchainKHR)     \
    X(vkGetSwapchainImagesKHR)   \
    X(vkAcquireNextImageKHR)     \
    X(vkQueuePresentKHR)         \
    X(vkCreateSemaphore)         \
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
Result<Loader> open_loader();

// ---- errors and drivers -----------------------------------------------------------

std::string result_name(VkResult r);
Error vk_error(const char* call, VkResult r);

// The driver manifests (*.json) in the loader's search path.
std::vector<std::filesystem::path> driver_manifests();
// What the loader had to go on, for the "no device" message: the driver
// manifests in its search path, and any environment override.
std::string installed_drivers();
Error no_device();

// ---- owners -----------------------------------------------------------------------

// A handle made from nothing (the instance, the device): destroyed with
// Destroy(handle, allocator) rather than Destroy(parent, handle, allocator).
struct NoParent {};

// Owns one Vulkan object until the owner goes (or reset): made from `parent`
// (the device; the instance for a surface or a messenger) and destroyed with
// the table's entry point Destroy (&Vk::vkDestroyPipeline, ...), looked up
// when it is destroyed (the device's own entry points are loaded after the
// device is made). Move-only; converts to the handle, so that it is used
// where the handle is. Owners in a class go in reverse order of their
// declaration: an owner declared after another goes first.
template <class Handle, auto Destroy, class Parent = VkDevice>
class VkOwned {
  public:
    VkOwned() = default;
    VkOwned(const Vk& vk, Parent parent, Handle handle)
        : vk_(&vk), parent_(parent), handle_(handle) {}
    VkOwned(const Vk& vk, Handle handle) requires std::is_same_v<Parent, NoParent>
        : vk_(&vk), handle_(handle) {}
    VkOwned(VkOwned&& o) noexcept
        : vk_(o.vk_), parent_(o.parent_), handle_(std::exchange(o.handle_, VK_NULL_HANDLE)) {}
    VkOwned& operator=(VkOwned&& o) noexcept {
        if (this != &o) {
            reset();
            vk_ = o.vk_;
            parent_ = o.parent_;
            handle_ = std::exchange(o.handle_, VK_NULL_HANDLE);
        }
        return *this;
    }
    ~VkOwned() { reset(); }

    Handle get() const { return handle_; }
    operator Handle() const { return handle_; }  // NOLINT: implicit on purpose
    // For the create infos that take an array of handles (pSetLayouts, ...).
    const Handle* address() const { return &handle_; }

    void reset() {
        if (handle_) {
            if (const auto destroy = vk_->*Destroy) {
                if constexpr (std::is_same_v<Parent, NoParent>)
                    destroy(handle_, nullptr);
                else
                    destroy(parent_, handle_, nullptr);
            }
        }
        handle_ = VK_NULL_HANDLE;
    }

  private:
    const Vk* vk_ = nullptr;
    [[no_unique_address]] Parent parent_{};
    Handle handle_ = VK_NULL_HANDLE;
};

using OwnedInstance = VkOwned<VkInstance, &Vk::vkDestroyInstance, NoParent>;
using OwnedDevice = VkOwned<VkDevice, &Vk::vkDestroyDevice, NoParent>;
using OwnedMessenger =
    VkOwned<VkDebugUtilsMessengerEXT, &Vk::vkDestroyDebugUtilsMessengerEXT, VkInstance>;
using OwnedSurface = VkOwned<VkSurfaceKHR, &Vk::vkDestroySurfaceKHR, VkInstance>;
using OwnedCommandPool = VkOwned<VkCommandPool, &Vk::vkDestroyCommandPool>;
using OwnedFence = VkOwned<VkFence, &Vk::vkDestroyFence>;
using OwnedSemaphore = VkOwned<VkSemaphore, &Vk::vkDestroySemaphore>;
using OwnedDescriptorPool = VkOwned<VkDescriptorPool, &Vk::vkDestroyDescriptorPool>;
using OwnedSetLayout = VkOwned<VkDescriptorSetLayout, &Vk::vkDestroyDescriptorSetLayout>;
using OwnedPipelineLayout = VkOwned<VkPipelineLayout, &Vk::vkDestroyPipelineLayout>;
using OwnedShaderModule = VkOwned<VkShaderModule, &Vk::vkDestroyShaderModule>;
using OwnedRenderPass = VkOwned<VkRenderPass, &Vk::vkDestroyRenderPass>;
using OwnedFramebuffer = VkOwned<VkFramebuffer, &Vk::vkDestroyFramebuffer>;
using OwnedPipeline = VkOwned<VkPipeline, &Vk::vkDestroyPipeline>;
using OwnedMemory = VkOwned<VkDeviceMemory, &Vk::vkFreeMemory>;  // unmaps too
using OwnedBuffer = VkOwned<VkBuffer, &Vk::vkDestroyBuffer>;
using OwnedImage = VkOwned<VkImage, &Vk::vkDestroyImage>;
using OwnedImageView = VkOwned<VkImageView, &Vk::vkDestroyImageView>;
using OwnedSampler = VkOwned<VkSampler, &Vk::vkDestroySampler>;
using OwnedSwapchain = VkOwned<VkSwapchainKHR, &Vk::vkDestroySwapchainKHR>;

}  // namespace attitude::render::vk
