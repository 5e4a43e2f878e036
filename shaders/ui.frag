#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

layout(location = 0) in vec4 color;
layout(location = 1) in vec2 texcoord;

// The same binding as the aircraft's base colour texture, so the panels use
// the aircraft's descriptor layout on Vulkan.
#ifdef VULKAN
layout(set = 0, binding = 1) uniform sampler2D ui_texture;
#else
layout(binding = 1) uniform sampler2D ui_texture;
#endif

layout(location = 0) out vec4 out_color;

void main() {
    // The font atlas (white, coverage in alpha) when flags.y is 1; a mix, not
    // a branch on a uniform: aircraft.frag says why.
    out_color = color * mix(vec4(1.0), texture(ui_texture, texcoord), u.flags.y);
}
