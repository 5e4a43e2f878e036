#version 450

// The multisample resolve in a shader of ours, not glBlitFramebuffer's: on
// llvmpipe the blit's own shaders are compiled by LLVM on every run (about
// 50 ms of a 0.3 s shot), where this program comes out of Mesa's shader cache.
// The samples are an sRGB texture, so texelFetch decodes each one to linear;
// their mean is encoded back by the sRGB target (GL_FRAMEBUFFER_SRGB): the
// resolve in linear light that GL specifies for sRGB. On Mesa 22.3 the frames
// are byte for byte those its glBlitFramebuffer resolve wrote.
#ifdef VULKAN
layout(set = 0, binding = 2) uniform sampler2DMS samples;
#else
layout(binding = 2) uniform sampler2DMS samples;
#endif

layout(location = 0) out vec4 out_color;

void main() {
    const ivec2 pixel = ivec2(gl_FragCoord.xy);
    const int count = textureSamples(samples);
    vec4 sum = vec4(0.0);
    for (int i = 0; i < count; ++i) sum += texelFetch(samples, pixel, i);
    out_color = sum / float(count);
}
