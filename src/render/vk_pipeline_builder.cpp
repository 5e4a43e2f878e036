// A graphics pipeline from its description (vk_pipeline_builder.hpp): the
// states that depend on the description, one function each, then the
// create-info that points at them, its parts in the order Vulkan lists them.
#include "render/vk_pipeline_builder.hpp"

#include <array>
#include <initializer_list>
#include <string>
#include <utility>

namespace attitude::render::vk {

namespace {

// The stages whose shaders are given, vertex first; in `stages`, returning
// how many there are.
std::uint32_t shader_stages(const PipelineDesc& desc,
                            std::array<VkPipelineShaderStageCreateInfo, 3>& stages) {
    std::uint32_t count = 0;
    for (const auto& [stage, module] :
         {std::pair{VK_SHADER_STAGE_VERTEX_BIT, desc.vertex_shader},
          std::pair{VK_SHADER_STAGE_FRAGMENT_BIT, desc.fragment_shader},
          std::pair{VK_SHADER_STAGE_GEOMETRY_BIT, desc.geometry_shader}}) {
        if (module == VK_NULL_HANDLE) continue;
        VkPipelineShaderStageCreateInfo& st = stages[count++];
        st.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        st.stage = stage;
        st.module = module;
        st.pName = "main";
    }
    return count;
}

VkPipelineRasterizationStateCreateInfo rasterization_state(const PipelineDesc& desc) {
    VkPipelineRasterizationStateCreateInfo rs{};
    rs.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
    rs.rasterizerDiscardEnable = desc.rasterizer_discard ? VK_TRUE : VK_FALSE;
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = desc.cull;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // see the top of vk_device.cpp
    rs.lineWidth = 1.0f;
    return rs;
}

VkPipelineDepthStencilStateCreateInfo depth_stencil_state(const DepthTest& depth) {
    VkPipelineDepthStencilStateCreateInfo ds{};
    ds.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
    ds.depthTestEnable = depth.test ? VK_TRUE : VK_FALSE;
    // Like GL, no depth writes without the depth test.
    ds.depthWriteEnable = depth.test && depth.write ? VK_TRUE : VK_FALSE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    ds.maxDepthBounds = 1.0f;
    return ds;
}

// The one colour attachment's blending. The factors are set with blending
// off too, where Vulkan ignores them.
VkPipelineColorBlendAttachmentState blend_attachment(const PipelineDesc& desc) {
    VkPipelineColorBlendAttachmentState blend{};
    blend.blendEnable = desc.blend ? VK_TRUE : VK_FALSE;
    blend.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blend.colorBlendOp = VK_BLEND_OP_ADD;
    blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blend.alphaBlendOp = VK_BLEND_OP_ADD;
    blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                           VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    return blend;
}

}  // namespace

Result<OwnedPipeline> make_pipeline(const Context& ctx, const PipelineDesc& desc) {
    std::array<VkPipelineShaderStageCreateInfo, 3> stages{};
    const std::uint32_t stage_count = shader_stages(desc, stages);

    const VkVertexInputBindingDescription binding{0, desc.vertex_stride,
                                                  VK_VERTEX_INPUT_RATE_VERTEX};
    VkPipelineVertexInputStateCreateInfo vi{};
    vi.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
    if (!desc.attributes.empty()) {
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = static_cast<std::uint32_t>(desc.attributes.size());
        vi.pVertexAttributeDescriptions = desc.attributes.data();
    }

    VkPipelineInputAssemblyStateCreateInfo ia{};
    ia.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
    ia.topology = desc.topology;

    VkPipelineViewportStateCreateInfo vp{};
    vp.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
    vp.viewportCount = 1;
    vp.scissorCount = 1;

    const VkPipelineRasterizationStateCreateInfo rs = rasterization_state(desc);

    VkPipelineMultisampleStateCreateInfo ms{};
    ms.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
    ms.rasterizationSamples = static_cast<VkSampleCountFlagBits>(desc.samples);

    // Pointed at only where the render pass has a depth attachment (desc.depth).
    const VkPipelineDepthStencilStateCreateInfo ds =
        depth_stencil_state(desc.depth.value_or(DepthTest{}));

    const VkPipelineColorBlendAttachmentState blend = blend_attachment(desc);
    VkPipelineColorBlendStateCreateInfo cb{};
    cb.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
    cb.attachmentCount = 1;
    cb.pAttachments = &blend;

    const VkDynamicState dynamic[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy{};
    dy.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO;
    dy.dynamicStateCount = 2;
    dy.pDynamicStates = dynamic;

    const bool rasterized = !desc.rasterizer_discard;
    VkGraphicsPipelineCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
    ci.stageCount = stage_count;
    ci.pStages = stages.data();
    ci.pVertexInputState = &vi;
    ci.pInputAssemblyState = &ia;
    ci.pViewportState = rasterized ? &vp : nullptr;
    ci.pRasterizationState = &rs;
    ci.pMultisampleState = rasterized ? &ms : nullptr;
    ci.pDepthStencilState = rasterized && desc.depth ? &ds : nullptr;
    ci.pColorBlendState = rasterized ? &cb : nullptr;
    ci.pDynamicState = rasterized ? &dy : nullptr;
    ci.layout = desc.layout;
    ci.renderPass = desc.render_pass;
    VkPipeline p = VK_NULL_HANDLE;
    if (VkResult r =
            ctx.vk.vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &ci, nullptr, &p);
        r != VK_SUCCESS) {
        const std::string call = desc.what
                                     ? std::string("vkCreateGraphicsPipelines (") + desc.what + ")"
                                     : std::string("vkCreateGraphicsPipelines");
        return vk_error(call.c_str(), r);
    }
    return OwnedPipeline(ctx.vk, ctx.device, p);
}

}  // namespace attitude::render::vk
