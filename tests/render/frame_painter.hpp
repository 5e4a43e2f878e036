// The interpolation frame as attitude shot draws it, for the render tests:
// a FrameSpec planned by scene::plan_frame and drawn by render::Painter on
// the device under test, with one model kept on the device.
#pragma once

#include <utility>

#include "render/painter.hpp"
#include "scene/frame.hpp"

namespace attitude::render {

using scene::draw_uniforms;
using scene::FrameSpec;
using scene::layout_cells;
using scene::stage_matrices;

class FramePainter {
  public:
    static Result<FramePainter> create(Device& device, const model::Model& model) {
        return FramePainter(device, scene::share_model(model));
    }
    Result<Image> render(const FrameSpec& spec, const UiDrawList* ui = nullptr) {
        return painter_.draw_image(scene::plan_frame(spec, model_), ui);
    }

  private:
    FramePainter(Device& device, scene::ModelRef model)
        : painter_(device), model_(std::move(model)) {}
    Painter painter_;
    scene::ModelRef model_;
};

}  // namespace attitude::render
