// What the Vulkan backend makes from its context: memory of the right type,
// host-visible buffers mapped for life, device-local images with their views,
// sRGB textures (uploaded and mipmapped by a one-off command), and the
// submits and barriers every part records.
#include <algorithm>
#include <cstring>
#include <utility>

#include "render/vk_context.hpp"

namespace attitude::render::vk {

// ---- memory -----------------------------------------------------------------

Result<std::uint32_t> Context::memory_type(std::uint32_t bits, VkMemoryPropertyFlags need,
                                           VkMemoryPropertyFlags prefer) const {
    for (VkMemoryPropertyFlags want : {need | prefer, need})
        for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i)
            if ((bits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & want) == want)
                return i;
    return error("Vulkan: no suitable memory type on " + info.renderer);
}

Result<OwnedMemory> Context::allocate_memory(const VkMemoryRequirements& req,
                                             VkMemoryPropertyFlags need,
                                             VkMemoryPropertyFlags prefer) const {
    auto type = memory_type(req.memoryTypeBits, need, prefer);
    if (!type) return type.error();
    VkMemoryAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = *type;
    VkDeviceMemory allocated = VK_NULL_HANDLE;
    if (VkResult r = vk.vkAllocateMemory(device, &ai, nullptr, &allocated); r != VK_SUCCESS)
        return vk_error("vkAllocateMemory", r);
    return OwnedMemory(vk, device, allocated);
}

// Host-visible, coherent and mapped: uploads are memcpy (lavapipe's memory
// is all of one kind; a discrete GPU reads it over the bus, which is fine
// for models of this size).
Result<Buffer> Context::create_buffer(VkDeviceSize size, VkBufferUsageFlags usage) const {
    Buffer b;
    b.size = size;
    VkBufferCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    ci.size = size;
    ci.usage = usage;
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer buffer = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateBuffer(device, &ci, nullptr, &buffer); r != VK_SUCCESS)
        return vk_error("vkCreateBuffer", r);
    b.buffer = OwnedBuffer(vk, device, buffer);
    VkMemoryRequirements req{};
    vk.vkGetBufferMemoryRequirements(device, buffer, &req);
    auto allocated = allocate_memory(
        req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
        VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    if (!allocated) return allocated.error();
    b.memory = std::move(allocated).value();
    VkResult r = vk.vkBindBufferMemory(device, buffer, b.memory, 0);
    void* mapped = nullptr;
    if (r == VK_SUCCESS) r = vk.vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &mapped);
    if (r != VK_SUCCESS) return vk_error("allocating a buffer", r);
    b.mapped = static_cast<std::uint8_t*>(mapped);
    return b;
}

Result<ImageRes> Context::create_image(int width, int height, VkFormat format,
                                       VkImageUsageFlags usage, int samples, std::uint32_t levels,
                                       VkImageAspectFlags aspect) const {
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
    VkImage image = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateImage(device, &ci, nullptr, &image); r != VK_SUCCESS)
        return vk_error("vkCreateImage", r);
    im.image = OwnedImage(vk, device, image);
    VkMemoryRequirements req{};
    vk.vkGetImageMemoryRequirements(device, image, &req);
    auto allocated = allocate_memory(req, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    if (!allocated) return allocated.error();
    im.memory = std::move(allocated).value();
    VkResult r = vk.vkBindImageMemory(device, image, im.memory, 0);
    if (r == VK_SUCCESS) {
        VkImageViewCreateInfo vi{};
        vi.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
        vi.image = image;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = format;
        vi.subresourceRange = {aspect, 0, levels, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        r = vk.vkCreateImageView(device, &vi, nullptr, &view);
        if (r == VK_SUCCESS) im.view = OwnedImageView(vk, device, view);
    }
    if (r != VK_SUCCESS) return vk_error("allocating an image", r);
    return im;
}

// ---- commands ---------------------------------------------------------------

Result<bool> Context::submit_and_wait(VkCommandBuffer cmd, VkFence fence) const {
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    if (VkResult r = vk.vkQueueSubmit(queue, 1, &si, fence); r != VK_SUCCESS)
        return vk_error("vkQueueSubmit", r);
    VkResult r = vk.vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX);
    vk.vkResetFences(device, 1, &fence);
    if (r != VK_SUCCESS) return vk_error("vkWaitForFences", r);
    return true;
}

void Context::host_read_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags stage,
                                VkAccessFlags access) const {
    VkBufferMemoryBarrier b{};
    b.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
    b.srcAccessMask = access;
    b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = buffer;
    b.size = VK_WHOLE_SIZE;
    vk.vkCmdPipelineBarrier(cmd, stage, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &b, 0,
                            nullptr);
}

void Context::image_barrier(VkCommandBuffer cmd, VkImage image, std::uint32_t level,
                            std::uint32_t count, VkImageLayout from, VkImageLayout to,
                            VkAccessFlags src_access, VkAccessFlags dst_access,
                            VkPipelineStageFlags src, VkPipelineStageFlags dst) const {
    VkImageMemoryBarrier b{};
    b.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
    b.srcAccessMask = src_access;
    b.dstAccessMask = dst_access;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, level, count, 0, 1};
    vk.vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, 0, nullptr, 1, &b);
}

// ---- textures ---------------------------------------------------------------

// sRGB texels, mipmapped with linear filtering (glGenerateMipmap and
// GL_LINEAR_MIPMAP_LINEAR), or nearest with no mipmaps (GL_NEAREST).
Result<VulkanTexture> Context::make_texture(const TextureDesc& desc) const {
    const int width = desc.width, height = desc.height;
    const std::uint8_t* rgba = desc.srgb_rgba;
    const bool nearest = desc.nearest;
    if (width <= 0 || height <= 0 || !rgba)
        return error("Vulkan: a texture needs pixels and a positive size");
    std::uint32_t levels = 1;
    if (!nearest && can_mipmap)
        while ((std::max(width, height) >> levels) > 0)
            ++levels;
    VulkanTexture t;
    auto im = create_image(width, height, kColorFormat,
                           VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                               VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           1, levels, VK_IMAGE_ASPECT_COLOR_BIT);
    if (!im) return im.error();
    t.image = std::move(im).value();
    const VkDeviceSize bytes = VkDeviceSize(width) * VkDeviceSize(height) * 4;
    auto staging = create_buffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    if (!staging) return staging.error();
    std::memcpy(staging->mapped, rgba, bytes);
    const VkImage image = t.image.image;
    auto done = once([&](VkCommandBuffer cmd) {
        image_barrier(cmd, image, 0, levels, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height),
                            1};
        vk.vkCmdCopyBufferToImage(cmd, staging->buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                  1, &copy);
        int w = width, h = height;
        for (std::uint32_t level = 1; level < levels; ++level) {
            image_barrier(cmd, image, level - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
                          VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                          VK_PIPELINE_STAGE_TRANSFER_BIT);
            const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
            VkImageBlit blit{};
            blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 0, 1};
            blit.srcOffsets[1] = {w, h, 1};
            blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
            blit.dstOffsets[1] = {nw, nh, 1};
            // sRGB texels are decoded, averaged linearly and encoded again.
            vk.vkCmdBlitImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image,
                              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
            w = nw;
            h = nh;
        }
        if (levels > 1)
            image_barrier(cmd, image, 0, levels - 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_READ_BIT,
                          VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                          VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
        image_barrier(cmd, image, levels - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
                      VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
    });
    if (!done) return done.error();  // the staging buffer goes once the commands are done
    VkSamplerCreateInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
    si.magFilter = nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    si.minFilter = nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    si.mipmapMode = nearest ? VK_SAMPLER_MIPMAP_MODE_NEAREST : VK_SAMPLER_MIPMAP_MODE_LINEAR;
    const auto wrap = [](Wrap w) {
        switch (w) {
            case Wrap::Repeat:
                return VK_SAMPLER_ADDRESS_MODE_REPEAT;
            case Wrap::ClampToEdge:
                return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
            case Wrap::MirroredRepeat:
                return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
        }
        return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    };
    si.addressModeU = wrap(desc.wrap_s);
    si.addressModeV = wrap(desc.wrap_t);
    si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    si.minLod = 0.0f;
    si.maxLod = nearest ? 0.0f : VK_LOD_CLAMP_NONE;  // GL_NEAREST samples the base level only
    VkSampler sampler = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateSampler(device, &si, nullptr, &sampler); r != VK_SUCCESS)
        return vk_error("vkCreateSampler", r);
    t.sampler = OwnedSampler(vk, device, sampler);
    return t;
}

}  // namespace attitude::render::vk
