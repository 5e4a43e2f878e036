#include "render/label_font.hpp"

#include <freetype/freetype.h>
#include <ft2build.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "render/font_face.hpp"

namespace attitude::render {

namespace {

struct LibraryFree {
    void operator()(FT_Library l) const { FT_Done_FreeType(l); }
};
struct FaceFree {
    void operator()(FT_Face f) const { FT_Done_Face(f); }
};

// One glyph's coverage, width x height bytes.
struct Coverage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> alpha;
    std::uint8_t at(int x, int y) const {
        return x < 0 || y < 0 || x >= width || y >= height
                   ? 0
                   : alpha[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)];
    }
};

// `ink` grown by `r` pixels: each texel the largest coverage within a disc
// of radius r + 0.5 around it (a morphological dilation), so the halo's edge
// is as smooth as the glyph's.
Coverage grown(const Coverage& ink, int r) {
    Coverage out;
    out.width = ink.width + 2 * r;
    out.height = ink.height + 2 * r;
    out.alpha.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), 0);
    std::vector<std::pair<int, int>> disc;
    const double reach = (r + 0.5) * (r + 0.5);
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
            if (dx * dx + dy * dy <= reach) disc.emplace_back(dx, dy);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            std::uint8_t best = 0;
            for (const auto& [dx, dy] : disc)
                best = std::max(best, ink.at(x - r + dx, y - r + dy));
            out.alpha[static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) +
                      static_cast<std::size_t>(x)] = best;
        }
    return out;
}

std::uint8_t srgb_byte(float linear) {
    const double c = std::clamp(double(linear), 0.0, 1.0);
    const double e = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
    return static_cast<std::uint8_t>(std::lround(e * 255));
}

// A linear colour as UiVertex packs it: sRGB-encoded, r in the low byte.
std::uint32_t packed(Color c) {
    const auto a = static_cast<std::uint32_t>(std::lround(std::clamp(double(c.a), 0.0, 1.0) * 255));
    return std::uint32_t{srgb_byte(c.r)} | std::uint32_t{srgb_byte(c.g)} << 8 |
           std::uint32_t{srgb_byte(c.b)} << 16 | a << 24;
}

}  // namespace

Result<LabelFont> LabelFont::create(int pixel_size, int halo_radius) {
    if (pixel_size < 4 || pixel_size > 400)
        return error("a label size of " + std::to_string(pixel_size) + " pixels (4 to 400)");
    if (halo_radius < 1 || halo_radius > 64)
        return error("a label halo of " + std::to_string(halo_radius) + " pixels (1 to 64)");
    FT_Library raw_library = nullptr;
    if (FT_Init_FreeType(&raw_library) != 0) return error("FreeType could not start");
    std::unique_ptr<FT_LibraryRec_, LibraryFree> library(raw_library);
    const auto ttf = font_face_ttf();
    FT_Face raw_face = nullptr;
    if (FT_New_Memory_Face(library.get(), ttf.data(), static_cast<FT_Long>(ttf.size()), 0,
                           &raw_face) != 0)
        return error(std::string(font_face_name()) + ": FreeType could not read the embedded face");
    std::unique_ptr<FT_FaceRec_, FaceFree> face(raw_face);
    if (FT_Set_Pixel_Sizes(face.get(), 0, static_cast<FT_UInt>(pixel_size)) != 0)
        return error(std::string(font_face_name()) + ": no " + std::to_string(pixel_size) +
                     "-pixel size");

    LabelFont font;
    font.pixel_size_ = pixel_size;
    font.halo_radius_ = halo_radius;
    // 26.6 fixed point, rounded to whole pixels.
    font.ascender_ = static_cast<int>((face->size->metrics.ascender + 32) >> 6);
    font.line_height_ = static_cast<int>((face->size->metrics.height + 32) >> 6);

    // Every glyph and its halo, then packed in shelves: rows of boxes, one
    // pixel apart so that no box samples its neighbour.
    std::vector<Coverage> pieces;
    for (int c = 32; c <= 126; ++c) {
        // Light hinting: vertical snapping only, so the shapes stay the
        // designer's and the advances stay whole pixels for a monospace.
        if (FT_Load_Char(face.get(), static_cast<FT_ULong>(c),
                         FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0)
            return error(std::string(font_face_name()) + ": FreeType could not render character " +
                         std::to_string(c));
        const FT_GlyphSlot slot = face->glyph;
        Coverage ink;
        ink.width = static_cast<int>(slot->bitmap.width);
        ink.height = static_cast<int>(slot->bitmap.rows);
        ink.alpha.resize(static_cast<std::size_t>(ink.width) *
                         static_cast<std::size_t>(ink.height));
        for (int y = 0; y < ink.height; ++y)
            for (int x = 0; x < ink.width; ++x)
                ink.alpha[static_cast<std::size_t>(y) * static_cast<std::size_t>(ink.width) +
                          static_cast<std::size_t>(x)] =
                    slot->bitmap.buffer[static_cast<std::ptrdiff_t>(y) * slot->bitmap.pitch + x];
        Glyph& g = font.glyphs_[static_cast<std::size_t>(c - 32)];
        g.advance = static_cast<int>((slot->advance.x + 32) >> 6);
        g.ink.left = slot->bitmap_left, g.ink.top = slot->bitmap_top;
        g.ink.width = ink.width, g.ink.height = ink.height;
        g.halo.left = slot->bitmap_left - font.halo_radius_,
        g.halo.top = slot->bitmap_top + font.halo_radius_;
        Coverage halo = ink.width > 0 ? grown(ink, font.halo_radius_) : Coverage{};
        g.halo.width = halo.width, g.halo.height = halo.height;
        pieces.push_back(std::move(ink));
        pieces.push_back(std::move(halo));
    }
    const int width = std::max(256, std::min(4096, 16 * (pixel_size + 2 * font.halo_radius_ + 2)));
    int x = 1, y = 1, shelf = 0;
    std::vector<std::pair<int, int>> at(pieces.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        if (x + pieces[i].width + 1 > width) x = 1, y += shelf + 1, shelf = 0;
        at[i] = {x, y};
        x += pieces[i].width + 1;
        shelf = std::max(shelf, pieces[i].height);
    }
    font.atlas_width_ = width;
    font.atlas_height_ = y + shelf + 1;
    font.atlas_.assign(static_cast<std::size_t>(font.atlas_width_) *
                           static_cast<std::size_t>(font.atlas_height_) * 4,
                       0);
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const Coverage& p = pieces[i];
        for (int py = 0; py < p.height; ++py)
            for (int px = 0; px < p.width; ++px) {
                std::uint8_t* t = &font.atlas_[(static_cast<std::size_t>(at[i].second + py) *
                                                    static_cast<std::size_t>(width) +
                                                static_cast<std::size_t>(at[i].first + px)) *
                                               4];
                t[0] = t[1] = t[2] = 255;
                t[3] = p.at(px, py);
            }
        Glyph& g = font.glyphs_[i / 2];
        GlyphBox& box = i % 2 == 0 ? g.ink : g.halo;
        box.x = at[i].first, box.y = at[i].second;
    }
    return font;
}

const Glyph& LabelFont::glyph(char c) const {
    const int code = static_cast<unsigned char>(c);
    return glyphs_[static_cast<std::size_t>(code >= 32 && code <= 126 ? code - 32 : '?' - 32)];
}

int LabelFont::text_width(std::string_view text) const {
    int widest = 0, line = 0;
    for (char c : text) {
        if (c == '\n') {
            widest = std::max(widest, line), line = 0;
            continue;
        }
        line += glyph(c).advance;
    }
    return std::max(widest, line);
}

void add_label(UiDrawList& out, const LabelFont& font, TextureId atlas, const scene::TextRun& run,
               int frame_width, int frame_height) {
    const Rect clip = run.clip.width > 0 && run.clip.height > 0
                          ? run.clip
                          : Rect{0, 0, frame_width, frame_height};
    const float tw = 1.0f / float(font.atlas_width()), th = 1.0f / float(font.atlas_height());
    const int left = static_cast<int>(std::lround(run.x)),
              top = static_cast<int>(std::lround(run.y));
    const auto pass = [&](bool halo, Color colour) {
        if (colour.a <= 0) return;
        UiCommand command;
        command.clip = clip;
        command.texture = atlas;
        command.first_index = static_cast<std::uint32_t>(out.indices.size());
        command.vertex_offset = 0;
        const std::uint32_t rgba = packed(colour);
        int pen = left, baseline = top + font.ascender();
        for (char c : run.text) {
            if (c == '\n') {
                pen = left, baseline += font.line_height();
                continue;
            }
            const Glyph& g = font.glyph(c);
            const GlyphBox& b = halo ? g.halo : g.ink;
            if (b.width > 0 && b.height > 0) {
                const float x0 = float(pen + b.left), y0 = float(baseline - b.top);
                const float x1 = x0 + float(b.width), y1 = y0 + float(b.height);
                const float u0 = float(b.x) * tw, v0 = float(b.y) * th;
                const float u1 = float(b.x + b.width) * tw, v1 = float(b.y + b.height) * th;
                const auto base = static_cast<std::uint32_t>(out.vertices.size());
                out.vertices.push_back({x0, y0, u0, v0, rgba});
                out.vertices.push_back({x1, y0, u1, v0, rgba});
                out.vertices.push_back({x1, y1, u1, v1, rgba});
                out.vertices.push_back({x0, y1, u0, v1, rgba});
                out.indices.insert(out.indices.end(),
                                   {base, base + 1, base + 2, base, base + 2, base + 3});
            }
            pen += g.advance;
        }
        command.index_count = static_cast<std::uint32_t>(out.indices.size()) - command.first_index;
        if (command.index_count > 0) out.commands.push_back(command);
    };
    pass(true, run.halo);
    pass(false, run.color);
}

}  // namespace attitude::render
