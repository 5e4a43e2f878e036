#version 450

// The multisample resolve of both backends (GlDevice::resolve, Vulkan's
// Passes::record_resolve): one triangle that covers the frame, from the
// vertex index alone (no vertex buffer), scissored to each rectangle of the
// frame's drawn area when the painter gives one (Device::set_drawn_area).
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
