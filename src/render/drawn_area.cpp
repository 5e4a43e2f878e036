#include "render/drawn_area.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/frame_checks.hpp"

namespace attitude::render {

namespace {

// m * (x, y, z, w) for a column-major 4x4 (as GLSL's mat4 and the uniform
// block hold it), in double: the bound must not lose what the GPU keeps.
std::array<double, 4> times(const std::array<float, 16>& m, const std::array<double, 4>& p) {
    std::array<double, 4> r{};
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
            r[row] += double(m[col * 4 + row]) * p[col];
    return r;
}

// The box of the points' projections into the viewport, in pixels from the
// frame's top-left corner, grown by pad; the viewport's box when a point
// cannot be projected so (see drawn_area.hpp).
template <typename PositionOf>
PixelBox projected_box(const DrawUniforms& u, std::size_t count, PositionOf position_of,
                       const Rect& viewport, int frame_width, int frame_height, double pad) {
    const PixelBox whole = clamped_to_frame(viewport, frame_width, frame_height);
    if (whole.empty() || count == 0) return {};
    if (viewport.width > kLargestMappedViewport || viewport.height > kLargestMappedViewport)
        return whole;
    double x_lo = std::numeric_limits<double>::infinity(), y_lo = x_lo, x_hi = -x_lo, y_hi = -x_lo;
    for (std::size_t i = 0; i < count; ++i) {
        const std::array<float, 3> p = position_of(i);
        const std::array<double, 4> object{double(p[0]), double(p[1]), double(p[2]), 1.0};
        const std::array<double, 4> clip =
            times(u.eye_to_clip, times(u.world_to_eye, times(u.object_to_world, object)));
        // The GPU clips a primitive that crosses w = 0 in homogeneous space:
        // the visible part's projection is not bounded by the points'. (For
        // a wide line shaders/wide_line.geom moves an end to w = 1e-5 along
        // the segment, which stays between the two projections.)
        if (!(clip[3] > 0)) return whole;
        // OpenGL's y convention (shaders/pipeline.glsl): NDC y up, rows from
        // the top. Vulkan negates clip y and counts rows down: the same rows.
        const double x = viewport.x + (clip[0] / clip[3] + 1.0) * 0.5 * viewport.width;
        const double y = viewport.y + (1.0 - clip[1] / clip[3]) * 0.5 * viewport.height;
        if (!std::isfinite(x) || !std::isfinite(y)) return whole;
        x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
        y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
    // Outside the viewport the device's scissor keeps the pixels.
    const auto edge = [](double v, int lo, int hi) {
        return static_cast<int>(std::clamp(v, double(lo), double(hi)));
    };
    PixelBox box{edge(std::floor(x_lo - pad), whole.x0, whole.x1),
                 edge(std::floor(y_lo - pad), whole.y0, whole.y1),
                 edge(std::ceil(x_hi + pad), whole.x0, whole.x1),
                 edge(std::ceil(y_hi + pad), whole.y0, whole.y1)};
    return box.empty() ? PixelBox{} : box;
}

}  // namespace

PixelBox drawn_box(const DrawUniforms& u, const std::vector<std::array<float, 3>>& points,
                   const Rect& viewport, int frame_width, int frame_height, double pad) {
    return projected_box(
        u, points.size(), [&](std::size_t i) { return points[i]; }, viewport, frame_width,
        frame_height, pad);
}

PixelBox drawn_box(const DrawUniforms& u, const std::vector<LineVertex>& vertices,
                   Topology topology, const Rect& viewport, int frame_width, int frame_height) {
    const double pad = topology == Topology::Lines ? line_pad(u) : kTrianglePad;
    return projected_box(
        u, vertices.size(),
        [&](std::size_t i) {
            const LineVertex& v = vertices[i];
            return std::array<float, 3>{v.position[0], v.position[1], v.position[2]};
        },
        viewport, frame_width, frame_height, pad);
}

std::vector<std::array<float, 3>> box_corners(const float* positions, std::size_t count,
                                              std::size_t stride) {
    if (count == 0) return {};
    std::array<float, 3> lo{positions[0], positions[1], positions[2]}, hi = lo;
    for (std::size_t i = 1; i < count; ++i)
        for (std::size_t k = 0; k < 3; ++k) {
            // A NaN position goes into the box as NaN, so that drawn_box
            // answers the whole viewport for it.
            const float v = positions[i * stride + k];
            if (std::isnan(v)) lo[k] = hi[k] = v;
            if (std::isnan(lo[k])) continue;
            lo[k] = std::min(lo[k], v), hi[k] = std::max(hi[k], v);
        }
    std::vector<std::array<float, 3>> corners;
    for (int c = 0; c < 8; ++c)
        corners.push_back(
            {(c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2]});
    return corners;
}

PixelBox hull(const PixelBox& a, const PixelBox& b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

}  // namespace attitude::render
