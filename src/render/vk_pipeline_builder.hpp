// The Vulkan backend's one description of a graphics pipeline: the resolve
// and capture passes (vk_passes.cpp) and every draw variant
// (vk_pipelines.cpp) are made from it (make_pipeline), each naming only how
// it differs from the defaults here. What no pipeline of ours varies is
// written once, in vk_pipeline_builder.cpp: one viewport and scissor, set
// per draw (dynamic state); filled polygons, counter-clockwise front faces
// (the top of vk_device.cpp says why), lines 1 wide (the wide lines are
// made by wide_line.geom); the depth test LESS; blending source over.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "render/vk_context.hpp"

namespace attitude::render::vk {

// The depth state of a pipeline whose render pass has a depth attachment.
struct DepthTest {
    bool test = false;
    bool write = false;  // only with the test, as on GL
};

// Set what differs with designated initialisers, in this order:
// `{.layout = ..., .render_pass = ..., .vertex_shader = ..., .samples = 4}`.
struct PipelineDesc {
    // Names the pipeline in the error: "vkCreateGraphicsPipelines (what)".
    const char* what = nullptr;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkRenderPass render_pass = VK_NULL_HANDLE;
    // A vertex shader always; a fragment and a geometry shader where given.
    VkShaderModule vertex_shader = VK_NULL_HANDLE;
    VkShaderModule fragment_shader = VK_NULL_HANDLE;
    VkShaderModule geometry_shader = VK_NULL_HANDLE;
    // One vertex buffer, binding 0, of `vertex_stride` bytes a vertex with
    // these attributes; no vertex input when there are none (the resolve
    // pass makes its triangle from gl_VertexIndex).
    std::uint32_t vertex_stride = 0;
    std::span<const VkVertexInputAttributeDescription> attributes = {};
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    // The vertex stage only, for what it stores (the capture pass): no
    // viewport, multisample, depth, blend or dynamic state, which Vulkan
    // ignores without rasterisation.
    bool rasterizer_discard = false;
    VkCullModeFlagBits cull = VK_CULL_MODE_NONE;
    int samples = 1;
    std::optional<DepthTest> depth = std::nullopt;  // none: the render pass has no depth attachment
    bool blend = false;                             // source over, straight alpha
};

// The pipeline `desc` describes, or vkCreateGraphicsPipelines' error.
Result<OwnedPipeline> make_pipeline(const Context& ctx, const PipelineDesc& desc);

}  // namespace attitude::render::vk
