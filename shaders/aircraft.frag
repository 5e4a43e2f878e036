#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 2) in vec4 color;
layout(location = 3) in vec2 texcoord;
layout(location = 4) in vec3 eye_position;

#ifdef VULKAN
layout(set = 0, binding = 1) uniform sampler2D base_color_texture;
#else
layout(binding = 1) uniform sampler2D base_color_texture;
#endif

layout(location = 0) out vec4 out_color;

void main() {
    // flags.y is 0 or 1, so the mix is exactly 1 or the texel. No branch on a
    // uniform: lavapipe (Mesa 22.3) compiles the shader again, with the
    // uniform's value inlined, for every draw whose uniforms change when a
    // branch depends on one (about 100 compiles a frame: 2.7 fps, not 30).
    vec4 base = color * mix(vec4(1.0), texture(base_color_texture, texcoord), u.flags.y);
    float ambient = u.light_to_world.w;
    float len = length(world_normal);
    float diffuse = 0.0;
    if (len > 1e-12) {
        vec3 n = world_normal / len;
        // Two-sided lighting: a sheared or mirrored matrix-lerp result shows
        // its back faces lit like its front faces.
        if (!gl_FrontFacing) n = -n;
        diffuse = max(dot(n, u.light_to_world.xyz), 0.0);
    }
    vec3 lit = base.rgb * (ambient + (1.0 - ambient) * diffuse);
    out_color = vec4(lit, base.a * u.flags.w);
}
