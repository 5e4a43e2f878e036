// The panels' face: DejaVu Sans Mono, embedded at build time from Debian's
// fonts-dejavu-core (cmake/embed_font.cmake), so the viewer's text does not
// depend on the fonts a machine has. Monospaced, so that the readouts'
// columns of numbers line up.
#pragma once

#include <span>
#include <string_view>

namespace attitude::viewer {

std::span<const unsigned char> ui_font_ttf();
std::string_view ui_font_name();  // "DejaVuSansMono.ttf"

}  // namespace attitude::viewer
