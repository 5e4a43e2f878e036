// The Vulkan backend's passes and pipelines: the frame's render pass per
// sample count and the targets it draws into, the resolve pass and the
// capture pass (vk_passes.cpp); the draw programs, their pipeline variants
// and descriptor sets (vk_pipelines.cpp). Every pipeline is made from one
// description (vk_pipeline_builder.hpp). Everything here but the targets
// lives until the device goes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "render/vk_context.hpp"

namespace attitude::render::vk {

enum class Program { Mesh = 0, Lines = 1, Triangles = 2, Ui = 3 };

// The frame's targets, made for a size and sample count (make_targets),
// owning their objects (the framebuffers go before the images they view);
// assigning {} frees them.
struct Targets {
    int width = 0, height = 0, samples = 0;
    ImageRes msaa_color, depth, color;  // color: the resolve target, or the only one with 1 sample
    OwnedFramebuffer framebuffer;
    OwnedFramebuffer resolve_framebuffer;  // with several samples: color, for the resolve pass
    VkRenderPass pass = VK_NULL_HANDLE;    // cached in Passes (render_pass)
    Buffer readback;
};

class Passes {
  public:
    explicit Passes(const Context& ctx) : ctx_(ctx) {}
    Passes(const Passes&) = delete;
    Passes& operator=(const Passes&) = delete;
    ~Passes() = default;  // everything here is owned (VkOwned, Buffer)

    // ---- set-up, in this order: the draw programs (vk_pipelines.cpp), the
    // resolve pass, and where the device stores from vertex shaders the
    // capture pass (vk_passes.cpp).
    Result<bool> init_draw();
    Result<bool> init_resolve();
    Result<bool> init_capture();

    // ---- frames (vk_passes.cpp) ----

    // As GL does: at most the device's maximum, and a count the device has
    // (GL allocates at least the samples asked for).
    int clamp_samples(int samples) const;
    // The targets of a width x height frame with `samples`, or an error
    // (what was made goes with it). `sampler`: bound with the multisampled
    // colour in the resolve pass's set.
    Result<Targets> make_targets(int width, int height, int samples, VkSampler sampler);
    // Records the resolve pass (init_resolve) into the frame's commands,
    // leaving it open: the device draws its interface over the resolved
    // frame (Program::Ui with after_resolve) and then ends it. The pass
    // clears to `clear`, the frame's clear colour, and resolves the whole
    // frame, or only `drawn_area` (Device::set_drawn_area) when given.
    void record_resolve(VkCommandBuffer cmd, const Targets& t, const Color& clear,
                        const std::optional<std::vector<Rect>>& drawn_area) const;

    // ---- draws (vk_pipelines.cpp) ----

    // The pipeline for this program and state at `samples`, made on first
    // use; after_resolve: for the resolve pass (one sample, no depth).
    Result<VkPipeline> pipeline(Program program, const DrawState& s, int samples,
                                bool after_resolve = false);
    VkPipelineLayout draw_layout() const { return draw_.layout; }
    // Set 0 for a chunk of the frame's stream (`buffer`, its Draw blocks) and
    // a texture (one of `textures`, or `white` for -1), made on first use.
    Result<VkDescriptorSet> draw_set(std::size_t chunk, VkBuffer buffer, TextureId texture,
                                     const std::map<TextureId, VulkanTexture>& textures,
                                     const VulkanTexture& white);
    // Its descriptor sets stay in their pools until the device goes; ids
    // are never reused, so none is looked up again.
    void forget_texture(TextureId texture);

    // ---- the capture (vk_passes.cpp) ----

    bool can_capture() const { return capture_.pipeline.get() != VK_NULL_HANDLE; }
    // Runs the capture pass over `vertex_count` vertices of `vertices` with
    // the uniforms `u`, storing their clip positions in `out` (`bytes`).
    Result<bool> capture(const DrawUniforms& u, VkBuffer vertices, std::uint32_t vertex_count,
                         VkBuffer out, VkDeviceSize bytes);

  private:
    // What every draw binds: set 0 (the Draw block and the base-colour
    // texture), its pipeline layout, and the programs' shaders.
    struct DrawPrograms {
        OwnedSetLayout set_layout;
        OwnedPipelineLayout layout;
        OwnedShaderModule mesh_vs, mesh_fs, overlay_vs, overlay_fs, ui_vs, ui_fs;
        OwnedShaderModule line_gs, line_fs;  // wide lines: wide_line.geom and .frag
    };
    // The resolve pass (init_resolve).
    struct ResolvePass {
        OwnedSetLayout set_layout;
        OwnedPipelineLayout layout;
        VkDescriptorSet set = VK_NULL_HANDLE;
        OwnedShaderModule vs, fs;
        OwnedRenderPass pass;
        OwnedPipeline pipeline;
    };
    // The capture of clip positions (init_capture): a vertex shader that
    // stores them, with rasterisation off.
    struct CapturePass {
        OwnedSetLayout set_layout;
        OwnedPipelineLayout layout;
        OwnedShaderModule vs;
        Buffer ubo;
        VkDescriptorSet set = VK_NULL_HANDLE;
        OwnedRenderPass pass;
        OwnedFramebuffer framebuffer;
        OwnedPipeline pipeline;
    };

    Result<VkRenderPass> render_pass(int samples);
    Result<VkDescriptorPool> add_pool(const VkDescriptorPoolCreateInfo& ci);
    Result<OwnedSetLayout> set_layout(const VkDescriptorSetLayoutBinding* bindings,
                                      std::uint32_t n) const;
    Result<OwnedPipelineLayout> pipeline_layout(VkDescriptorSetLayout set) const;
    Result<OwnedShaderModule> shader_module(const char* name) const;

    const Context& ctx_;
    DrawPrograms draw_;
    ResolvePass resolve_;
    CapturePass capture_;
    std::map<int, OwnedRenderPass> passes_;
    std::map<std::uint32_t, OwnedPipeline> pipelines_;
    // The resolve and capture passes' pools first (init), then the draw sets'.
    std::vector<OwnedDescriptorPool> pools_;
    VkDescriptorPool draw_pool_ =
        VK_NULL_HANDLE;               // the one draw sets come from now (owned in pools_)
    std::uint32_t sets_in_pool_ = 0;  // sets taken from draw_pool_
    std::map<std::pair<std::size_t, TextureId>, VkDescriptorSet> sets_;
};

}  // namespace attitude::render::vk
