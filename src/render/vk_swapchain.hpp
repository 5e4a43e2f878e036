// The Vulkan window device's presentation (vk_swapchain.cpp): the window's
// swapchain, made again when the window changes size or the driver says so,
// the swapchains it replaced until their presents are done, and the acquire,
// blit, submit and present of each frame.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "render/vk_context.hpp"

namespace attitude::render::vk {

// The window's swapchain. Its images are written by a blit from the frame's
// resolved target only; each has its own "blit done" semaphore, since an
// image is acquired again only after its last present has consumed it.
// Owns the swapchain and the semaphores; assigning {} frees them.
struct Swapchain {
    OwnedSwapchain swapchain;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{0, 0};
    std::vector<VkImage> images;  // the swapchain's own: they go with it
    std::vector<OwnedSemaphore> blitted;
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

// Presents the frames of ctx.window (the window device's; opened with
// GLFW_NO_API) on ctx.surface, from ctx.queue.
class Presenter {
  public:
    Presenter(const Context& ctx, bool vsync) : ctx_(ctx), vsync_(vsync) {}
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;
    // The swapchains, retired ones too, go with it: at teardown no later
    // present comes to wait for, and the device has been waited idle.
    ~Presenter() = default;

    // The acquire semaphore and the first swapchain.
    Result<bool> init();

    // Acquires a swapchain image and records the blit of the resolved frame
    // into it (scaled, filtered, when the sizes differ). No image (nothing to
    // present) when the window has no area or stays out of date. `frame`:
    // the resolved image, width x height, in TRANSFER_SRC; the blit goes
    // into ctx.frame_cmd.
    Result<std::optional<std::uint32_t>> acquire_and_blit(VkImage frame, int width, int height);
    // Submits the frame after the acquire, presents once the blit is done,
    // and waits for the frame (one frame in flight, as headless).
    Result<bool> submit_and_present(std::uint32_t index);
    // An image was acquired but its frame cannot be submitted: the acquire
    // semaphore stays signalled (or pending) and the image acquired. A new
    // semaphore replaces it, so the next acquire does not signal one that is
    // already signalled, and the swapchain is re-made (retiring the image).
    void forget_acquire();

  private:
    Result<bool> remake_swapchain();
    void retire_swapchain(Swapchain& s);
    void free_retired_swapchains();

    const Context& ctx_;
    bool vsync_ = true;
    Swapchain swapchain_;
    VkExtent2D made_for_{0, 0};  // the framebuffer size the swapchain was made for
    bool stale_ = false;         // suboptimal or out of date: re-make before the next acquire
    OwnedSemaphore acquired_;
    std::vector<RetiredSwapchain> retired_;  // freed kPresentsBeforeFreeing presents later
    std::uint64_t presents_ = 0;             // frames presented and waited for
};

}  // namespace attitude::render::vk
