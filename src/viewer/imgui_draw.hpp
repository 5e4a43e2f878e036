// Dear ImGui through the project's device interface: its draw data becomes a
// render::UiDrawList and its font atlas a device texture, so that the panels
// go through the same verbs on OpenGL and on Vulkan and no device knows ImGui.
#pragma once

#include "core/result.hpp"
#include "render/device.hpp"

struct ImDrawData;

namespace attitude::viewer {

// ImGui's draw lists merged into one list in framebuffer pixels: positions and
// clip rectangles move by -DisplayPos and scale by FramebufferScale (high DPI:
// ImGui lays out in screen coordinates, the frame is drawn in pixels). Clip
// rectangles are clamped to the framebuffer and empty commands dropped.
render::UiDrawList to_ui_draw_list(const ImDrawData& data);

// Builds the current context's font atlas as RGBA32, uploads it with
// Device::create_texture and stores the TextureId in io.Fonts->TexID.
Result<render::TextureId> upload_font_atlas(render::Device& device);

// The TextureId an ImTextureID stands for (-1 for none) and back; 0 is a
// valid TextureId, so the pointer holds id + 1.
render::TextureId texture_of(void* imgui_texture);
void* imgui_texture(render::TextureId id);

}  // namespace attitude::viewer
