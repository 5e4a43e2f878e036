// The vocabulary a frame plan and a device share: rectangles in pixels,
// colours, overlay vertices, the draw uniforms and the fixed-function state
// of one draw. Plain data, no graphics API: the plan (scene/plan.hpp) is made
// of these, and render::Device draws them.
#pragma once

#include <array>
#include <cstdint>

namespace attitude {

// Pixels, origin at the top-left corner, y down (SPEC section 1, screen
// space; also mouse coordinates).
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
    friend bool operator==(const Rect&, const Rect&) = default;
};

// RGBA in [0, 1]. Which encoding a field holds (sRGB-encoded, as people write
// colours, or linear, as shaders blend them) is said where it is declared.
struct Color {
    float r = 0, g = 0, b = 0, a = 1;
    friend bool operator==(const Color&, const Color&) = default;
};

// sRGB-encoded to linear, per channel (alpha unchanged).
Color srgb_to_linear(Color c);

// One vertex of overlay geometry: lines, or triangles (labels' glyphs, the
// round-off moon). Colours linear.
struct LineVertex {
    float position[3];
    float color[4];
};

enum class Topology { Triangles, Lines };

// Mirrors `uniform Draw` in shaders/pipeline.glsl, std140: column-major
// matrices (Mat4::to_column_major_float), vec4s.
struct DrawUniforms {
    std::array<float, 16> object_to_world, world_to_eye, eye_to_clip, normal_to_world;
    std::array<float, 4> base_color{1, 1, 1, 1};
    std::array<float, 4> light_to_world{0, 1, 0, 0.3f};  // xyz toward the light, w ambient
    std::array<float, 4> flags{0, 0, 1, 1};  // vertex colours, texture, clip y sign, opacity
    std::array<float, 4> eye_position{0, 0, 0, 1};
    // Lines: x, y the viewport's size in pixels (the device fills them in at
    // the draw), z the width in pixels (the plan decides; wide_line.geom).
    std::array<float, 4> line{1, 1, 1, 0};
};
static_assert(sizeof(DrawUniforms) == 4 * 64 + 5 * 16, "std140 layout of uniform Draw");

struct DrawState {
    bool depth_test = true;
    bool depth_write = true;
    bool cull_back_faces = true;
    bool blend = false;
    friend bool operator==(const DrawState&, const DrawState&) = default;
};

}  // namespace attitude
