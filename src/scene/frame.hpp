// The interpolation frame: the same two keys, each method side by side (a
// row), or methods by t values (a filmstrip grid), or one viewport; each
// viewport with its label and the overlays a teacher needs. Turns a FrameSpec
// into a Plan (scene/plan.hpp) on the CPU.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "math/interpolate.hpp"
#include "math/pipeline.hpp"
#include "math/sequence.hpp"
#include "scene/plan.hpp"

namespace attitude::scene {

// One frame's settings, resolved from a scenario (frame_spec in
// scene/shot.hpp). Every default is the default Scenario's: this struct
// declares none of its own.
struct FrameSpec {
    FrameSpec();
    // The settings of `scenario` that do not change from frame to frame: the
    // observer of its first frame, its view volume, image, overlays,
    // lighting, layout and methods (frame_spec adds keys, t and the
    // frame's observer).
    explicit FrameSpec(const Scenario& scenario);

    Orientation from, to;
    // A keyframe sequence (SPEC section 9) instead of from and to: each t
    // then stands for the time first + t (last - first), the nose path runs
    // over the whole sequence and marks the keys, and the ghosts are the
    // keys of the segment shown. Empty: the two keys from and to.
    std::vector<Keyframe> sequence;
    std::vector<CubicTangents> tangents;  // a glTF CUBICSPLINE channel's, for gltf-cubicspline
    std::vector<Method> methods;
    std::vector<Curve> curves;  // shown after the methods
    std::vector<double> ts{0.5};
    InterpolationOptions options;
    Layout layout = Layout::Row;

    Observer observer;
    Radians angle_of_view;
    FovAxis fov_axis;
    // When set, the angle of view spans each viewport's smaller side, so a
    // tall cell of a row and a wide cell of a grid both show the whole model
    // (the round-off frame's views); scenarios say which side (fov_axis).
    bool fov_on_smaller_side = false;
    // observer.framing "fit": each viewport's angle spans its smaller side
    // and frames a sphere of model_radius about the world origin (where the
    // model turns: it is drawn at the origin), grown to the nose path and
    // the local axes where they are shown, at kFitShare of that side; no
    // radius known (0) or the eye inside the sphere: the angle as fixed.
    Scenario::ObserverSettings::Framing framing = Scenario::ObserverSettings::Framing::Fixed;
    double model_radius = 0;
    double near, far;

    int width, height, samples;
    Color background;  // sRGB-encoded, as people write colours
    bool transparent;
    Scenario::Overlays overlays;
    Vec3 light_direction;  // toward the light, world space
    double ambient;
};

// Vertex `vertex` of `model`: an index into every primitive's positions in
// turn (overlays.picked_vertex, the viewer's pick); none past the last.
std::optional<Vec3> model_vertex(const model::Model& model, int vertex);

// The rectangles of a layout of `methods` x `ts` in a width x height frame:
// single, the whole frame (the first method at the first t); row, a column
// per method; grid, methods down and t across (a filmstrip per method).
// Cells split the frame at x0 = col * width / cols, so they tile it exactly.
// The curves come after the methods, as more rows or columns; a curve's
// cell has `curve` set (and `method` says nothing).
struct Cell {
    Rect rect;
    Method method;
    double t;
    std::optional<Curve> curve;
};
std::vector<Cell> layout_cells(Layout layout, const std::vector<Method>& methods,
                               const std::vector<double>& ts, int width, int height,
                               const std::vector<Curve>& curves = {});
std::vector<Cell> layout_cells(const FrameSpec& spec);

// The axis along a viewport's smaller side (horizontal for a tall or square
// cell): what fov_on_smaller_side spans, and the viewer's row.
FovAxis smaller_side(const Rect& viewport);

// observer.framing "fit": the sphere's outline spans this share of the
// viewport's smaller side (tangents: the margin is the same at any angle).
inline constexpr double kFitShare = 0.9;
// The full angle of view that frames a sphere of `radius` about `centre`
// from `observer` (looking at its COI) with kFitShare: the angle between
// the view direction and the centre, plus the sphere's half angle, each side
// (Eq 2.6's half-angle tangent, scaled by 1 / kFitShare). None when the eye
// is inside the sphere or the angle would reach 170 degrees.
std::optional<Radians> angle_framing_sphere(const Observer& observer, Vec3 centre, double radius);

// The angle of view `spec` gives `viewport` and the side it spans: fov_deg
// along fov_axis (or the smaller side), or with observer.framing "fit" the
// angle that frames the model, grown to the nose path and the local axes
// where they are shown (they turn with it), as angle_framing_sphere does.
struct AngleOfView {
    Radians angle;
    FovAxis axis;
};
AngleOfView angle_of_view_in(const FrameSpec& spec, const Rect& viewport);

// The radius of the smallest sphere about the origin holding every vertex of
// `model` (object space: where it turns).
double radius_about_origin(const model::Model& model);

// The per-stage matrices a viewport's vertex shader gets (SPEC section 2):
// object to world (the orientation, eq 2.1's rotation part), world to eye
// (the observer's u, v, w basis, section 2.1.2) and eye to clip (the
// perspective, section 2.1.3) for a viewport of this size.
StageMatrices stage_matrices(const FrameSpec& spec, const Rect& viewport,
                             const Mat3& object_rotation);

// Uniforms for one draw from the stage matrices; normals go through the
// cofactor of object to world (eq 2.9's inverse transpose, up to scale).
DrawUniforms draw_uniforms(const StageMatrices& stages, const FrameSpec& spec);

// The label of one viewport: the method and t, then the determinant and
// orthonormality error (matrix lerp), the angle covered (slerp), or how far
// it is from slerp (the others). For a sequence (or a curve) instead: the
// method or curve and the time, then the segment's keys and the angular
// speed there ("K1-K2  63.2 deg/s", per unit of the keys' time).
std::string label_text(const FrameSpec& spec, Method method, double t);
std::string label_text(const FrameSpec& spec, SequenceMethod shown, double t);

// The spec's keys as a sequence: `sequence`, or from and to at times 0 and 1.
Sequence frame_sequence(const FrameSpec& spec);

// The label inks for a background (sRGB-encoded): light on a dark one, dark
// on a light one, whichever contrasts more by WCAG 2's contrast ratio
// ((L1 + 0.05) / (L2 + 0.05) of the relative luminances). `main` for the
// labels, `quiet` for a caption inside a viewport, `note` for a line under
// the whole image. Linear colours. With a transparent
// image the background's own colour still decides: it is what the figure
// was meant to sit on.
struct LabelInks {
    Color main, quiet, note;
};
LabelInks label_inks(Color background);
double relative_luminance(
    Color srgb);  // WCAG 2: of the linear r, g, b, 0.2126 r + 0.7152 g + 0.0722 b

// Line colours for a background (sRGB-encoded): on a light one (relative
// luminance above 0.18) every colour darker than it needs is scaled down,
// hue kept, until it has WCAG 2's 3:1 contrast for graphics against it; on a
// dark one the colours are as drawn (they were chosen for it).
void fit_lines_to_background(std::vector<LineVertex>& lines, Color background);

// The overlay lines' width in pixels for an image (overlays.line_width, else
// 1.5 per 720 rows and at least 1); draw_uniforms puts it in DrawUniforms::line.
double line_width(const Scenario::Overlays& overlays, int image_height);

// One frame's labels: one size for all of them (overlays.label_size, else
// the image height / 40 and at least 12, made smaller, down to 9, until
// every label fits the room it has, across and down), the pad between a
// label and its viewport's corner, the inks (overlays.label_color for all
// three, else label_inks) and the halo: the background itself on an opaque
// image; on a transparent one, black or white at 90 %, whichever contrasts
// with the ink, so the label reads on whatever the figure is laid over.
struct LabelStyle {
    float size = 16, pad = 4;
    LabelInks inks;
    Color halo;  // linear
    // A sixteenth of the em on an opaque image (1 pixel at 18): it parts the
    // ink from lines. A ninth on a transparent one (2 at 18): there it is
    // the ground the ink stands on, over whatever the figure is laid.
    int halo_width = 1;
};
// A label's room: the pixels across (and, when known, down) it has, its
// longest line's length and its number of lines.
struct LabelRoom {
    int width = 0;
    std::size_t longest = 0;
    int height = 0;  // 0: no limit
    std::size_t lines = 1;
};
std::size_t longest_line(const std::string& text);
std::size_t line_count(const std::string& text);
LabelStyle label_style(const Scenario::Overlays& overlays, Color background, bool transparent,
                       int image_height, const std::vector<LabelRoom>& rooms);

// `plan` drawn at (x, y) of a larger frame of width x height (the viewer's
// window, with the plan's frame between its panels): every viewport and
// label moved by (x, y), the frame lines mapped into the larger frame's
// normalised device coordinates. The plan's own size must fit at (x, y).
Plan placed_in(Plan plan, int x, int y, int width, int height);

// The whole frame: per cell, the model at the interpolated orientation, the
// world overlays, the key ghosts; then the labels (label_style), each cut
// to its viewport.
Plan plan_frame(const FrameSpec& spec, const ModelRef& model);

}  // namespace attitude::scene
