// The fixed-angle method drawn as a gimbal (overlays.gimbal_rings): three
// rings in world space, outermost first, and whether two of them coincide.
// scene/frame.cpp draws them in the fixed-angle viewport with their labels
// and the lock banner; the viewer's pipeline panel reads them too.
#pragma once

#include <array>
#include <vector>

#include "math/orientation.hpp"
#include "math/pipeline.hpp"
#include "math/rotation.hpp"
#include "math/vec.hpp"
#include "scene/plan.hpp"

namespace attitude::scene {

// The fixed-angle method drawn as a gimbal. Fixed ORDER (a, b, c) is
// R(c about axes[2]) R(b about axes[1]) R(a about axes[0]) (Eq 2.23): the
// outer ring turns with c about the world axes[2] and carries the middle ring,
// which turns with b about its own axes[1] and carries the inner ring, which
// turns with a about its own axes[0] and carries the aircraft. When b makes the
// inner ring's axis parallel to the outer's (b = ±90 for Tait-Bryan orders,
// 0 or 180 for proper Euler ones) two rings coincide: gimbal lock.
struct GimbalRing {
    char angle_name = 'a';      // which of the fixed angles turns it: 'a', 'b' or 'c'
    Axis local_axis = Axis::X;  // the order's axis it turns about
    Vec3 axis;                  // that axis in world space, unit
    double radius = 1;
    std::vector<Vec3> points;  // a closed loop (first point repeated last), world space
};
struct GimbalRings {
    std::array<GimbalRing, 3> rings;  // outer (c), middle (b), inner (a)
    double lock_alignment = 0;        // |outer axis . inner axis|: 1 at gimbal lock
    bool near_lock = false;           // lock_alignment > cos(5 degrees)
};
GimbalRings gimbal_rings(const FixedAngles& angles, double outer_radius = 1.5, int segments = 64);

// How the rings are drawn in a frame: the overlays' line width and the
// frame's label size and halo (scene/frame.cpp's LabelStyle).
struct GimbalStyle {
    double line_width = 1.5;  // pixels: the rings are 4/3 of it, twice it near the lock
    float label_size = 18;
    Color halo;  // linear
    int halo_width = 1;
    Color background;  // sRGB-encoded, as the frame's lines are fitted to it
};

// The rings drawn into `vp` (the fixed-angle viewport; `world` its stages
// with the identity object-to-world, `frame_uniforms` the frame's identity
// stages): each ring a wide line over everything, its label ("c (xyz z)",
// or the letter alone where the viewport is under 12 ems wide) at its
// highest point on screen, kept inside the viewport and moved down past a
// label already placed; near the lock, a banner across the viewport's foot
// ("GIMBAL LOCK: rings c and a turn about one line", wrapped to its width).
// The labels go to `labels`, clipped to the viewport.
void draw_gimbal_rings(ViewportPlan& vp, const GimbalRings& rings, const AxisOrder& order,
                       const StageMatrices& world, const DrawUniforms& world_uniforms,
                       const DrawUniforms& frame_uniforms, const GimbalStyle& style,
                       std::vector<TextRun>& labels);

}  // namespace attitude::scene
