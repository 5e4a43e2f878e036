// The Vulkan backend's draw programs: set 0's layout, the pipeline layout
// and the shaders (init_draw), the pipeline variants by program, DrawState
// and samples, made on first use (described for make_pipeline,
// vk_pipeline_builder.hpp), and the descriptor sets that point at a chunk of
// the frame's stream and a texture.
#include <cstddef>
#include <cstring>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include "render/shaders.hpp"
#include "render/vk_passes.hpp"
#include "render/vk_pipeline_builder.hpp"

namespace attitude::render::vk {

namespace {

constexpr std::uint32_t kSetsPerPool = 64;

}  // namespace

// ---- layouts and shaders ----------------------------------------------------------

Result<OwnedSetLayout> Passes::set_layout(const VkDescriptorSetLayoutBinding* bindings,
                                          std::uint32_t n) const {
    VkDescriptorSetLayoutCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    ci.bindingCount = n;
    ci.pBindings = bindings;
    VkDescriptorSetLayout l = VK_NULL_HANDLE;
    if (VkResult r = ctx_.vk.vkCreateDescriptorSetLayout(ctx_.device, &ci, nullptr, &l);
        r != VK_SUCCESS)
        return vk_error("vkCreateDescriptorSetLayout", r);
    return OwnedSetLayout(ctx_.vk, ctx_.device, l);
}

Result<OwnedPipelineLayout> Passes::pipeline_layout(VkDescriptorSetLayout set) const {
    VkPipelineLayoutCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    ci.setLayoutCount = 1;
    ci.pSetLayouts = &set;
    VkPipelineLayout l = VK_NULL_HANDLE;
    if (VkResult r = ctx_.vk.vkCreatePipelineLayout(ctx_.device, &ci, nullptr, &l); r != VK_SUCCESS)
        return vk_error("vkCreatePipelineLayout", r);
    return OwnedPipelineLayout(ctx_.vk, ctx_.device, l);
}

Result<OwnedShaderModule> Passes::shader_module(const char* name) const {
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
    if (VkResult r = ctx_.vk.vkCreateShaderModule(ctx_.device, &ci, nullptr, &m); r != VK_SUCCESS)
        return error(std::string("Vulkan: ") + name + " is rejected (" + result_name(r) + ")");
    return OwnedShaderModule(ctx_.vk, ctx_.device, m);
}

// ---- the draw programs ------------------------------------------------------------

Result<bool> Passes::init_draw() {
    // Set 0: the Draw block (dynamic offset into the frame's stream) and
    // the base-colour texture.
    VkDescriptorSetLayoutBinding bindings[2]{};
    bindings[0] = {
        0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 1,
        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
        nullptr};
    bindings[1] = {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT,
                   nullptr};
    auto sl = set_layout(bindings, 2);
    if (!sl) return sl.error();
    draw_.set_layout = std::move(sl).value();
    auto pl = pipeline_layout(draw_.set_layout);
    if (!pl) return pl.error();
    draw_.layout = std::move(pl).value();

    for (auto [name, module] :
         {std::pair{"aircraft.vert", &draw_.mesh_vs}, std::pair{"aircraft.frag", &draw_.mesh_fs},
          std::pair{"overlay.vert", &draw_.overlay_vs},
          std::pair{"overlay.frag", &draw_.overlay_fs}, std::pair{"ui.vert", &draw_.ui_vs},
          std::pair{"ui.frag", &draw_.ui_fs}, std::pair{"wide_line.geom", &draw_.line_gs},
          std::pair{"wide_line.frag", &draw_.line_fs}}) {
        auto m = shader_module(name);
        if (!m) return m.error();
        *module = std::move(m).value();
    }
    return true;
}

// ---- pipelines --------------------------------------------------------------------

Result<VkPipeline> Passes::pipeline(Program program, const DrawState& s, int samples,
                                    bool after_resolve) {
    if (after_resolve) samples = 1;
    const std::uint32_t key = static_cast<std::uint32_t>(program) | (s.depth_test ? 4u : 0u) |
                              (s.depth_write ? 8u : 0u) | (s.cull_back_faces ? 16u : 0u) |
                              (s.blend ? 32u : 0u) | (after_resolve ? 64u : 0u) |
                              (static_cast<std::uint32_t>(samples) << 8);
    if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second.get();
    auto pass = after_resolve ? Result<VkRenderPass>(resolve_.pass) : render_pass(samples);
    if (!pass) return pass.error();
    const bool mesh = program == Program::Mesh, ui = program == Program::Ui;
    // Lines go through wide_line.geom (and are blended: their edges are a
    // coverage ramp), on every device: the geometry shader is enabled at
    // device creation (vk_context.cpp), which refuses a device without it.
    const bool lines = program == Program::Lines;

    const VkVertexInputAttributeDescription mesh_attributes[4] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)},
        {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(MeshVertex, color)},
        {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, texcoord)}};
    const VkVertexInputAttributeDescription line_attributes[2] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(LineVertex, position)},
        {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(LineVertex, color)}};
    // ImGui's packed colour: r in the low byte, i.e. R8G8B8A8 in memory.
    const VkVertexInputAttributeDescription ui_attributes[3] = {
        {0, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(UiVertex, x)},
        {1, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(UiVertex, u)},
        {2, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(UiVertex, rgba)}};
    using Attributes = std::span<const VkVertexInputAttributeDescription>;
    const Attributes attributes = mesh ? Attributes(mesh_attributes)
                                  : ui ? Attributes(ui_attributes)
                                       : Attributes(line_attributes);
    const std::uint32_t stride = mesh ? std::uint32_t{sizeof(MeshVertex)}
                                 : ui ? std::uint32_t{sizeof(UiVertex)}
                                      : std::uint32_t{sizeof(LineVertex)};

    const VkShaderModule fragment_shader = mesh    ? draw_.mesh_fs
                                           : ui    ? draw_.ui_fs
                                           : lines ? draw_.line_fs
                                                   : draw_.overlay_fs;
    // The resolve pass has no depth attachment.
    const std::optional<DepthTest> depth =
        after_resolve ? std::nullopt
                      : std::optional(DepthTest{.test = s.depth_test, .write = s.depth_write});
    auto made = make_pipeline(
        ctx_,
        {.layout = draw_.layout,
         .render_pass = *pass,
         .vertex_shader = mesh ? draw_.mesh_vs
                          : ui ? draw_.ui_vs
                               : draw_.overlay_vs,
         .fragment_shader = fragment_shader,
         .geometry_shader = lines ? draw_.line_gs.get() : VK_NULL_HANDLE,
         .vertex_stride = stride,
         .attributes = attributes,
         .topology = lines ? VK_PRIMITIVE_TOPOLOGY_LINE_LIST : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST,
         .cull = s.cull_back_faces ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE,
         .samples = samples,
         .depth = depth,
         .blend = s.blend || lines});
    if (!made) return made.error();
    const VkPipeline p = *made;
    pipelines_[key] = std::move(made).value();
    return p;
}

// ---- descriptor sets --------------------------------------------------------------

Result<VkDescriptorPool> Passes::add_pool(const VkDescriptorPoolCreateInfo& ci) {
    VkDescriptorPool pool = VK_NULL_HANDLE;
    if (VkResult r = ctx_.vk.vkCreateDescriptorPool(ctx_.device, &ci, nullptr, &pool);
        r != VK_SUCCESS)
        return vk_error("vkCreateDescriptorPool", r);
    pools_.emplace_back(ctx_.vk, ctx_.device, pool);
    return pool;
}

Result<VkDescriptorSet> Passes::draw_set(std::size_t chunk, VkBuffer buffer, TextureId texture,
                                         const std::map<TextureId, VulkanTexture>& textures,
                                         const VulkanTexture& white) {
    const auto key = std::pair{chunk, texture};
    if (auto it = sets_.find(key); it != sets_.end()) return it->second;
    // From a pool of draw sets of its own: the resolve and capture passes'
    // pools (one set each, no dynamic uniforms) are in pools_ too, and a
    // draw set taken from one of them is out of that pool's limits (which
    // lavapipe does not enforce, but GPU drivers do).
    if (!draw_pool_ || sets_in_pool_ == kSetsPerPool) {
        VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, kSetsPerPool},
                                         {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kSetsPerPool}};
        VkDescriptorPoolCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        ci.maxSets = kSetsPerPool;
        ci.poolSizeCount = 2;
        ci.pPoolSizes = sizes;
        auto pool = add_pool(ci);
        if (!pool) return pool.error();
        draw_pool_ = *pool;
        sets_in_pool_ = 0;
    }
    VkDescriptorSetAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    ai.descriptorPool = draw_pool_;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = draw_.set_layout.address();
    VkDescriptorSet set = VK_NULL_HANDLE;
    if (VkResult r = ctx_.vk.vkAllocateDescriptorSets(ctx_.device, &ai, &set); r != VK_SUCCESS)
        return vk_error("vkAllocateDescriptorSets", r);
    ++sets_in_pool_;
    const VulkanTexture& t = texture >= 0 ? textures.at(texture) : white;
    VkDescriptorBufferInfo ubo{buffer, 0, sizeof(DrawUniforms)};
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
    ctx_.vk.vkUpdateDescriptorSets(ctx_.device, 2, writes, 0, nullptr);
    sets_[key] = set;
    return set;
}

void Passes::forget_texture(TextureId texture) {
    std::erase_if(sets_, [texture](const auto& entry) { return entry.first.second == texture; });
}

}  // namespace attitude::render::vk
