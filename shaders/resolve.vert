#version 450

// OpenGL's multisample resolve (render::GlDevice::end_frame): one triangle
// that covers the frame, from the vertex index alone (no vertex buffer).
// Vulkan resolves in its render pass and does not use this pair.
#ifdef VULKAN
#define VERTEX_INDEX gl_VertexIndex
#else
#define VERTEX_INDEX gl_VertexID
#endif

void main() {
    // Vertices (-1, -1), (3, -1), (-1, 3): the clip square [-1, 1]^2 inside.
    const vec2 corner = vec2(float((VERTEX_INDEX & 1) << 2) - 1.0, float((VERTEX_INDEX & 2) << 1) - 1.0);
    gl_Position = vec4(corner, 0.0, 1.0);
}
