// The chapter's display pipeline (section 2.1.7, SPEC section 2) as the
// vertex shaders run it: object -> world -> eye -> clip, one matrix per stage,
// built by src/math/pipeline.hpp. The divide and the viewport are the
// fixed-function steps after this.
//
// One uniform block for every draw, std140, the same bytes on OpenGL and
// Vulkan (src/render/draw_uniforms.hpp mirrors it).
#ifdef VULKAN
layout(std140, set = 0, binding = 0) uniform Draw {
#else
layout(std140, binding = 0) uniform Draw {
#endif
    mat4 object_to_world;   // the method's orientation (and placement)
    mat4 world_to_eye;      // rows u, v, w after translating EYE to the origin
    mat4 eye_to_clip;       // the chapter's perspective: clip w = z_eye tan(phi)
    mat4 normal_to_world;   // cofactor of object_to_world's 3x3: finite even when singular
    vec4 base_color;        // linear RGBA
    vec4 light_to_world;    // xyz: unit direction toward the light, w: ambient
    vec4 flags;             // x: use vertex colour, y: use texture, z: clip-space y sign, w: opacity
    vec4 eye_position;      // xyz: EYE in world space
    vec4 line;              // xy: the viewport in pixels (set by the device), z: a wide line's width in pixels
} u;

vec4 object_to_world(vec3 p) { return u.object_to_world * vec4(p, 1.0); }
vec4 world_to_eye(vec4 p) { return u.world_to_eye * p; }
vec4 eye_to_clip(vec4 p) {
    vec4 c = u.eye_to_clip * p;
    // The one place the APIs' y conventions meet: Vulkan's framebuffer y
    // points down, so its clip y is negated (flags.z = -1); OpenGL's is +1.
    c.y *= u.flags.z;
    return c;
}
