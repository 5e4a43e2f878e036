#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

// Overlay lines of a set width: each segment, already through the pipeline
// (overlay.vert: object, world, eye, clip), becomes a quad u.line.z pixels
// wide in the viewport's pixels (u.line.xy), with square caps half the width
// long so that the segments of a curve meet without gaps, and one pixel of
// fringe each side where wide_line.frag ramps the coverage down: lines that
// scale with the image, anti-aliased, the same on OpenGL and Vulkan.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
layout(location = 0) in vec4 in_color[];
layout(location = 0) out vec4 color;
layout(location = 1) out float across;  // pixels from the line's centre, signed

void main() {
    vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
    // The part in front of the eye (the divide needs w > 0).
    const float near_w = 1e-5;
    if (a.w < near_w && b.w < near_w) return;
    if (a.w < near_w) a = mix(a, b, (near_w - a.w) / (b.w - a.w));
    if (b.w < near_w) b = mix(b, a, (near_w - b.w) / (a.w - b.w));
    vec4 ca = in_color[0], cb = in_color[1];

    vec2 half_viewport = 0.5 * max(u.line.xy, vec2(1.0));
    float half_width = 0.5 * u.line.z;
    vec2 sa = a.xy / a.w * half_viewport, sb = b.xy / b.w * half_viewport;
    vec2 d = sb - sa;
    float len = length(d);
    vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 normal = vec2(-dir.y, dir.x);
    float reach = half_width + 1.0;  // the fringe
    vec2 cap = dir * half_width;

    vec2 corners[4] = vec2[4](sa - cap - normal * reach, sa - cap + normal * reach,
                              sb + cap - normal * reach, sb + cap + normal * reach);
    float sides[4] = float[4](-reach, reach, -reach, reach);
    for (int i = 0; i < 4; ++i) {
        vec4 end = i < 2 ? a : b;
        vec2 ndc = corners[i] / half_viewport;
        gl_Position = vec4(ndc * end.w, end.z, end.w);
        color = i < 2 ? ca : cb;
        across = sides[i];
        EmitVertex();
    }
    EndPrimitive();
}
