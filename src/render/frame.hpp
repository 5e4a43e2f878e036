// The frame: the same two keys, each method side by side (a row), or methods
// by t values (a filmstrip grid), or one viewport; each viewport with its
// label and the overlays a teacher needs. Knows no graphics API: it speaks
// render::Device.
#pragma once

#include <string>
#include <vector>

#include "math/interpolate.hpp"
#include "math/pipeline.hpp"
#include "model/mesh.hpp"
#include "render/device.hpp"

namespace attitude::render {

enum class Layout { Single, Row, Grid };

struct Overlays {
    bool labels = true;
    bool world_axes = true;
    bool ground_grid = false;
    bool local_axes = true;
    bool key_ghosts = true;
    bool nose_path = true;
    bool rotation_axis = true;
};

struct FrameSpec {
    Orientation from, to;
    std::vector<Method> methods;
    std::vector<double> ts{0.5};
    InterpolationOptions options;
    Layout layout = Layout::Row;

    Observer observer{{1.9, 1.35, 2.95}, {0, 0, 0}};
    Radians angle_of_view = Degrees(40);
    FovAxis fov_axis = FovAxis::Vertical;
    // The angle of view spans each viewport's smaller side, so a tall cell of
    // a row and a wide cell of a grid both show the whole model.
    bool fov_on_smaller_side = true;
    double near = 0.1, far = 100.0;

    int width = 1280, height = 720, samples = 4;
    Color background{0.10f, 0.11f, 0.13f, 1.0f};  // sRGB-encoded, as people write colours
    bool transparent = false;
    Overlays overlays;
    Vec3 light_direction{0.35, 1.0, 0.55};  // toward the light, world space
    double ambient = 0.3;
};

// One viewport's place in the frame and what it shows.
struct ViewportPlan {
    Rect rect;
    Method method;
    double t;
};
std::vector<ViewportPlan> plan_viewports(const FrameSpec& spec);

// The per-stage matrices a viewport's vertex shader gets (SPEC section 2).
StageMatrices stage_matrices(const FrameSpec& spec, const Rect& viewport, const Mat3& object_rotation);

class FrameRenderer {
public:
    // Uploads the model once; frames are then cheap to draw.
    static Result<FrameRenderer> create(Device& device, const model::Model& model);
    // The viewer's extras: `ui`, when given, is drawn over the viewports just
    // before end_frame (its panels, Device::draw_ui); `capture` asks a window
    // device for the pixels (Device::request_capture; headless ones always
    // return them).
    Result<Image> render(const FrameSpec& spec, const UiDrawList* ui = nullptr, bool capture = false);

private:
    FrameRenderer(Device& d, MeshId m) : device_(&d), mesh_(m) {}
    Device* device_;
    MeshId mesh_;
    GeometryId lines_ = -1, text_ = -1;
};

// Uniforms for one draw from the stage matrices.
DrawUniforms draw_uniforms(const StageMatrices& stages, const FrameSpec& spec);

// Text as stb_easy_font draws it, `scale` pixels per font unit, its top-left
// corner at pixel (x, y) of a frame_w x frame_h frame: triangles in the
// frame's NDC, for a draw with identity stages over the whole frame (the
// labels of frame.cpp and frame_roundoff.cpp).
void add_text(std::vector<LineVertex>& out, const std::string& text, float x, float y, float scale, Color c,
              int frame_w, int frame_h);

// sRGB-encoded to linear, per channel (alpha unchanged).
Color srgb_to_linear(Color c);

}  // namespace attitude::render
