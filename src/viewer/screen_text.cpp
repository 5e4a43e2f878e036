#include "viewer/screen_text.hpp"

#include <imgui.h>
#include <imgui_internal.h>  // ImTextCharToUtf8

#include <algorithm>
#include <cmath>
#include <map>
#include <string_view>
#include <utility>

namespace attitude::viewer {

namespace {

struct PlacedGlyph {
    float line_top = 0, pen_x = 0;
    const ImFontGlyph* glyph = nullptr;
};

std::string utf8(unsigned codepoint) {
    char buf[8] = {};
    ImTextCharToUtf8(buf, codepoint);
    return buf;
}

}  // namespace

DrawnText drawn_text(const ImDrawData& data) {
    const ImFont* font = ImGui::GetFont();
    const ImTextureID atlas = ImGui::GetIO().Fonts->TexID;
    // The glyph whose atlas box starts at a texture coordinate.
    std::map<std::pair<float, float>, const ImFontGlyph*> by_uv;
    for (const ImFontGlyph& g : font->Glyphs)
        if (g.Visible) by_uv.emplace(std::make_pair(g.U0, g.V0), &g);
    // AddText places glyph boxes at pen + (X0, Y0) * scale, scale being
    // the drawn size over the atlas's (the panels are one size).
    const float scale = ImGui::GetIO().FontGlobalScale;
    const ImFontGlyph* space = font->FindGlyphNoFallback(' ');
    const float advance = (space ? space->AdvanceX : font->FallbackAdvanceX) * scale;

    const ImVec2 texels(float(ImGui::GetIO().Fonts->TexWidth),
                        float(ImGui::GetIO().Fonts->TexHeight));
    const auto whole = [](float v) { return std::fabs(v - std::round(v)) < 1e-3f; };
    DrawnText drawn;
    std::vector<std::string>& lines = drawn.lines;
    for (int l = 0; l < data.CmdListsCount; ++l) {
        const ImDrawList& list = *data.CmdLists[l];
        std::vector<PlacedGlyph> placed;
        for (const ImDrawCmd& cmd : list.CmdBuffer) {
            if (cmd.UserCallback || cmd.TextureId != atlas) continue;
            // A glyph is a quad a-b-c, a-c-d (ImDrawList::PrimRectUV): its
            // first triangle's corners carry (U0, V0), (U1, V0), (U1, V1).
            // Another primitive on the atlas (a filled shape, an
            // anti-aliased line) uses the white texel or the line texels.
            for (unsigned i = cmd.IdxOffset; i + 2 < cmd.IdxOffset + cmd.ElemCount; i += 3) {
                const ImDrawVert& a = list.VtxBuffer[int(cmd.VtxOffset + list.IdxBuffer[int(i)])];
                const ImDrawVert& b =
                    list.VtxBuffer[int(cmd.VtxOffset + list.IdxBuffer[int(i + 1)])];
                const ImDrawVert& c =
                    list.VtxBuffer[int(cmd.VtxOffset + list.IdxBuffer[int(i + 2)])];
                const auto found = by_uv.find({a.uv.x, a.uv.y});
                if (found == by_uv.end()) continue;
                const ImFontGlyph& g = *found->second;
                // Whole, or cut at its bottom or right by a clip rectangle
                // (ImGui then moves those corners' texture coordinates in):
                // a descender a pixel below a small button's edge still reads.
                if (b.uv.y != g.V0 || b.uv.x <= g.U0 || b.uv.x > g.U1 || c.uv.x != b.uv.x ||
                    c.uv.y <= g.V0 || c.uv.y > g.V1)
                    continue;
                // Drawn entirely outside its clip rectangle: not on screen.
                if (c.pos.x <= cmd.ClipRect.x || a.pos.x >= cmd.ClipRect.z ||
                    c.pos.y <= cmd.ClipRect.y || a.pos.y >= cmd.ClipRect.w)
                    continue;
                placed.push_back({a.pos.y - g.Y0 * scale, a.pos.x - g.X0 * scale, &g});
                if (c.uv.x == g.U1 && c.uv.y == g.V1) {
                    ++drawn.glyphs;
                    const bool texel_for_pixel =
                        std::fabs((c.pos.x - a.pos.x) - (g.U1 - g.U0) * texels.x) < 1e-3f &&
                        std::fabs((c.pos.y - a.pos.y) - (g.V1 - g.V0) * texels.y) < 1e-3f;
                    if (!texel_for_pixel || !whole(a.pos.x) || !whole(a.pos.y)) ++drawn.resampled;
                }
            }
        }
        // Lines by their top (glyphs of one line share it to rounding), then
        // left to right.
        std::stable_sort(
            placed.begin(), placed.end(), [](const PlacedGlyph& p, const PlacedGlyph& q) {
                return std::lround(p.line_top) != std::lround(q.line_top) ? p.line_top < q.line_top
                                                                          : p.pen_x < q.pen_x;
            });
        std::string line;
        float next_x = 0;
        long top = 0;
        for (std::size_t k = 0; k < placed.size(); ++k) {
            const PlacedGlyph& p = placed[k];
            if (k > 0 && std::lround(p.line_top) != top) lines.push_back(line), line.clear();
            if (line.empty()) {
                top = std::lround(p.line_top);
            } else if (p.pen_x - next_x > 0.5f * advance) {
                line.append(std::size_t(std::min(std::lround((p.pen_x - next_x) / advance), 8L)),
                            ' ');
            }
            line += utf8(p.glyph->Codepoint);
            next_x = p.pen_x + p.glyph->AdvanceX * scale;
        }
        if (!line.empty()) lines.push_back(line);
    }
    return drawn;
}

void print_screen_text(std::ostream& out, const ImDrawData& data, const scene::Plan& frame) {
    const std::string replacement = utf8(0xFFFD);
    const DrawnText drawn = drawn_text(data);
    for (const std::string& line : drawn.lines) {
        out << "attitude view: panel text: " << line << "\n";
        if (line.find(replacement) != std::string::npos)
            out << "attitude view: no glyph for a character in the panels: " << line << "\n";
    }
    out << "attitude view: panel glyphs: " << drawn.glyphs << " drawn, " << drawn.resampled
        << " resampled\n";
    for (const scene::TextRun& run : frame.labels) {
        std::string_view text = run.text;
        while (!text.empty()) {
            const std::size_t end = std::min(text.find('\n'), text.size());
            const std::string_view line = text.substr(0, end);
            text.remove_prefix(std::min(end + 1, text.size()));
            if (line.empty()) continue;
            out << "attitude view: frame text: " << line << "\n";
            if (std::any_of(line.begin(), line.end(), [](char ch) {
                    return static_cast<unsigned char>(ch) < 0x20 ||
                           static_cast<unsigned char>(ch) > 0x7E;
                }))
                out << "attitude view: no glyph for a character in the frame: " << line << "\n";
        }
    }
    out << std::flush;
}

}  // namespace attitude::viewer
