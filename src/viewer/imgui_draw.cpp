#include "viewer/imgui_draw.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace attitude::viewer {

render::TextureId texture_of(void* imgui_texture) {
    return static_cast<render::TextureId>(reinterpret_cast<std::intptr_t>(imgui_texture)) - 1;
}

void* imgui_texture(render::TextureId id) {
    return reinterpret_cast<void*>(static_cast<std::intptr_t>(id) + 1);
}

render::UiDrawList to_ui_draw_list(const ImDrawData& data) {
    render::UiDrawList out;
    if (!data.Valid || data.CmdListsCount == 0) return out;
    const ImVec2 origin = data.DisplayPos, scale = data.FramebufferScale;
    const int frame_w = static_cast<int>(std::lround(data.DisplaySize.x * scale.x));
    const int frame_h = static_cast<int>(std::lround(data.DisplaySize.y * scale.y));
    out.vertices.reserve(static_cast<std::size_t>(data.TotalVtxCount));
    out.indices.reserve(static_cast<std::size_t>(data.TotalIdxCount));
    for (int n = 0; n < data.CmdListsCount; ++n) {
        const ImDrawList& list = *data.CmdLists[n];
        const auto vertex_base = static_cast<std::uint32_t>(out.vertices.size());
        const auto index_base = static_cast<std::uint32_t>(out.indices.size());
        for (const ImDrawVert& v : list.VtxBuffer)
            out.vertices.push_back({(v.pos.x - origin.x) * scale.x, (v.pos.y - origin.y) * scale.y,
                                    v.uv.x, v.uv.y, v.col});
        for (const ImDrawIdx i : list.IdxBuffer)
            out.indices.push_back(i);
        for (const ImDrawCmd& cmd : list.CmdBuffer) {
            // No user callbacks are installed; ImDrawCallback_ResetRenderState
            // needs nothing, as every command carries its whole state.
            if (cmd.UserCallback != nullptr || cmd.ElemCount == 0) continue;
            const float x0 = std::max(0.0f, (cmd.ClipRect.x - origin.x) * scale.x);
            const float y0 = std::max(0.0f, (cmd.ClipRect.y - origin.y) * scale.y);
            const float x1 = std::min(float(frame_w), (cmd.ClipRect.z - origin.x) * scale.x);
            const float y1 = std::min(float(frame_h), (cmd.ClipRect.w - origin.y) * scale.y);
            if (x1 <= x0 || y1 <= y0) continue;
            render::UiCommand c;
            c.clip = {static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)),
                      static_cast<int>(std::ceil(x1) - std::floor(x0)),
                      static_cast<int>(std::ceil(y1) - std::floor(y0))};
            c.texture = texture_of(cmd.TextureId);
            c.first_index = index_base + cmd.IdxOffset;
            c.index_count = cmd.ElemCount;
            c.vertex_offset = vertex_base + cmd.VtxOffset;
            out.commands.push_back(c);
        }
    }
    return out;
}

Result<render::TextureId> upload_font_atlas(render::Device& device) {
    ImGuiIO& io = ImGui::GetIO();
    unsigned char* pixels = nullptr;
    int width = 0, height = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
    if (!pixels || width <= 0 || height <= 0) return error("ImGui built no font atlas");
    // White glyphs with coverage in alpha: white is the same in sRGB and
    // linear, and alpha is never encoded, so the sRGB texture is exact.
    auto id = device.create_texture(
        {width, height, pixels, render::Wrap::ClampToEdge, render::Wrap::ClampToEdge, false});
    if (!id) return id.error();
    io.Fonts->SetTexID(imgui_texture(*id));
    return *id;
}

}  // namespace attitude::viewer
