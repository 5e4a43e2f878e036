#include "golden/compare.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace attitude::golden {

namespace {

constexpr int kWindow = 11;     // Wang et al. 2004, section III.C: 11x11 Gaussian window
constexpr double kSigma = 1.5;  // with standard deviation 1.5 samples
constexpr double kC1 = (0.01 * 255) * (0.01 * 255);  // Eq 13's constants, K1 = 0.01, K2 = 0.03
constexpr double kC2 = (0.03 * 255) * (0.03 * 255);

std::vector<double> luminance(const render::Image& image) {
    // Rec. 601 weights on the stored (sRGB-encoded) values: SSIM compares what
    // a viewer of the PNG sees, not linear light.
    std::vector<double> y(static_cast<std::size_t>(image.width) *
                          static_cast<std::size_t>(image.height));
    for (std::size_t i = 0; i < y.size(); ++i) {
        const std::uint8_t* p = &image.rgba[i * 4];
        y[i] = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    }
    return y;
}

std::array<double, kWindow> gaussian_weights() {
    std::array<double, kWindow> w{};
    double sum = 0;
    for (int i = 0; i < kWindow; ++i) {
        const double d = i - kWindow / 2;
        w[static_cast<std::size_t>(i)] = std::exp(-d * d / (2 * kSigma * kSigma));
        sum += w[static_cast<std::size_t>(i)];
    }
    for (double& x : w)
        x /= sum;
    return w;
}

// The separable Gaussian over every window inside the image ("valid"
// positions): (width - 10) x (height - 10) values.
std::vector<double> filtered(const std::vector<double>& v, int width, int height) {
    static const std::array<double, kWindow> w = gaussian_weights();
    const int ow = width - kWindow + 1, oh = height - kWindow + 1;
    std::vector<double> rows(static_cast<std::size_t>(ow) * static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < ow; ++x) {
            double s = 0;
            for (int k = 0; k < kWindow; ++k)
                s += w[static_cast<std::size_t>(k)] *
                     v[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                       static_cast<std::size_t>(x + k)];
            rows[static_cast<std::size_t>(y) * static_cast<std::size_t>(ow) +
                 static_cast<std::size_t>(x)] = s;
        }
    std::vector<double> out(static_cast<std::size_t>(ow) * static_cast<std::size_t>(oh));
    for (int y = 0; y < oh; ++y)
        for (int x = 0; x < ow; ++x) {
            double s = 0;
            for (int k = 0; k < kWindow; ++k)
                s += w[static_cast<std::size_t>(k)] *
                     rows[static_cast<std::size_t>(y + k) * static_cast<std::size_t>(ow) +
                          static_cast<std::size_t>(x)];
            out[static_cast<std::size_t>(y) * static_cast<std::size_t>(ow) +
                static_cast<std::size_t>(x)] = s;
        }
    return out;
}

// Eq 13 for one window's statistics.
double ssim_of(double mx, double my, double vx, double vy, double cxy) {
    return ((2 * mx * my + kC1) * (2 * cxy + kC2)) / ((mx * mx + my * my + kC1) * (vx + vy + kC2));
}

std::string percent(double fraction) {
    char s[32];
    std::snprintf(s, sizeof s, "%.2f%%", 100 * fraction);
    return s;
}

std::string fixed4(double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.4f", v);
    return s;
}

}  // namespace

double ssim_luminance(const render::Image& a, const render::Image& b) {
    assert(a.width == b.width && a.height == b.height);
    const std::vector<double> x = luminance(a), y = luminance(b);
    if (a.width < kWindow || a.height < kWindow) {
        // One window over the whole image, uniform weights.
        const double n = static_cast<double>(x.size());
        double mx = 0, my = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            mx += x[i], my += y[i];
        mx /= n, my /= n;
        double vx = 0, vy = 0, cxy = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            vx += (x[i] - mx) * (x[i] - mx);
            vy += (y[i] - my) * (y[i] - my);
            cxy += (x[i] - mx) * (y[i] - my);
        }
        return ssim_of(mx, my, vx / n, vy / n, cxy / n);
    }
    std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
        xx[i] = x[i] * x[i], yy[i] = y[i] * y[i], xy[i] = x[i] * y[i];
    const auto mx = filtered(x, a.width, a.height), my = filtered(y, a.width, a.height);
    const auto mxx = filtered(xx, a.width, a.height), myy = filtered(yy, a.width, a.height),
               mxy = filtered(xy, a.width, a.height);
    double sum = 0;
    for (std::size_t i = 0; i < mx.size(); ++i) {
        // Variances from E[x^2] - E[x]^2 can come out a hair below zero.
        const double vx = std::max(0.0, mxx[i] - mx[i] * mx[i]);
        const double vy = std::max(0.0, myy[i] - my[i] * my[i]);
        sum += ssim_of(mx[i], my[i], vx, vy, mxy[i] - mx[i] * my[i]);
    }
    return sum / static_cast<double>(mx.size());
}

Comparison compare_images(const render::Image& expected, const render::Image& actual,
                          const Tolerance& tolerance) {
    Comparison c;
    c.expected_width = expected.width, c.expected_height = expected.height;
    c.actual_width = actual.width, c.actual_height = actual.height;
    c.same_size = expected.width == actual.width && expected.height == actual.height;
    if (!c.same_size) {
        c.summary = "size mismatch: the golden is " + std::to_string(expected.width) + "x" +
                    std::to_string(expected.height) + ", the render " +
                    std::to_string(actual.width) + "x" + std::to_string(actual.height);
        return c;
    }
    const std::size_t pixels =
        static_cast<std::size_t>(expected.width) * static_cast<std::size_t>(expected.height);
    for (std::size_t i = 0; i < pixels; ++i) {
        int worst = 0;
        for (std::size_t k = 0; k < 4; ++k)
            worst = std::max(worst,
                             std::abs(int(expected.rgba[i * 4 + k]) - int(actual.rgba[i * 4 + k])));
        c.max_channel_difference = std::max(c.max_channel_difference, worst);
        if (worst > tolerance.per_pixel_threshold) ++c.differing_pixels;
    }
    c.differing_fraction =
        pixels ? static_cast<double>(c.differing_pixels) / static_cast<double>(pixels) : 0.0;
    c.ssim = pixels ? ssim_luminance(expected, actual) : 1.0;
    const bool few_differ = c.differing_fraction <= tolerance.max_differing_fraction;
    const bool similar = c.ssim >= tolerance.min_ssim;
    c.passed = few_differ && similar;
    c.summary = percent(c.differing_fraction) + " of pixels differ by more than " +
                std::to_string(tolerance.per_pixel_threshold) +
                (few_differ ? " (at most " : " (MORE than the allowed ") +
                percent(tolerance.max_differing_fraction) + "); SSIM " + fixed4(c.ssim) +
                (similar ? " (at least " : " (BELOW the minimum ") + fixed4(tolerance.min_ssim) +
                "); largest channel difference " + std::to_string(c.max_channel_difference);
    return c;
}

render::Image diff_heat_map(const render::Image& expected, const render::Image& actual,
                            int threshold) {
    assert(expected.width == actual.width && expected.height == actual.height);
    render::Image map;
    map.width = expected.width, map.height = expected.height;
    map.rgba.resize(expected.rgba.size());
    const std::size_t pixels = map.rgba.size() / 4;
    for (std::size_t i = 0; i < pixels; ++i) {
        const std::uint8_t* e = &expected.rgba[i * 4];
        const std::uint8_t* a = &actual.rgba[i * 4];
        std::uint8_t* out = &map.rgba[i * 4];
        int worst = 0;
        for (std::size_t k = 0; k < 4; ++k)
            worst = std::max(worst, std::abs(int(e[k]) - int(a[k])));
        if (worst == 0) {
            const auto grey =
                static_cast<std::uint8_t>(0.25 * (0.299 * e[0] + 0.587 * e[1] + 0.114 * e[2]));
            out[0] = out[1] = out[2] = grey;
        } else if (worst <= threshold) {
            out[0] = 40, out[1] = 90, out[2] = 255;
        } else {
            // Yellow just past the threshold, red at 255.
            const double s =
                threshold >= 255 ? 1.0 : double(worst - threshold) / double(255 - threshold);
            out[0] = 255, out[1] = static_cast<std::uint8_t>(std::lround(230 * (1 - s))),
            out[2] = 0;
        }
        out[3] = 255;
    }
    return map;
}

}  // namespace attitude::golden
