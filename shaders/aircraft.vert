#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

layout(location = 0) in vec3 in_position;  // object space
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec2 in_texcoord;

layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;
layout(location = 2) out vec4 color;
layout(location = 3) out vec2 texcoord;
layout(location = 4) out vec3 eye_position;

void main() {
    vec4 world = object_to_world(in_position);
    vec4 eye = world_to_eye(world);
    gl_Position = eye_to_clip(eye);
    world_position = world.xyz;
    eye_position = eye.xyz;
    // Not normalised here: a collapsed matrix gives a zero normal, which the
    // fragment shader turns into flat ambient light instead of NaN.
    world_normal = (u.normal_to_world * vec4(in_normal, 0.0)).xyz;
    // flags.x is 0 or 1; a mix, not a choice: aircraft.frag says why.
    color = mix(vec4(1.0), in_color, u.flags.x) * u.base_color;
    texcoord = in_texcoord;
}
