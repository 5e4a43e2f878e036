// The words on screen, for tests and scripts (`attitude view --print-text`),
// read back from what is drawn rather than from what the code meant to
// print: every glyph quad of ImGui's draw data (a triangle whose texture
// coordinates are a glyph's box in the font atlas) is that glyph, at its
// pen position; glyphs of one draw list on one line top are a line of text,
// the gaps between them spaces (the face is monospaced). Text scrolled out
// of a panel or clipped away is not drawn, so it is not read. The frame's
// words are its plan's labels.
//
// A character the panels' face has no glyph for draws as U+FFFD (the
// replacement glyph, which the atlas holds for that); a label character
// outside printable ASCII draws as '?' (render/label_font.hpp). Both are
// reported.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "scene/plan.hpp"

struct ImDrawData;

namespace attitude::viewer {

// The lines of text in `data`, each draw list's top to bottom, in UTF-8,
// and how its glyphs were drawn: crisp is one atlas texel to a pixel, on
// whole pixels (an oversampled atlas, or a pen between pixels, resamples
// the glyph and blurs it: an 8 read as a 0). Needs the current ImGui
// context (its font and atlas).
struct DrawnText {
    std::vector<std::string> lines;
    int glyphs = 0;     // whole glyphs drawn (those cut by a clip not counted)
    int resampled = 0;  // of those, not texel for pixel on whole pixels
};
DrawnText drawn_text(const ImDrawData& data);

// "attitude view: panel text: LINE" for each line of drawn_text,
// "attitude view: panel glyphs: N drawn, M resampled",
// "attitude view: frame text: LINE" for each line of the plan's labels, and
// "attitude view: no glyph for a character in the panels|frame: LINE" where
// a line shows a character its face could not draw.
void print_screen_text(std::ostream& out, const ImDrawData& data, const scene::Plan& frame);

}  // namespace attitude::viewer
