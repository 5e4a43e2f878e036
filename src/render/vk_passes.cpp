// The Vulkan backend's passes: the resolve and capture passes (made, and
// recorded or run), and the frame's render pass per sample count with the
// targets it draws into.
#include "render/vk_passes.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>
#include <utility>

#include "render/frame_checks.hpp"
#include "render/vk_pipeline_builder.hpp"

namespace attitude::render::vk {

// ---- set-up -----------------------------------------------------------------------

// The multisample resolve as a draw of ours (shaders/resolve.*), as on
// OpenGL, not the render pass's resolve attachment: lavapipe resolves
// those with blit shaders that LLVM compiles again in every process,
// about 50 ms of a one-shot frame, where this pipeline's shaders come
// out of Mesa's cache. A pass of its own after the frame's: the
// multisampled colour, sampled (texelFetch per sample), into the
// single-sampled target. Same bytes as before on lavapipe.
Result<bool> Passes::init_resolve() {
    const Vk& vk = ctx_.vk;
    const VkDevice device = ctx_.device;
    VkDescriptorSetLayoutBinding binding{2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                                         VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    auto sl = set_layout(&binding, 1);
    if (!sl) return sl.error();
    resolve_.set_layout = std::move(sl).value();
    auto pl = pipeline_layout(resolve_.set_layout);
    if (!pl) return pl.error();
    resolve_.layout = std::move(pl).value();
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
    VkDescriptorPoolCreateInfo dp{};
    dp.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    dp.maxSets = 1;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    auto pool = add_pool(dp);
    if (!pool) return pool.error();
    VkDescriptorSetAllocateInfo da{};
    da.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    da.descriptorPool = *pool;
    da.descriptorSetCount = 1;
    da.pSetLayouts = resolve_.set_layout.address();
    if (VkResult r = vk.vkAllocateDescriptorSets(device, &da, &resolve_.set); r != VK_SUCCESS)
        return vk_error("vkAllocateDescriptorSets", r);
    for (auto [name, module] :
         {std::pair{"resolve.vert", &resolve_.vs}, std::pair{"resolve.frag", &resolve_.fs}}) {
        auto m = shader_module(name);
        if (!m) return m.error();
        *module = std::move(m).value();
    }

    // One single-sampled colour attachment, every pixel written, left
    // in TRANSFER_SRC for end_frame's copy or blit.
    VkAttachmentDescription a{};
    a.format = kColorFormat;
    a.samples = VK_SAMPLE_COUNT_1_BIT;
    // Cleared: record_resolve may draw only where the frame's draws reached.
    a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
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
    VkRenderPass pass = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateRenderPass(device, &rp, nullptr, &pass); r != VK_SUCCESS)
        return vk_error("vkCreateRenderPass", r);
    resolve_.pass = OwnedRenderPass(vk, device, pass);

    // No vertex input: the triangle comes from the vertex index; one
    // sample, no depth, no blending (every pixel is written).
    auto made = make_pipeline(ctx_, {.what = "resolve",
                                     .layout = resolve_.layout,
                                     .render_pass = resolve_.pass,
                                     .vertex_shader = resolve_.vs,
                                     .fragment_shader = resolve_.fs});
    if (!made) return made.error();
    resolve_.pipeline = std::move(made).value();
    return true;
}

Result<bool> Passes::init_capture() {
    const Vk& vk = ctx_.vk;
    const VkDevice device = ctx_.device;
    VkDescriptorSetLayoutBinding bindings[2]{};
    bindings[0] = {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr};
    bindings[1] = {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr};
    auto sl = set_layout(bindings, 2);
    if (!sl) return sl.error();
    capture_.set_layout = std::move(sl).value();
    auto pl = pipeline_layout(capture_.set_layout);
    if (!pl) return pl.error();
    capture_.layout = std::move(pl).value();
    auto vs = shader_module("capture.vert");
    if (!vs) return vs.error();
    capture_.vs = std::move(vs).value();
    auto ubo = ctx_.create_buffer(sizeof(DrawUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!ubo) return ubo.error();
    capture_.ubo = std::move(ubo).value();
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
    VkDescriptorPoolCreateInfo dp{};
    dp.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    dp.maxSets = 1;
    dp.poolSizeCount = 2;
    dp.pPoolSizes = sizes;
    auto pool = add_pool(dp);
    if (!pool) return pool.error();
    VkDescriptorSetAllocateInfo da{};
    da.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    da.descriptorPool = *pool;
    da.descriptorSetCount = 1;
    da.pSetLayouts = capture_.set_layout.address();
    if (VkResult r = vk.vkAllocateDescriptorSets(device, &da, &capture_.set); r != VK_SUCCESS)
        return vk_error("vkAllocateDescriptorSets", r);

    // A render pass with no attachments: the capture draws nothing.
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    VkRenderPassCreateInfo rp{};
    rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    VkRenderPass pass = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateRenderPass(device, &rp, nullptr, &pass); r != VK_SUCCESS)
        return vk_error("vkCreateRenderPass", r);
    capture_.pass = OwnedRenderPass(vk, device, pass);
    VkFramebufferCreateInfo fb{};
    fb.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
    fb.renderPass = capture_.pass;
    fb.width = fb.height = fb.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateFramebuffer(device, &fb, nullptr, &framebuffer); r != VK_SUCCESS)
        return vk_error("vkCreateFramebuffer", r);
    capture_.framebuffer = OwnedFramebuffer(vk, device, framebuffer);

    // The clip positions of the mesh's vertices, stored by the vertex
    // shader: one point per vertex, and nothing rasterised.
    const VkVertexInputAttributeDescription position{0, 0, VK_FORMAT_R32G32B32_SFLOAT,
                                                     offsetof(MeshVertex, position)};
    auto made = make_pipeline(ctx_, {.what = "capture",
                                     .layout = capture_.layout,
                                     .render_pass = capture_.pass,
                                     .vertex_shader = capture_.vs,
                                     .vertex_stride = sizeof(MeshVertex),
                                     .attributes = {&position, 1},
                                     .topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST,
                                     .rasterizer_discard = true});
    if (!made) return made.error();
    capture_.pipeline = std::move(made).value();
    return true;
}

// ---- the resolve pass, recorded ---------------------------------------------------

void Passes::record_resolve(VkCommandBuffer cmd, const Targets& t, const Color& clear,
                            const std::optional<std::vector<Rect>>& drawn_area) const {
    const Vk& vk = ctx_.vk;
    VkClearValue cleared{};
    cleared.color = {{clear.r, clear.g, clear.b, clear.a}};
    VkRenderPassBeginInfo rp{};
    rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
    rp.renderPass = resolve_.pass;
    rp.framebuffer = t.resolve_framebuffer;
    rp.renderArea = {{0, 0},
                     {static_cast<std::uint32_t>(t.width), static_cast<std::uint32_t>(t.height)}};
    rp.clearValueCount = 1;
    rp.pClearValues = &cleared;
    vk.vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_.pipeline);
    const VkViewport viewport{0, 0, float(t.width), float(t.height), 0.0f, 1.0f};
    vk.vkCmdSetViewport(cmd, 0, 1, &viewport);
    vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_.layout, 0, 1,
                               &resolve_.set, 0, nullptr);
    if (!drawn_area) {
        vk.vkCmdSetScissor(cmd, 0, 1, &rp.renderArea);
        vk.vkCmdDraw(cmd, 3, 1, 0, 0);
        return;
    }
    // Only where the frame's draws reached; the pass's clear elsewhere.
    for (const Rect& r : *drawn_area) {
        const PixelBox box = clamped_to_frame(r, t.width, t.height);
        if (box.empty()) continue;
        const VkRect2D scissor{{box.x0, box.y0},
                               {static_cast<std::uint32_t>(box.x1 - box.x0),
                                static_cast<std::uint32_t>(box.y1 - box.y0)}};
        vk.vkCmdSetScissor(cmd, 0, 1, &scissor);
        vk.vkCmdDraw(cmd, 3, 1, 0, 0);
    }
}

// ---- frame targets ----------------------------------------------------------------

int Passes::clamp_samples(int samples) const {
    const VkPhysicalDeviceLimits& limits = ctx_.limits;
    const VkSampleCountFlags counts =
        limits.framebufferColorSampleCounts & limits.framebufferDepthSampleCounts;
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

Result<VkRenderPass> Passes::render_pass(int samples) {
    if (auto it = passes_.find(samples); it != passes_.end()) return it->second.get();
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
    a[0].finalLayout =
        msaa ? VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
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
                                                   VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    VkSubpassDependency deps[2]{};
    // The previous frame's copy and attachment writes before this one's.
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = attachment_stages | VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[0].dstStageMask = attachment_stages;
    deps[0].srcAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    deps[0].dstAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
        VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    // The only colour before end_frame copies it, or the multisampled
    // one before the resolve pass samples it.
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].dstStageMask =
        msaa ? VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT : VK_PIPELINE_STAGE_TRANSFER_BIT;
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
    if (VkResult r = ctx_.vk.vkCreateRenderPass(ctx_.device, &ci, nullptr, &pass); r != VK_SUCCESS)
        return vk_error("vkCreateRenderPass", r);
    passes_[samples] = OwnedRenderPass(ctx_.vk, ctx_.device, pass);
    return pass;
}

Result<Targets> Passes::make_targets(int width, int height, int samples, VkSampler sampler) {
    Targets t;
    const Vk& vk = ctx_.vk;
    const VkPhysicalDeviceLimits& limits = ctx_.limits;
    // Larger than the device's images or framebuffers: refused with the
    // limit, before anything is made (vkCreateImage's behaviour is
    // undefined past maxImageDimension2D).
    const std::uint32_t max_width =
        std::min(limits.maxImageDimension2D, limits.maxFramebufferWidth);
    const std::uint32_t max_height =
        std::min(limits.maxImageDimension2D, limits.maxFramebufferHeight);
    if (std::uint32_t(width) > max_width || std::uint32_t(height) > max_height)
        return error("Vulkan: a frame of " + std::to_string(width) + "x" + std::to_string(height) +
                     " is larger than " + ctx_.info.renderer + " allows (maxImageDimension2D " +
                     std::to_string(limits.maxImageDimension2D) + ", maxFramebufferWidth " +
                     std::to_string(limits.maxFramebufferWidth) + ", maxFramebufferHeight " +
                     std::to_string(limits.maxFramebufferHeight) + ")");
    auto pass = render_pass(samples);
    if (!pass) return pass.error();
    t.pass = *pass;
    const auto where = [&] {
        return " (" + std::to_string(width) + "x" + std::to_string(height) + ", " +
               std::to_string(samples) + " samples)";
    };
    if (samples > 1) {
        auto c = ctx_.create_image(width, height, kColorFormat,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                   samples, 1, VK_IMAGE_ASPECT_COLOR_BIT);
        if (!c) return error(c.error().message + where());
        t.msaa_color = std::move(c).value();
    }
    auto d =
        ctx_.create_image(width, height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                          samples, 1, VK_IMAGE_ASPECT_DEPTH_BIT);
    if (!d) return error(d.error().message + where());
    t.depth = std::move(d).value();
    auto c =
        ctx_.create_image(width, height, kColorFormat,
                          VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, 1,
                          1, VK_IMAGE_ASPECT_COLOR_BIT);
    if (!c) return error(c.error().message + where());
    t.color = std::move(c).value();
    VkImageView views[2] = {samples > 1 ? t.msaa_color.view : t.color.view, t.depth.view};
    VkFramebufferCreateInfo fb{};
    fb.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
    fb.renderPass = t.pass;
    fb.attachmentCount = 2;
    fb.pAttachments = views;
    fb.width = static_cast<std::uint32_t>(width);
    fb.height = static_cast<std::uint32_t>(height);
    fb.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateFramebuffer(ctx_.device, &fb, nullptr, &framebuffer);
        r != VK_SUCCESS)
        return error(vk_error("vkCreateFramebuffer", r).message + where());
    t.framebuffer = OwnedFramebuffer(vk, ctx_.device, framebuffer);
    if (samples > 1) {
        fb.renderPass = resolve_.pass;
        fb.attachmentCount = 1;
        fb.pAttachments = t.color.view.address();
        if (VkResult r = vk.vkCreateFramebuffer(ctx_.device, &fb, nullptr, &framebuffer);
            r != VK_SUCCESS)
            return error(vk_error("vkCreateFramebuffer", r).message + where());
        t.resolve_framebuffer = OwnedFramebuffer(vk, ctx_.device, framebuffer);
        // No frame is in flight here (begin_frame), so the set may change.
        VkDescriptorImageInfo image{sampler, t.msaa_color.view,
                                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkWriteDescriptorSet w{};
        w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        w.dstSet = resolve_.set;
        w.dstBinding = 2;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        w.pImageInfo = &image;
        vk.vkUpdateDescriptorSets(ctx_.device, 1, &w, 0, nullptr);
    }
    auto rb = ctx_.create_buffer(VkDeviceSize(width) * VkDeviceSize(height) * 4,
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    if (!rb) return rb.error();
    t.readback = std::move(rb).value();
    t.width = width;
    t.height = height;
    t.samples = samples;
    return t;
}

// ---- the capture, run ------------------------------------------------------------

Result<bool> Passes::capture(const DrawUniforms& u, VkBuffer vertices, std::uint32_t vertex_count,
                             VkBuffer out, VkDeviceSize bytes) {
    const Vk& vk = ctx_.vk;
    std::memcpy(capture_.ubo.mapped, &u, sizeof u);
    VkDescriptorBufferInfo ubo{capture_.ubo.buffer, 0, sizeof(DrawUniforms)};
    VkDescriptorBufferInfo ssbo{out, 0, bytes};
    VkWriteDescriptorSet writes[2]{};
    for (auto& w : writes) {
        w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        w.dstSet = capture_.set;
        w.descriptorCount = 1;
    }
    writes[0].dstBinding = 0;
    writes[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    writes[0].pBufferInfo = &ubo;
    writes[1].dstBinding = 2;
    writes[1].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[1].pBufferInfo = &ssbo;
    vk.vkUpdateDescriptorSets(ctx_.device, 2, writes, 0, nullptr);
    return ctx_.once([&](VkCommandBuffer cmd) {
        VkRenderPassBeginInfo rp{};
        rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
        rp.renderPass = capture_.pass;
        rp.framebuffer = capture_.framebuffer;
        rp.renderArea = {{0, 0}, {1, 1}};
        vk.vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
        vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, capture_.pipeline);
        vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, capture_.layout, 0, 1,
                                   &capture_.set, 0, nullptr);
        const VkDeviceSize zero = 0;
        vk.vkCmdBindVertexBuffers(cmd, 0, 1, &vertices, &zero);
        vk.vkCmdDraw(cmd, vertex_count, 1, 0, 0);
        vk.vkCmdEndRenderPass(cmd);
        ctx_.host_read_barrier(cmd, out, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT,
                               VK_ACCESS_SHADER_WRITE_BIT);
    });
}

}  // namespace attitude::render::vk
