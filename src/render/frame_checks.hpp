// What both backends check and compute the same way before they draw, once
// here (as depth_rects.hpp is): rectangles clamped to the frame in 64 bits
// (x + width may not fit an int), the user interface's commands checked
// against their lists, and the pixel-to-clip matrix of 2D drawing.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>

#include "render/depth_rects.hpp"
#include "render/device.hpp"

namespace attitude::render {

// `r` clamped to a width x height frame, as edges; empty when nothing of it
// is inside.
inline PixelBox clamped_to_frame(const Rect& r, int width, int height) {
    const auto clamp = [](std::int64_t v, std::int64_t hi) {
        return static_cast<int>(std::clamp<std::int64_t>(v, 0, hi));
    };
    return {clamp(r.x, width), clamp(r.y, height), clamp(std::int64_t{r.x} + r.width, width),
            clamp(std::int64_t{r.y} + r.height, height)};
}

// Whether every index of the command, and every vertex they name (after
// vertex_offset), lies inside the lists: a command that reaches past them
// is the caller's mistake, skipped rather than read out of bounds.
inline bool ui_command_in_bounds(const UiDrawList& ui, const UiCommand& c) {
    if (c.index_count == 0 || std::uint64_t{c.first_index} + c.index_count > ui.indices.size())
        return false;
    for (std::uint32_t i = c.first_index; i < c.first_index + c.index_count; ++i)
        if (std::uint64_t{ui.indices[i]} + c.vertex_offset >= ui.vertices.size()) return false;
    return true;
}

// The state a mesh part is drawn with: the draw's, with a double-sided
// part's back faces kept, and a blended part (glTF alphaMode BLEND) blended
// over what is drawn and writing no depth, so that what lies behind it stays
// visible. render::mesh_upload puts blended parts after the opaque ones.
inline DrawState part_state(DrawState s, const MeshPart& part) {
    if (part.double_sided) s.cull_back_faces = false;
    if (part.blend) {
        s.blend = true;
        s.depth_write = false;
    }
    return s;
}

// Pixels (top-left origin) to clip space, x_c = 2x/W - 1 and y_c = 1 - 2y/H:
// the inverse of SPEC section 2's image-to-screen map, column-major as the
// Draw block reads it (eye_to_clip, with every other stage the identity).
inline std::array<float, 16> pixel_to_clip(int width, int height) {
    const float w = static_cast<float>(width), h = static_cast<float>(height);
    return {2.0f / w, 0, 0, 0, 0, -2.0f / h, 0, 0, 0, 0, 1, 0, -1, 1, 0, 1};
}

}  // namespace attitude::render
