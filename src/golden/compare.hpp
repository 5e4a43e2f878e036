// Image comparison for the golden tests (docs/golden.md): a per-pixel
// threshold, a cap on the fraction of pixels past it, and the structural
// similarity index (SSIM) of the luminance with a minimum. CPU only, no GPU
// header, so it is unit-tested with synthetic images.
#pragma once

#include <cstddef>
#include <string>

#include "core/scenario.hpp"
#include "render/image.hpp"

namespace attitude::golden {

// The three limits of a scenario's `golden` section (docs/scenarios.md), with
// the scenario's defaults (one place: Scenario::Golden).
struct Tolerance {
    int per_pixel_threshold =
        Scenario::Golden{}.per_pixel_threshold;  // a pixel differs when a channel differs by more
    double max_differing_fraction =
        Scenario::Golden{}.max_differing_fraction;  // at most this fraction may differ
    double min_ssim = Scenario::Golden{}.min_ssim;  // and the SSIM must be at least this
};

struct Comparison {
    bool same_size = false;
    int expected_width = 0, expected_height = 0, actual_width = 0, actual_height = 0;
    std::size_t differing_pixels = 0;  // pixels with a channel (alpha included) past the threshold
    double differing_fraction = 0;     // differing_pixels / pixel count
    int max_channel_difference = 0;    // the largest difference of any channel, 0..255
    double ssim = 0;                   // mean SSIM of the luminance, 1 for identical images
    bool passed = false;
    // Why it failed, or the numbers when it passed:
    // "2.61% of pixels differ by more than 8 (at most 0.10%); SSIM 0.9712 (at least 0.9800)".
    std::string summary;
};

// Compares `actual` with `expected`. Images of different sizes fail, with
// both sizes in the summary, and no pixel numbers.
Comparison compare_images(const render::Image& expected, const render::Image& actual,
                          const Tolerance& tolerance);

// Mean SSIM (Wang, Bovik, Sheikh and Simoncelli 2004, "Image quality
// assessment: from error visibility to structural similarity", IEEE Trans.
// Image Processing 13(4), Eq 13 with C1 = (0.01 L)^2, C2 = (0.03 L)^2, L = 255)
// of the Rec. 601 luminance of the two images, over every position of an
// 11x11 Gaussian window (sigma 1.5) that lies inside the image; an image
// smaller than the window is one window, uniformly weighted. Same sizes only.
double ssim_luminance(const render::Image& a, const render::Image& b);

// A heat map of the differences, the size of the images: the expected image
// dimmed to grey underneath; pixels that differ at all but within the
// threshold in blue, those past it from yellow (just past) to red (255).
// Same sizes only.
render::Image diff_heat_map(const render::Image& expected, const render::Image& actual,
                            int threshold);

}  // namespace attitude::golden
