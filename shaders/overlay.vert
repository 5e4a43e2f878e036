#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

// Lines and text: world-space geometry through the same pipeline as the
// aircraft (axes, ghosts' paths, rotation axes), or, with an identity
// pipeline, NDC geometry for labels.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec4 in_color;
layout(location = 0) out vec4 color;

void main() {
    gl_Position = eye_to_clip(world_to_eye(object_to_world(in_position)));
    color = in_color * u.base_color;
}
