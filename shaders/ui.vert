#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

// The viewer's 2D panels (Dear ImGui's draw lists, render::UiDrawList):
// positions in pixels from the frame's top-left corner. The device puts the
// pixel-to-clip map in eye_to_clip (x: 2x/W - 1, y: 1 - 2y/H) and the other
// stages at identity, so the one clip-y sign in eye_to_clip serves here too.
layout(location = 0) in vec2 in_position;
layout(location = 1) in vec2 in_texcoord;
layout(location = 2) in vec4 in_color;  // RGBA8, sRGB-encoded, normalised to [0, 1]

layout(location = 0) out vec4 color;
layout(location = 1) out vec2 texcoord;

// The panels' colours are written as people write colours (sRGB); the target
// encodes linear values back to sRGB, so decode them first (IEC 61966-2-1).
vec3 srgb_to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}

void main() {
    gl_Position = eye_to_clip(world_to_eye(object_to_world(vec3(in_position, 0.0))));
    color = vec4(srgb_to_linear(in_color.rgb), in_color.a);
    texcoord = in_texcoord;
}
