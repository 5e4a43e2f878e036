// libFuzzer entry point for PNGs read back (render/image.cpp decode_png):
// what `attitude golden run` and `golden bless --from` read from golden
// folders and results that may come from anywhere. Any bytes as a PNG file,
// with limits that keep one decode within a few MB. A refusal is not a bug;
// for an image that decodes, what the comparison relies on is checked: the
// size is inside the limits and the pixel buffer is exactly w * h * 4; our
// writer's PNG of it decodes to the same pixels; the image compares equal to
// itself (no differing pixel, SSIM 1). The same bytes go through png_text,
// which attitude shot --scenario-from reads the embedded scenario with: a
// refusal names the file, and no text is longer than its limit.
//
//   tools/fuzz.sh png 3600
#include <cstddef>
#include <cstdint>

#include "golden/compare.hpp"
#include "render/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    attitude::render::PngLimits limits;
    limits.max_file_bytes = 1u << 20;
    limits.max_side = 2048;
    limits.max_pixels = 512 * 512;
    constexpr std::size_t kMaxText = 64 * 1024;
    auto text = attitude::render::png_text(data, size, attitude::render::kScenarioKeyword,
                                           "fuzz.png", kMaxText);
    if (!text && text.error().message.rfind("fuzz.png: ", 0) != 0) __builtin_trap();
    if (text && *text && (*text)->size() > kMaxText) __builtin_trap();

    auto image = attitude::render::decode_png(data, size, "fuzz.png", limits);
    if (!image) {
        if (image.error().message.rfind("fuzz.png: ", 0) != 0) __builtin_trap();
        return 0;
    }
    const auto& im = *image;
    if (im.width <= 0 || im.height <= 0 || static_cast<std::uint64_t>(im.width) > limits.max_side ||
        static_cast<std::uint64_t>(im.height) > limits.max_side ||
        static_cast<std::uint64_t>(im.width) * static_cast<std::uint64_t>(im.height) >
            limits.max_pixels)
        __builtin_trap();
    if (im.rgba.size() !=
        static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 4)
        __builtin_trap();

    auto png = attitude::render::encode_png(im);
    if (!png) __builtin_trap();
    auto back = attitude::render::decode_png(png->data(), png->size(), "written.png", limits);
    if (!back || back->width != im.width || back->height != im.height || back->rgba != im.rgba)
        __builtin_trap();

    const auto same = attitude::golden::compare_images(im, *back, {});
    if (!same.passed || same.differing_pixels != 0 || same.ssim < 1 - 1e-12) __builtin_trap();
    return 0;
}
