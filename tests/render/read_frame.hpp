// end_frame, then read_pixels: the frame's pixels, or the first error.
#pragma once

#include "render/device.hpp"

namespace attitude::render {

inline Result<Image> end_and_read(Device& device) {
    if (auto ended = device.end_frame(); !ended) return ended.error();
    return device.read_pixels();
}

}  // namespace attitude::render
