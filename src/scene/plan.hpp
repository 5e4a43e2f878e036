// A frame plan: everything one image shows, decided on the CPU, in the order
// it is drawn. render::Painter draws a plan on any render::Device and decides
// nothing; shot, golden and the viewer all draw plans made by scene::Shot
// (scene/shot.hpp), so that a frame is decided in one place.
//
//   Plan            the image: size, samples, clear colour, the model its mesh
//                   draws show, its viewports, then a frame-wide layer
//   ViewportPlan    one viewport: its rectangle, what it shows (method, t,
//                   stages) and its draws in order
//   MeshDraw        the plan's model with one set of uniforms and state
//   GeometryDraw    overlay lines or triangles, world or frame coordinates
//   TextRun         a label: text, pixel position, size, colour, halo, clip
//                   (not glyphs: the painter sets them in its face)
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "math/interpolate.hpp"
#include "math/pipeline.hpp"
#include "math/sequence.hpp"
#include "model/mesh.hpp"
#include "scene/draw_types.hpp"

namespace attitude::scene {

// A loaded model with an identity of its own: the painter's mesh cache is
// keyed by `id` (never reused in a process) and drops a model's GPU copy
// once the last ModelRef to it is gone.
struct ModelRef {
    std::shared_ptr<const model::Model> model;
    std::uint64_t id = 0;
    // The smallest sphere about the origin holding every vertex (what
    // observer.framing "fit" frames), found once when the model is shared.
    double radius_about_origin = 0;
};
ModelRef share_model(model::Model model);

struct MeshDraw {
    DrawUniforms uniforms;
    DrawState state;
    float opacity = 1.0f;
};

struct GeometryDraw {
    Topology topology = Topology::Lines;
    std::vector<LineVertex> vertices;
    DrawUniforms uniforms;
    DrawState state;
};

using Draw = std::variant<MeshDraw, GeometryDraw>;

struct ViewportPlan {
    Rect rect;
    // What the viewport shows: a method at t with these stages (the
    // interpolation frame), or nothing of the kind (the round-off frame).
    std::optional<Method> method;
    std::optional<Curve> curve;  // a curve through the keys instead of a method
    double t = 0;
    StageMatrices stages;
    std::vector<Draw> draws;
};

// A label in attitude's face (render/label_font.hpp): `size` pixels per em,
// the first line's top-left corner at pixel (x, y), lines split at '\n'.
// `halo`, when not clear, outlines every glyph `halo_width` pixels wide so
// the label reads over lines and the aircraft; `clip`, when it has a size,
// is where the label may draw (the viewport it labels).
struct TextRun {
    std::string text;
    float x = 0, y = 0;
    float size = 16;
    Color color;             // linear
    Color halo{0, 0, 0, 0};  // linear
    Rect clip;
    int halo_width = 1;  // pixels, 1 to 64
};

// The face's advance per em (DejaVu Sans Mono: 1233 of 2048 units), which
// the plan uses to fit labels without the font (tests/render checks it).
inline constexpr double kLabelAdvancePerEm = 1233.0 / 2048.0;

struct Plan {
    int width = 0, height = 0, samples = 1;
    Color clear;  // linear; alpha 0 for a transparent image
    ModelRef model;
    std::vector<ViewportPlan> viewports;
    // Over the whole frame after the viewports, no depth: lines in the
    // frame's normalised device coordinates, then the labels.
    std::vector<LineVertex> frame_lines;
    std::vector<TextRun> labels;
    DrawUniforms frame_uniforms;  // identity stages
};

}  // namespace attitude::scene
