#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

// A wide line's coverage: full within half the width of its centre, falling
// to none across the one-pixel fringe (wide_line.geom), so its edges are
// smooth at any width, with or without multisampling.
layout(location = 0) in vec4 color;
layout(location = 1) in float across;
layout(location = 0) out vec4 out_color;

void main() {
    float coverage = clamp(0.5 * u.line.z + 0.5 - abs(across), 0.0, 1.0);
    out_color = vec4(color.rgb, color.a * coverage);
}
