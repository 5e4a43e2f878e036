#version 450
#extension GL_GOOGLE_include_directive : enable
#include "pipeline.glsl"

// capture_clip_positions on Vulkan: the Vulkan counterpart of OpenGL's
// transform feedback. It computes gl_Position exactly as aircraft.vert does
// and also stores it, per vertex, in a storage buffer (rasterisation is
// discarded). Needs the vertexPipelineStoresAndAtomics feature.
layout(location = 0) in vec3 in_position;  // object space

#ifdef VULKAN
layout(std430, set = 0, binding = 2) writeonly buffer Clip {
    vec4 positions[];
} clip_out;
#else
// Not used by the OpenGL backend (it captures aircraft.vert with transform
// feedback); kept compilable so that the shader list validates as GLSL too.
layout(std430, binding = 2) writeonly buffer Clip {
    vec4 positions[];
} clip_out;
#endif

void main() {
    vec4 world = object_to_world(in_position);
    vec4 eye = world_to_eye(world);
    gl_Position = eye_to_clip(eye);
#ifdef VULKAN
    clip_out.positions[gl_VertexIndex] = gl_Position;
    gl_PointSize = 1.0;  // point topology; rasterisation is discarded anyway
#else
    clip_out.positions[gl_VertexID] = gl_Position;
#endif
}
