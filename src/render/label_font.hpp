// The labels' type: attitude's face (render/font_face.hpp) rasterised by
// FreeType at one pixel size, with light hinting and 8-bit anti-aliasing,
// into a glyph atlas; beside each glyph the same glyph grown by the halo
// radius, so that a label reads over lines and over the aircraft. The
// painter turns a plan's text runs into textured quads on that atlas
// (Device::draw_ui), halos first, and clips each run to the viewport it
// labels.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "render/device.hpp"
#include "scene/plan.hpp"

namespace attitude::render {

// Where a glyph's coverage sits in the atlas, and where it goes relative to
// the pen on the baseline (x right, y down): its top-left at (pen + left,
// baseline - top).
struct GlyphBox {
    int x = 0, y = 0, width = 0, height = 0;
    int left = 0, top = 0;
};
struct Glyph {
    GlyphBox ink, halo;
    int advance = 0;  // pixels
};

class LabelFont {
  public:
    // Printable ASCII (32 to 126) at `pixel_size` pixels per em (4 to 400),
    // halos `halo_radius` pixels wide (1 to 64); any other character draws
    // as '?'. Errors only for sizes out of range or where FreeType fails.
    static Result<LabelFont> create(int pixel_size, int halo_radius = 1);

    int pixel_size() const { return pixel_size_; }
    int ascender() const { return ascender_; }        // baseline below a line's top, pixels
    int line_height() const { return line_height_; }  // between baselines
    int halo_radius() const { return halo_radius_; }
    const Glyph& glyph(char c) const;
    // The widest line of `text` (lines split at '\n'), pixels.
    int text_width(std::string_view text) const;

    // White texels with the coverage in alpha (sRGB and linear agree on
    // white; alpha is never encoded), rows top to bottom.
    int atlas_width() const { return atlas_width_; }
    int atlas_height() const { return atlas_height_; }
    const std::vector<std::uint8_t>& atlas_rgba() const { return atlas_; }

  private:
    int pixel_size_ = 0, ascender_ = 0, line_height_ = 0, halo_radius_ = 0;
    int atlas_width_ = 0, atlas_height_ = 0;
    std::array<Glyph, 95> glyphs_{};
    std::vector<std::uint8_t> atlas_;
};

// `run` as quads on `font`'s atlas (texture `atlas`) appended to `out`: one
// command for its halos (when its halo colour is not clear), one for its
// ink, clipped to run.clip (the whole frame when it has no size). Glyphs
// sit on whole pixels, so the atlas is sampled texel for pixel.
void add_label(UiDrawList& out, const LabelFont& font, TextureId atlas, const scene::TextRun& run,
               int frame_width, int frame_height);

}  // namespace attitude::render
