// render/drawn_area.hpp on the CPU: where a draw's points land in pixels
// (the stages, the divide, the viewport with NDC y up), how far around them
// the rasteriser reaches, and the cases it answers with the whole viewport
// because the points do not bound what the GPU draws. Whether the devices
// then resolve the same pixels is tests/render/test_render.cpp's
// ResolvingOnlyTheDrawnArea... on both backends.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "render/drawn_area.hpp"

namespace attitude::render {
namespace {

constexpr std::array<float, 16> kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

DrawUniforms identity_stages() {
    DrawUniforms u;
    u.object_to_world = u.world_to_eye = u.eye_to_clip = u.normal_to_world = kIdentity;
    return u;
}

// Clip w = eye z (column-major: the last row is (0, 0, 1, 0)), so that a
// point's z says which side of the eye plane it is on.
DrawUniforms w_is_z() {
    DrawUniforms u = identity_stages();
    u.eye_to_clip = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
    return u;
}

void expect_box(const PixelBox& b, int x0, int y0, int x1, int y1) {
    EXPECT_EQ(b.x0, x0);
    EXPECT_EQ(b.y0, y0);
    EXPECT_EQ(b.x1, x1);
    EXPECT_EQ(b.y1, y1);
}

TEST(DrawnBox, ThePointsLandThroughTheDivideAndTheViewportWithNdcYUp) {
    // Viewport 200 x 100 at (100, 50) of a 640 x 360 frame. NDC (0, 0.5):
    // x = 100 + 1 * 100 = 200, y = 50 + (1 - 0.5) * 50 = 75 (the upper half).
    const Rect vp{100, 50, 200, 100};
    expect_box(drawn_box(identity_stages(), {{0.0f, 0.5f, 0.0f}}, vp, 640, 360, 1.0), 199, 74, 201,
               76);
    // The same point with w = 2 (through the divide): NDC (0, 0.25).
    DrawUniforms u = w_is_z();
    expect_box(drawn_box(u, {{0.0f, 0.5f, 2.0f}}, vp, 640, 360, 1.0), 199, 86, 201, 89);
    // Two points: the box between them, and their stages applied (a
    // translation by -0.5 in x in object_to_world, column-major).
    u = identity_stages();
    u.object_to_world[12] = -0.5f;
    expect_box(drawn_box(u, {{0.0f, 0.0f, 0.0f}, {1.0f, -1.0f, 0.0f}}, vp, 640, 360, 0.0), 150, 100,
               250, 150);
}

TEST(DrawnBox, IsClampedToTheViewportAndTheFrame) {
    // Far outside the viewport: the viewport (its scissor keeps the pixels).
    const Rect vp{100, 50, 200, 100};
    expect_box(drawn_box(identity_stages(), {{-50.0f, -50.0f, 0.0f}, {50.0f, 50.0f, 0.0f}}, vp, 640,
                         360, 1.0),
               100, 50, 300, 150);
    // A viewport reaching past the frame: cut to the frame.
    expect_box(drawn_box(identity_stages(), {{-50.0f, -50.0f, 0.0f}, {50.0f, 50.0f, 0.0f}},
                         {600, 300, 200, 100}, 640, 360, 1.0),
               600, 300, 640, 360);
    // Entirely outside the frame, or nothing to draw: nothing.
    EXPECT_TRUE(
        drawn_box(identity_stages(), {{0.0f, 0.0f, 0.0f}}, {700, 0, 100, 100}, 640, 360, 1.0)
            .empty());
    EXPECT_TRUE(drawn_box(identity_stages(), std::vector<std::array<float, 3>>{}, vp, 640, 360, 1.0)
                    .empty());
    // All points outside the viewport on one side: nothing of it.
    EXPECT_TRUE(
        drawn_box(identity_stages(), {{5.0f, 0.0f, 0.0f}, {6.0f, 0.1f, 0.0f}}, vp, 640, 360, 1.0)
            .empty());
}

TEST(DrawnBox, APointAtOrBehindTheEyePlaneGivesTheWholeViewport) {
    // The GPU clips a primitive crossing w = 0 in homogeneous space: what it
    // shows is not bounded by the points' projections.
    const Rect vp{100, 50, 200, 100};
    for (float z : {0.0f, -1.0f, -1e-30f})
        expect_box(drawn_box(w_is_z(), {{0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, z}}, vp, 640, 360, 1.0),
                   100, 50, 300, 150);
    // In front, however near: bounded (clamped to the viewport).
    const PixelBox near =
        drawn_box(w_is_z(), {{0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 1e-6f}}, vp, 640, 360, 1.0);
    expect_box(near, 199, 99, 201, 101);
}

TEST(DrawnBox, ANumberThatIsNotFiniteGivesTheWholeViewport) {
    const Rect vp{100, 50, 200, 100};
    const float nan = std::numeric_limits<float>::quiet_NaN(),
                inf = std::numeric_limits<float>::infinity();
    expect_box(
        drawn_box(identity_stages(), {{0.0f, 0.0f, 0.0f}, {nan, 0.0f, 0.0f}}, vp, 640, 360, 1.0),
        100, 50, 300, 150);
    expect_box(drawn_box(identity_stages(), {{inf, 0.0f, 0.0f}}, vp, 640, 360, 1.0), 100, 50, 300,
               150);
    DrawUniforms u = identity_stages();
    u.world_to_eye[0] = nan;
    expect_box(drawn_box(u, {{0.0f, 0.0f, 0.0f}}, vp, 640, 360, 1.0), 100, 50, 300, 150);
}

TEST(DrawnBox, AViewportLargerThanEveryDeviceMapsAsGivenIsTakenWhole) {
    const Rect vp{0, 0, kLargestMappedViewport + 1, 100};
    expect_box(drawn_box(identity_stages(), {{0.0f, 0.0f, 0.0f}}, vp, 8192, 100, 1.0), 0, 0,
               kLargestMappedViewport + 1, 100);
}

TEST(DrawnBox, LinesReachTheirWidthPlusTwoPixelsAndTrianglesOne) {
    // A line's quad (shaders/wide_line.geom) reaches sqrt(2) * w / 2 + 1
    // pixels along x or y at most; the pad is w + 2.
    const Rect vp{0, 0, 200, 100};
    DrawUniforms u = identity_stages();
    u.line[2] = 6.0f;
    const std::vector<LineVertex> segment{{{0.0f, 0.0f, 0.0f}, {1, 1, 1, 1}},
                                          {{0.5f, 0.0f, 0.0f}, {1, 1, 1, 1}}};
    expect_box(drawn_box(u, segment, Topology::Lines, vp, 200, 100), 92, 42, 158, 58);
    expect_box(drawn_box(u, segment, Topology::Triangles, vp, 200, 100), 99, 49, 151, 51);
    EXPECT_DOUBLE_EQ(line_pad(u), 8.0);
}

TEST(BoxCorners, HoldEveryPositionAndKeepANan) {
    // xyz with one float between (a stride of 4).
    const std::vector<float> p{1, -2, 3, 9, -1, 5, 0, 9, 0, 0, 7, 9};
    const auto corners = box_corners(p.data(), 3, 4);
    ASSERT_EQ(corners.size(), 8u);
    std::array<float, 3> lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
    for (const auto& c : corners)
        for (int k = 0; k < 3; ++k)
            lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
    EXPECT_EQ(lo, (std::array<float, 3>{-1, -2, 0}));
    EXPECT_EQ(hi, (std::array<float, 3>{1, 5, 7}));
    EXPECT_TRUE(box_corners(p.data(), 0, 4).empty());
    // A NaN anywhere stays NaN in the corners, so drawn_box answers the
    // whole viewport for the mesh.
    std::vector<float> q = p;
    q[5] = std::numeric_limits<float>::quiet_NaN();
    bool nan = false;
    for (const auto& c : box_corners(q.data(), 3, 4))
        nan = nan || std::isnan(c[1]);
    EXPECT_TRUE(nan);
}

TEST(Hull, HoldsBothAndIgnoresAnEmptyBox) {
    const PixelBox a{0, 0, 10, 10}, b{5, -3, 20, 4};
    expect_box(hull(a, b), 0, -3, 20, 10);
    expect_box(hull(a, {}), 0, 0, 10, 10);
    expect_box(hull({}, b), 5, -3, 20, 4);
}

}  // namespace
}  // namespace attitude::render
