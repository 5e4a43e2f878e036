// render/frame_checks.hpp: what both backends check before they draw.
#include <gtest/gtest.h>

#include <climits>

#include "render/frame_checks.hpp"

namespace attitude::render {
namespace {

TEST(FrameChecks, RectanglesAreClampedToTheFrameIn64Bits) {
    const PixelBox inside = clamped_to_frame({10, 20, 30, 40}, 100, 100);
    EXPECT_EQ(inside.x0, 10);
    EXPECT_EQ(inside.y1, 60);
    const PixelBox over = clamped_to_frame({-5, 90, 200, 50}, 100, 100);
    EXPECT_EQ(over.x0, 0);
    EXPECT_EQ(over.x1, 100);
    EXPECT_EQ(over.y0, 90);
    EXPECT_EQ(over.y1, 100);
    // x + width overflows an int: still clamped, not wrapped.
    const PixelBox huge = clamped_to_frame({INT_MAX - 1, 0, INT_MAX, 10}, 100, 100);
    EXPECT_TRUE(huge.empty());
    const PixelBox all = clamped_to_frame({INT_MIN, INT_MIN, INT_MAX, INT_MAX}, 64, 48);
    EXPECT_EQ(all.x0, 0);
    EXPECT_EQ(all.x1, 0) << "INT_MIN + INT_MAX = -1: nothing inside";
    EXPECT_TRUE(clamped_to_frame({0, 0, 0, 10}, 64, 48).empty());
}

TEST(FrameChecks, UiCommandsPastTheirListsAreRefused) {
    UiDrawList ui;
    ui.vertices.resize(4);
    ui.indices = {0, 1, 2, 2, 3, 0};
    EXPECT_TRUE(ui_command_in_bounds(ui, {{0, 0, 10, 10}, -1, 0, 6, 0}));
    EXPECT_FALSE(ui_command_in_bounds(ui, {{0, 0, 10, 10}, -1, 0, 0, 0})) << "no indices";
    EXPECT_FALSE(ui_command_in_bounds(ui, {{0, 0, 10, 10}, -1, 3, 6, 0}))
        << "indices past the list";
    EXPECT_FALSE(ui_command_in_bounds(ui, {{0, 0, 10, 10}, -1, 0, 6, 1}))
        << "offset vertex 3 + 1 past the list";
    EXPECT_FALSE(ui_command_in_bounds(ui, {{0, 0, 10, 10}, -1, 0xffffffffu, 2, 0}))
        << "first + count wraps 32 bits";
}

TEST(FrameChecks, PixelToClipMapsTheCornersAndCentre) {
    const auto m = pixel_to_clip(200, 100);  // column-major
    const auto clip = [&](float x, float y) {
        return std::array<float, 2>{m[0] * x + m[4] * y + m[12], m[1] * x + m[5] * y + m[13]};
    };
    EXPECT_EQ(clip(0, 0), (std::array<float, 2>{-1, 1}));
    EXPECT_EQ(clip(200, 100), (std::array<float, 2>{1, -1}));
    EXPECT_EQ(clip(100, 50), (std::array<float, 2>{0, 0}));
}

}  // namespace
}  // namespace attitude::render
