// RGBA8 images as the renderers read them back, top row first, and PNG
// output that never leaves a partial file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace attitude::render {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top

    std::uint8_t* pixel(int x, int y) {
        return &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                      static_cast<std::size_t>(x)) *
                     4];
    }
    const std::uint8_t* pixel(int x, int y) const {
        return &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                      static_cast<std::size_t>(x)) *
                     4];
    }
};

// A rectangle of pixels, x and y from the top left.
struct PixelRect {
    int x = 0, y = 0, width = 0, height = 0;
    friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

// The smallest rectangle holding every pixel that is not background: with
// `transparent`, every pixel whose alpha is not 0; else every pixel whose
// colour differs from `background` (8-bit sRGB) by more than `tolerance` in a
// channel. nullopt when the image is all background.
std::optional<PixelRect> content_bounds(const Image& image, const std::uint8_t background[3],
                                        bool transparent, int tolerance = 1);

// `rect` grown by `margin` on every side, clipped to a width x height image.
PixelRect with_margin(const PixelRect& rect, int margin, int width, int height);

// The pixels of `rect` (which must lie inside the image) as an image of their own.
Image cropped(const Image& image, const PixelRect& rect);

// What a PNG says beside its pixels (attitude shot writes it all; goldens and
// the golden results write none, so that their bytes depend on the pixels
// alone). Written before the image data, in this order.
struct PngInfo {
    bool srgb = false;  // sRGB (perceptual), with the gAMA and cHRM it implies for older readers
    std::optional<double>
        dpi;  // pHYs: pixels per metre, dpi / 0.0254 rounded (print size in layout programs)
    std::string software;  // tEXt "Software": the program and version that wrote it (Latin-1)
    std::string
        scenario;  // iTXt "attitude-scenario", zlib-compressed: the scenario that drew it, as JSON
    std::string
        crop;  // iTXt "attitude-crop": "x,y,width,height" of the scenario's image it shows, or ""
    friend bool operator==(const PngInfo&, const PngInfo&) = default;
};
inline constexpr const char* kScenarioKeyword = "attitude-scenario";
inline constexpr const char* kCropKeyword = "attitude-crop";

// The PNG file's bytes: 8-bit RGB when every alpha is 255, else RGBA; filter
// Sub on every row, deflate level 2 (image.cpp says why). The bytes depend
// only on the pixels and `info` (no timestamp), not on `threads`: with 2 or
// more, the two halves of the image are compressed at once (a single frame
// waits for its PNG about half as long); with 1, one after the other. A
// sequence's writer uses 1: its other cores are rendering.
Result<std::vector<std::uint8_t>> encode_png(const Image& image, int threads = 1,
                                             const PngInfo& info = {});

// encode_png to PATH.tmp-PID, then a rename over PATH: readers see the old
// file or the whole new one. Safe to call from any thread.
Result<bool> write_png(const Image& image, const std::string& path, int threads = 1,
                       const PngInfo& info = {});

// The text of the first iTXt chunk with this keyword in PNG bytes (inflated
// when compressed, at most max_bytes of it), nullopt when there is none.
// Refuses, with `name` first: bytes that are not a PNG, a chunk that runs
// past the end, an iTXt that is malformed, text over max_bytes.
Result<std::optional<std::string>> png_text(const std::uint8_t* bytes, std::size_t size,
                                            const std::string& keyword, const std::string& name,
                                            std::size_t max_bytes);

// What a PNG read back may ask for. The defaults admit anything a scenario
// can render (image.width and image.height at most 8192) with room to spare;
// the fuzzer sets smaller ones.
struct PngLimits {
    std::uint64_t max_file_bytes = std::uint64_t{512} << 20;
    std::uint32_t max_side = 16384;
    std::uint64_t max_pixels = std::uint64_t{8192} * 8192;
};

// PNG bytes -> RGBA8 (any bit depth, palette, grey or interlace that the PNG
// specification allows; stb_image decodes). Refuses, with `name` first in the
// message: bytes that are not a PNG (other formats stb_image knows too), a
// PNG stb_image must not be given (model/png_guard.hpp), one whose IHDR asks
// for more than `limits`, and one that does not decode.
Result<Image> decode_png(const std::uint8_t* bytes, std::size_t size, const std::string& name,
                         const PngLimits& limits = {});

// decode_png of a regular file of at most limits.max_file_bytes; messages
// start with `path`.
Result<Image> read_png(const std::string& path, const PngLimits& limits = {});

}  // namespace attitude::render
