// The docked layout (issue 13): at every window size down to 1024x640, at UI
// scales 1 to 2, with either column shown or hidden, no viewport of the frame
// is under a panel; the columns take the user's width within their limits;
// a hidden column gives its room to the frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

bool inside(const Rect& inner, const Rect& outer) {
    return inner.x >= outer.x && inner.y >= outer.y &&
           inner.x + inner.width <= outer.x + outer.width &&
           inner.y + inner.height <= outer.y + outer.height;
}

Rect moved(Rect r, const Rect& by) {
    r.x += by.x;
    r.y += by.y;
    return r;
}

TEST(DockLayout, NoViewportIsUnderAPanelAtAnySize) {
    const std::string presets = std::string(ATTITUDE_DATA_DIR) + "/scenarios";
    for (const auto& [w, h] : {std::pair{1024, 640}, std::pair{1280, 720}, std::pair{1366, 768},
                               std::pair{1600, 900}, std::pair{1920, 1080}, std::pair{2560, 1440},
                               std::pair{3840, 2160}, std::pair{1024, 1400}})
        for (double scale : {1.0, 1.25, 1.5, 2.0})
            for (int shown = 0; shown < 4; ++shown)
                for (const char* preset : {"gimbal-lock", "sequence-loop"}) {
                    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " scale " +
                                 std::to_string(scale) + " columns " + std::to_string(shown) + " " +
                                 preset);
                    ViewerState state;
                    ASSERT_TRUE(state.open_preset(preset, presets));
                    state.show_left_column(shown & 1);
                    state.show_right_column(shown & 2);
                    const DockLayout d = dock_layout(state.dock_request(w, h, scale));
                    const Rect window{0, 0, w, h};
                    ASSERT_GT(d.frame.width, 0);
                    ASSERT_GT(d.frame.height, 0);
                    EXPECT_TRUE(inside(d.frame, window));
                    for (const Rect* panel : {&d.left, &d.right, &d.status}) {
                        if (panel->width == 0) continue;
                        EXPECT_TRUE(inside(*panel, window));
                        EXPECT_FALSE(overlaps(*panel, d.frame));
                    }
                    // One column when two would not fit at this scale; with
                    // both on, the right one's panels go in the left.
                    const bool crowded = kMinColumn * scale > kMaxColumnShare * w;
                    EXPECT_EQ(d.one_column, crowded && shown == 3);
                    EXPECT_EQ(d.left.width > 0, bool(shown & 1));
                    EXPECT_EQ(d.right.width > 0, bool(shown & 2) && !d.one_column);
                    if (crowded) {
                        // One column of at least kMinColumn where the window has room for it, at
                        // most 60 %.
                        const Rect& column = d.left.width > 0 ? d.left : d.right;
                        if (shown) {
                            const double points =
                                (shown & 1) ? 430.0 : 440.0;  // the default widths
                            const double want = std::min(points * scale, kMaxOneColumnShare * w);
                            EXPECT_EQ(column.width, static_cast<int>(want));
                        }
                        EXPECT_GE(d.frame.width, w * 4 / 10 - 1);
                    } else {
                        // The frame is at least 40 % of the width: each column takes at most 30 %.
                        EXPECT_GE(d.frame.width, w * 4 / 10);
                    }
                    // Every viewport the state lays out in that frame, in the window.
                    state.set_frame_size(d.frame.width, d.frame.height);
                    for (const auto& cell : state.viewport_cells()) {
                        const Rect r = moved(cell.rect, d.frame);
                        EXPECT_TRUE(inside(r, d.frame));
                        for (const Rect* panel : {&d.left, &d.right, &d.status})
                            EXPECT_FALSE(overlaps(r, *panel));
                    }
                }
}

TEST(DockLayout, ColumnsTakeTheUsersWidthWithinTheirLimits) {
    ViewerState state;
    state.set_column_widths(500, 300);
    DockLayout d = dock_layout(state.dock_request(2560, 1440, 1.0));
    EXPECT_EQ(d.left, (Rect{0, 0, 500, 1440}));
    EXPECT_EQ(d.right, (Rect{2560 - 300, 0, 300, 1440}));
    EXPECT_EQ(d.frame, (Rect{500, 0, 2560 - 800, 1440 - 96}));
    EXPECT_EQ(d.status, (Rect{500, 1440 - 96, 2560 - 800, 96}));
    // Too narrow: kMinColumn points; too wide: 30 % of the window.
    state.set_column_widths(10, 5000);
    d = dock_layout(state.dock_request(1600, 900, 1.5));
    EXPECT_FALSE(d.one_column);
    EXPECT_EQ(d.left.width, 450);   // 300 points at 1.5 pixels a point
    EXPECT_EQ(d.right.width, 480);  // capped at 0.3 * 1600
    // Not finite: ignored, the last widths stay.
    state.set_column_widths(std::nan(""), 320);
    d = dock_layout(state.dock_request(2000, 1000, 1.0));
    EXPECT_EQ(d.left.width, 300);
    EXPECT_EQ(d.right.width, 320);
}

TEST(DockLayout, AProjectorsScaleInASmallWindowGetsOneColumn) {
    // 1280x720 at 1.5: two columns of 300 points would be 450 pixels each,
    // more than 30 % (384): one column holds both, the user's 430 points
    // (645 pixels) being within 60 % of the window.
    ViewerState state;
    DockLayout d = dock_layout(state.dock_request(1280, 720, 1.5));
    EXPECT_TRUE(d.one_column);
    EXPECT_EQ(d.left, (Rect{0, 0, 645, 720}));
    EXPECT_EQ(d.right.width, 0);
    EXPECT_EQ(d.frame, (Rect{645, 0, 1280 - 645, 720 - 144}));
    EXPECT_DOUBLE_EQ(d.column_share, kMaxOneColumnShare);
    // 1024x640 at 2: capped at 60 % of the window.
    d = dock_layout(state.dock_request(1024, 640, 2.0));
    EXPECT_TRUE(d.one_column);
    EXPECT_EQ(d.left.width, 614);
    // F3 hides the Why panels: the left column alone, not "one column" of both.
    ASSERT_TRUE(state.run(Command::ToggleRightColumn));
    d = dock_layout(state.dock_request(1280, 720, 1.5));
    EXPECT_FALSE(d.one_column);
    EXPECT_EQ(d.left.width, 645);
    // The same window at scale 1 keeps two columns of at most 30 %.
    ASSERT_TRUE(state.run(Command::ToggleRightColumn));
    d = dock_layout(state.dock_request(1280, 720, 1.0));
    EXPECT_FALSE(d.one_column);
    EXPECT_EQ(d.left.width, 384);
    EXPECT_EQ(d.right.width, 384);
    EXPECT_DOUBLE_EQ(d.column_share, kMaxColumnShare);
}

TEST(DockLayout, F2AndF3HideTheColumnsAndTheFrameGrows) {
    ViewerState state;
    const int before = dock_layout(state.dock_request(1600, 900, 1.0)).frame.width;
    ASSERT_TRUE(state.run(Command::ToggleLeftColumn));
    EXPECT_FALSE(state.left_column_shown());
    ASSERT_TRUE(state.run(Command::ToggleRightColumn));
    const DockLayout d = dock_layout(state.dock_request(1600, 900, 1.0));
    EXPECT_EQ(d.frame.width, 1600);
    EXPECT_GT(d.frame.width, before);
    EXPECT_EQ(d.frame.x, 0);
    ASSERT_TRUE(state.run(Command::ToggleLeftColumn));
    EXPECT_TRUE(state.left_column_shown());
}

}  // namespace
}  // namespace attitude::viewer
