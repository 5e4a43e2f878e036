// Where a frame's draws can have touched its pixels, computed on the CPU
// from what the painter sends (render/painter.cpp): the box of a draw's
// points carried through the draw's own stages (object -> world -> eye ->
// clip, as shaders/pipeline.glsl runs them), then the divide and the
// viewport, grown by what the rasteriser adds around them. Outside the
// union of a frame's boxes every sample still holds the clear colour, so a
// multisampled device need not resolve there (Device::set_drawn_area): on
// llvmpipe and lavapipe the resolve of every pixel was a third of a
// sequence frame, and the aircraft of a five-method row covers about a
// third of the image (tools/bench/README.md, 2026-12-25).
//
// The boxes only ever err large: where a draw cannot be bounded this way
// (a point at or behind the eye plane, where the GPU clips in homogeneous
// space; a coordinate that is not finite; a viewport larger than every
// device maps as given) the box is the draw's whole viewport.
#pragma once

#include <array>
#include <vector>

#include "render/depth_rects.hpp"
#include "scene/draw_types.hpp"

namespace attitude::render {

// Pixels the rasteriser may cover beyond a point's projection. A triangle's
// samples lie inside its pixel, so one pixel covers rounding; a wide line
// (shaders/wide_line.geom) reaches half its width plus one pixel of fringe
// across itself and half its width beyond each end, at most
// sqrt(2) * width / 2 + 1 along x or y: its width plus two is safe.
inline constexpr double kTrianglePad = 1.0;
inline double line_pad(const DrawUniforms& u) {
    return double(u.line[2]) + 2.0;
}

// The largest viewport side mapped as given everywhere: Vulkan's
// guaranteed maxViewportDimensions (GL 4.5 guarantees 16384). A larger one
// may be clamped by the device, so its draws are bounded by the viewport.
inline constexpr int kLargestMappedViewport = 4096;

// The pixels of `viewport` (top-left origin) inside a width x height frame
// that a draw of `points` (object space) through `u`'s stages can touch,
// `pad` pixels around their projections; empty when no point is given or
// the viewport lies outside the frame.
PixelBox drawn_box(const DrawUniforms& u, const std::vector<std::array<float, 3>>& points,
                   const Rect& viewport, int frame_width, int frame_height, double pad);
// The same for overlay geometry: its vertices' positions, padded for its
// topology (lines by their width, triangles by kTrianglePad).
PixelBox drawn_box(const DrawUniforms& u, const std::vector<LineVertex>& vertices,
                   Topology topology, const Rect& viewport, int frame_width, int frame_height);

// The eight corners of the axis-aligned box holding `positions` (xyz
// triples, 3 floats apart by `stride` floats), or none for no positions.
std::vector<std::array<float, 3>> box_corners(const float* positions, std::size_t count,
                                              std::size_t stride);

// The smallest box holding both.
PixelBox hull(const PixelBox& a, const PixelBox& b);

}  // namespace attitude::render
