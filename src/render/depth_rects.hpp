// Where a frame's depth buffer may hold anything but begin_frame's clear
// value, for both devices' set_viewport (render/device.hpp: "clears its
// depth"). A rectangle that no depth-writing draw has touched since
// begin_frame is still clear, so a viewport there needs no clear of its own;
// the layouts' viewports are disjoint (scene/frame.hpp), so a frame of them
// clears depth once, at the start. That matters on llvmpipe: a scissored
// depth clear is a draw of its own there, with its own shaders to load, and
// the five clears of the default row were 9% of a one-shot `attitude shot`
// (169 against 155 ms). Overlapping viewports are still cleared.
#pragma once

#include <vector>

namespace attitude::render {

// Pixels [x0, x1) x [y0, y1) of the frame, from its top-left corner.
struct PixelBox {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    bool meets(const PixelBox& o) const {
        return !empty() && !o.empty() && x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
    }
};

class DepthWrittenRects {
  public:
    // A new frame: its depth is the clear value everywhere; draws go to the
    // whole frame until a viewport is set.
    void begin_frame(int width, int height) {
        written_.clear();
        current_ = {0, 0, width, height};
        current_written_ = false;
    }
    // A draw that writes depth, inside the current viewport's scissor.
    void wrote_depth() {
        if (current_written_ || current_.empty()) return;
        written_.push_back(current_);
        current_written_ = true;
    }
    // The next viewport's scissor rectangle: whether its depth must be
    // cleared (some depth was written inside it this frame).
    bool set_viewport(const PixelBox& scissor) {
        set_scissor(scissor);
        for (const PixelBox& w : written_)
            if (w.meets(scissor)) return true;
        return false;
    }
    // A scissor set without a viewport's clear (after the panels).
    void set_scissor(const PixelBox& scissor) {
        current_ = scissor;
        current_written_ = false;
    }

  private:
    std::vector<PixelBox> written_;  // scissors that depth-writing draws used
    PixelBox current_;
    bool current_written_ = false;
};

}  // namespace attitude::render
