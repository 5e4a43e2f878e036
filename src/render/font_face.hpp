// attitude's one face: DejaVu Sans Mono, embedded at build time from
// Debian's fonts-dejavu-core (cmake/embed_font.cmake), so that neither the
// figures' labels (render/label_font.hpp) nor the viewer's panels depend on
// the fonts a machine has. Monospaced, so that the readouts' columns of
// numbers line up and a label's width is its length times one advance.
#pragma once

#include <span>
#include <string_view>

namespace attitude::render {

std::span<const unsigned char> font_face_ttf();
std::string_view font_face_name();  // "DejaVuSansMono.ttf"

}  // namespace attitude::render
