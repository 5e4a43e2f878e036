// The Vulkan window device's swapchain and presentation: a swapchain for the
// window's size (an sRGB format where offered, FIFO or, without vsync,
// MAILBOX/IMMEDIATE), re-made on resize, SUBOPTIMAL or OUT_OF_DATE; the
// acquire with a timeout; the blit of the resolved frame into the image; the
// submit that waits on the acquire and signals the image's semaphore; the
// present; and the retired swapchains, freed once their presents are done.
#include "render/vk_swapchain.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <string>
#include <utility>

namespace attitude::render::vk {

namespace {

// What to try when the window's swapchain cannot be made or used.
constexpr const char* kSwapchainAdvice = " (try another device with --vk-device, or --backend gl)";

// How long end_frame waits for a swapchain image: a hidden window's FIFO
// surface may never give one (Wayland), and then the present is skipped.
constexpr std::uint64_t kAcquireTimeoutNs = 1'000'000'000;

// The formats a window's surface is likely to offer, by name; others by number.
std::string format_name(VkFormat f) {
    switch (f) {
        case VK_FORMAT_B8G8R8A8_SRGB:
            return "B8G8R8A8_SRGB";
        case VK_FORMAT_B8G8R8A8_UNORM:
            return "B8G8R8A8_UNORM";
        case VK_FORMAT_R8G8B8A8_SRGB:
            return "R8G8B8A8_SRGB";
        case VK_FORMAT_R8G8B8A8_UNORM:
            return "R8G8B8A8_UNORM";
        case VK_FORMAT_A8B8G8R8_SRGB_PACK32:
            return "A8B8G8R8_SRGB_PACK32";
        case VK_FORMAT_A8B8G8R8_UNORM_PACK32:
            return "A8B8G8R8_UNORM_PACK32";
        case VK_FORMAT_A2R10G10B10_UNORM_PACK32:
            return "A2R10G10B10_UNORM_PACK32";
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
            return "A2B10G10R10_UNORM_PACK32";
        case VK_FORMAT_R16G16B16A16_SFLOAT:
            return "R16G16B16A16_SFLOAT";
        case VK_FORMAT_R5G6B5_UNORM_PACK16:
            return "R5G6B5_UNORM_PACK16";
        case VK_FORMAT_B5G6R5_UNORM_PACK16:
            return "B5G6R5_UNORM_PACK16";
        default:
            return "VkFormat " + std::to_string(static_cast<int>(f));
    }
}

}  // namespace

Result<bool> Presenter::init() {
    VkSemaphoreCreateInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
    VkSemaphore sem = VK_NULL_HANDLE;
    if (VkResult r = ctx_.vk.vkCreateSemaphore(ctx_.device, &si, nullptr, &sem); r != VK_SUCCESS)
        return vk_error("vkCreateSemaphore", r);
    acquired_ = OwnedSemaphore(ctx_.vk, ctx_.device, sem);
    auto ok = remake_swapchain();
    if (!ok) return ok.error();
    return true;
}

// A swapchain for the window's size now, replacing the old one (kept as
// oldSwapchain while the new one is made, then retired). False when the
// window has no area (minimised): end_frame then skips the present.
Result<bool> Presenter::remake_swapchain() {
    const Vk& vk = ctx_.vk;
    const VkDevice device = ctx_.device;
    const VkPhysicalDevice physical = ctx_.physical;
    const VkSurfaceKHR surface = ctx_.surface;
    vk.vkDeviceWaitIdle(device);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(ctx_.window, &fw, &fh);
    made_for_ = {static_cast<std::uint32_t>(std::max(fw, 0)),
                 static_cast<std::uint32_t>(std::max(fh, 0))};
    stale_ = false;
    VkSurfaceCapabilitiesKHR caps{};
    if (VkResult r = vk.vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface, &caps);
        r != VK_SUCCESS)
        return vk_error("vkGetPhysicalDeviceSurfaceCapabilitiesKHR", r);
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == 0xFFFFFFFFu)  // the surface takes the swapchain's size: the framebuffer's
        extent = {
            std::clamp(made_for_.width, caps.minImageExtent.width, caps.maxImageExtent.width),
            std::clamp(made_for_.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
    if (extent.width == 0 || extent.height == 0 || made_for_.width == 0 || made_for_.height == 0) {
        // Kept, not destroyed: it is the oldSwapchain of the next one (a
        // surface with a live swapchain takes no new one without it).
        stale_ = true;
        return false;
    }
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        return error("Vulkan: " + ctx_.info.renderer +
                     "'s window images cannot be written by a transfer (no TRANSFER_DST usage)");

    std::uint32_t n = 0;
    vk.vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    if (n) vk.vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &n, formats.data());
    formats.resize(n);
    if (formats.empty()) return error("Vulkan: the window's surface offers no format");
    // An sRGB format, so that the blit copies the encoded frame as it is;
    // with none, the first format (colours then shown linear, too dark).
    VkSurfaceFormatKHR format = formats.front();
    for (VkFormat want : {VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB}) {
        const auto it =
            std::find_if(formats.begin(), formats.end(), [&](const VkSurfaceFormatKHR& f) {
                return f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
            });
        if (it != formats.end()) {
            format = *it;
            break;
        }
    }
    VkFormatProperties fp{};
    vk.vkGetPhysicalDeviceFormatProperties(physical, format.format, &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT))
        return error("Vulkan: " + ctx_.info.renderer + " cannot blit into the window's format (" +
                     format_name(format.format) + ")" + kSwapchainAdvice);

    vk.vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &n, nullptr);
    std::vector<VkPresentModeKHR> modes(n);
    if (n) vk.vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &n, modes.data());
    modes.resize(n);
    const auto offered = [&](VkPresentModeKHR m) {
        return std::find(modes.begin(), modes.end(), m) != modes.end();
    };
    // FIFO waits for the display and is always there; without vsync the
    // newest frame wins (MAILBOX) or tears in (IMMEDIATE).
    VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;
    if (!vsync_) {
        if (offered(VK_PRESENT_MODE_MAILBOX_KHR))
            mode = VK_PRESENT_MODE_MAILBOX_KHR;
        else if (offered(VK_PRESENT_MODE_IMMEDIATE_KHR))
            mode = VK_PRESENT_MODE_IMMEDIATE_KHR;
    }

    VkSwapchainCreateInfoKHR ci{};
    ci.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
    ci.surface = surface;
    ci.minImageCount = caps.maxImageCount ? std::min(caps.minImageCount + 1, caps.maxImageCount)
                                          : caps.minImageCount + 1;
    ci.imageFormat = format.format;
    ci.imageColorSpace = format.colorSpace;
    ci.imageExtent = extent;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                          ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                          : caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    for (VkCompositeAlphaFlagBitsKHR a :
         {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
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
    VkSwapchainKHR swapchain = VK_NULL_HANDLE;
    VkResult r = vk.vkCreateSwapchainKHR(device, &ci, nullptr, &swapchain);
    retire_swapchain(swapchain_);  // retired either way
    if (r != VK_SUCCESS) {
        return error(vk_error("vkCreateSwapchainKHR", r).message + " for a " +
                     std::to_string(extent.width) + "x" + std::to_string(extent.height) + " " +
                     format_name(format.format) + " window" + kSwapchainAdvice);
    }
    made.swapchain = OwnedSwapchain(vk, device, swapchain);
    vk.vkGetSwapchainImagesKHR(device, swapchain, &n, nullptr);
    made.images.resize(n);
    vk.vkGetSwapchainImagesKHR(device, swapchain, &n, made.images.data());
    VkSemaphoreCreateInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
    for (std::uint32_t i = 0; i < n; ++i) {
        VkSemaphore sem = VK_NULL_HANDLE;
        if (VkResult sr = vk.vkCreateSemaphore(device, &si, nullptr, &sem); sr != VK_SUCCESS)
            return vk_error("vkCreateSemaphore", sr);  // `made` goes with what it holds
        made.blitted.emplace_back(vk, device, sem);
    }
    swapchain_ = std::move(made);
    return true;
}

Result<std::optional<std::uint32_t>> Presenter::acquire_and_blit(VkImage frame, int width,
                                                                 int height) {
    const Vk& vk = ctx_.vk;
    const VkCommandBuffer cmd = ctx_.frame_cmd;
    // Minimised: GLFW on X11 keeps reporting the old size, so the
    // attribute decides; elsewhere the framebuffer has no area.
    if (glfwGetWindowAttrib(ctx_.window, GLFW_ICONIFIED) == GLFW_TRUE)
        return std::optional<std::uint32_t>{};
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(ctx_.window, &fw, &fh);
    if (fw <= 0 || fh <= 0) return std::optional<std::uint32_t>{};  // minimised
    if (!acquired_)
        return error(
            std::string("Vulkan: no acquire semaphore (an earlier frame failed to submit)") +
            kSwapchainAdvice);
    // A resized window gets a swapchain of its new size at once: not
    // every driver reports the old one out of date.
    if (stale_ || !swapchain_.swapchain || made_for_.width != std::uint32_t(fw) ||
        made_for_.height != std::uint32_t(fh)) {
        auto ok = remake_swapchain();
        if (!ok) return ok.error();
        if (!*ok) return std::optional<std::uint32_t>{};
    }
    std::uint32_t index = 0;
    for (int attempt = 0;; ++attempt) {
        if (!swapchain_.swapchain) return std::optional<std::uint32_t>{};
        const VkResult r =
            vk.vkAcquireNextImageKHR(ctx_.device, swapchain_.swapchain, kAcquireTimeoutNs,
                                     acquired_, VK_NULL_HANDLE, &index);
        if (r == VK_SUCCESS) break;
        // No image within the timeout (a hidden window): skip this
        // present; the semaphore was not signalled.
        if (r == VK_TIMEOUT || r == VK_NOT_READY) return std::optional<std::uint32_t>{};
        if (r == VK_SUBOPTIMAL_KHR) {  // acquired, semaphore pending: show it, then re-create
            stale_ = true;
            break;
        }
        if (r != VK_ERROR_OUT_OF_DATE_KHR)
            return error(vk_error("vkAcquireNextImageKHR", r).message + kSwapchainAdvice);
        if (attempt == 2)
            return std::optional<std::uint32_t>{};  // still changing: skip this present
        auto ok = remake_swapchain();
        if (!ok) return ok.error();
        if (!*ok) return std::optional<std::uint32_t>{};
    }
    const VkImage dst = swapchain_.images[index];
    const VkExtent2D e = swapchain_.extent;
    // The semaphore wait is at the transfer stage; the transition chains to it.
    ctx_.image_barrier(cmd, dst, 0, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {width, height, 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {static_cast<std::int32_t>(e.width), static_cast<std::int32_t>(e.height),
                          1};
    const bool same_size = e.width == std::uint32_t(width) && e.height == std::uint32_t(height);
    // Same size: texel for texel (sRGB decoded and encoded again, exact).
    vk.vkCmdBlitImage(cmd, frame, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                      same_size || !ctx_.can_blit_linear ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
    ctx_.image_barrier(cmd, dst, 0, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                       VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_ACCESS_TRANSFER_WRITE_BIT, 0,
                       VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
    return std::optional<std::uint32_t>{index};
}

Result<bool> Presenter::submit_and_present(std::uint32_t index) {
    const Vk& vk = ctx_.vk;
    const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = acquired_.address();
    si.pWaitDstStageMask = &wait_stage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &ctx_.frame_cmd;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = swapchain_.blitted[index].address();
    if (VkResult r = vk.vkQueueSubmit(ctx_.queue, 1, &si, ctx_.frame_fence); r != VK_SUCCESS) {
        forget_acquire();
        return vk_error("vkQueueSubmit", r);
    }
    VkPresentInfoKHR pi{};
    pi.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = swapchain_.blitted[index].address();
    pi.swapchainCount = 1;
    pi.pSwapchains = swapchain_.swapchain.address();
    pi.pImageIndices = &index;
    const VkResult presented = vk.vkQueuePresentKHR(ctx_.queue, &pi);
    const VkResult waited =
        vk.vkWaitForFences(ctx_.device, 1, ctx_.frame_fence.address(), VK_TRUE, UINT64_MAX);
    vk.vkResetFences(ctx_.device, 1, ctx_.frame_fence.address());
    if (waited != VK_SUCCESS) return vk_error("vkWaitForFences", waited);
    ++presents_;
    free_retired_swapchains();
    if (presented == VK_SUBOPTIMAL_KHR || presented == VK_ERROR_OUT_OF_DATE_KHR)
        stale_ = true;  // re-made next frame
    else if (presented != VK_SUCCESS)
        return error(vk_error("vkQueuePresentKHR", presented).message + kSwapchainAdvice);
    return true;
}

void Presenter::forget_acquire() {
    ctx_.vk.vkDeviceWaitIdle(ctx_.device);
    acquired_.reset();
    VkSemaphoreCreateInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
    VkSemaphore sem = VK_NULL_HANDLE;
    if (ctx_.vk.vkCreateSemaphore(ctx_.device, &si, nullptr, &sem) == VK_SUCCESS)
        acquired_ = OwnedSemaphore(ctx_.vk, ctx_.device, sem);
    stale_ = true;
}

// Retires a swapchain that may still have presents waiting on its
// semaphores (see RetiredSwapchain).
void Presenter::retire_swapchain(Swapchain& s) {
    if (s.swapchain) retired_.push_back({std::move(s), presents_ + kPresentsBeforeFreeing});
    s = {};
}

void Presenter::free_retired_swapchains() {
    for (auto it = retired_.begin(); it != retired_.end();)
        if (presents_ >= it->free_after) {
            it = retired_.erase(it);  // its swapchain and semaphores go with it
        } else {
            ++it;
        }
}

}  // namespace attitude::render::vk
