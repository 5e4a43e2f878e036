// The display pipeline of the chapter's section 2.1.1 and 2.1.7 (SPEC section
// 2): object -> world -> eye -> clip -> divide -> NDC -> screen. The vertex
// shaders apply the first three as separate per-stage matrices built here; the
// CPU chain in double precision is what the GPU's output is compared with.
#pragma once

#include <optional>
#include <variant>

#include "math/angle.hpp"
#include "math/mat.hpp"

namespace attitude {

// The observer's up: either a hint that need not be perpendicular to the view
// direction (Eq 2.2), or a head tilt away from "straight up" about the view
// direction (world y as the hint, then a roll).
struct UpHint {
    Vec3 up{0, 1, 0};
};
struct HeadTilt {
    Radians tilt;  // positive rolls the head counter-clockwise as the observer sees it
};

struct Observer {
    Vec3 eye;
    Vec3 coi;  // centre of interest
    std::variant<UpHint, HeadTilt> up = UpHint{};
};

// The observer's left-handed frame: u right, v up, w along the view.
struct ViewBasis {
    Vec3 u, v, w;
    Vec3 up_used;                // the hint actually used
    bool degenerate_up = false;  // the hint was (nearly) parallel to w and was replaced
};

// Eqs 2.1 and 2.2: w = COI - EYE, u = w x UP, v = u x w, normalised. When UP is
// (nearly) parallel to w, u is undefined: with previous_u (the viewer passes
// last frame's) u is that vector made perpendicular to w; otherwise the hint is
// replaced by the world axis least parallel to w (docs/conventions.md). Empty
// only when EYE == COI or an input is not finite.
std::optional<ViewBasis> view_basis(const Observer& observer,
                                    std::optional<Vec3> previous_u = std::nullopt);

// Translate EYE to the origin, then the rotation whose rows are u, v, w. Its
// 3x3 part has determinant -1: world space is right-handed, eye space
// left-handed.
Mat4 world_to_eye(const ViewBasis& basis, Vec3 eye);

enum class FovAxis { Vertical, Horizontal };

struct Perspective {
    Radians angle_of_view;  // full angle, along `axis`
    FovAxis axis = FovAxis::Vertical;
    double aspect = 1.0;  // width / height
    double near = 0.1;
    double far = 100.0;
};

// The chapter's form: clip w = z_e tan(phi) with phi the half angle of view
// along the chosen axis; z_ndc runs from 0 at near to 1 at far. Equal to GLM's
// perspectiveLH_ZO times tan(phi), so it gives the same image. Requires
// 0 < angle < pi, aspect > 0, 0 < near < far.
Mat4 eye_to_clip(const Perspective& p);

// x_s = (x_ndc + 1) / 2 * W, y_s = (1 - y_ndc) / 2 * H, z kept: pixel (i, j)
// covers [i, i+1) x [j, j+1) with its centre at (i + 0.5, j + 0.5).
struct Viewport {
    int width = 1;
    int height = 1;
};
Mat4 image_to_screen(Viewport viewport);

// What a vertex shader receives: one matrix per stage, applied in turn.
struct StageMatrices {
    Mat4 object_to_world = Mat4::identity();
    Mat4 world_to_eye = Mat4::identity();
    Mat4 eye_to_clip = Mat4::identity();
};

struct PipelinePoint {
    Vec3 object, world, eye;
    Vec4 clip;
    std::optional<Vec3> ndc;     // empty when clip w <= 0
    std::optional<Vec3> screen;  // x, y in pixels, z the depth in [0, 1]
    bool inside = false;         // within the view volume
};

PipelinePoint run_pipeline(const StageMatrices& stages, Viewport viewport, Vec3 object_point);

}  // namespace attitude
