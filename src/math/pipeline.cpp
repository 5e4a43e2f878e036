#include "math/pipeline.hpp"

#include <cassert>
#include <cmath>

namespace attitude {

namespace {
constexpr double kDegenerateUp = 1e-9;  // |w x UP| < this |w| |UP|

bool finite(Vec3 v) {
    return is_finite(v);
}

// The world axis least parallel to w; ties go to z, then x, then y so that
// looking straight down with y up puts world +z at the top of the image.
Vec3 fallback_up(Vec3 w) {
    const double ax = std::fabs(w.x), ay = std::fabs(w.y), az = std::fabs(w.z);
    if (az <= ax && az <= ay) return {0, 0, 1};
    if (ax <= ay) return {1, 0, 0};
    return {0, 1, 0};
}
}  // namespace

std::optional<ViewBasis> view_basis(const Observer& observer, std::optional<Vec3> previous_u) {
    if (!finite(observer.eye) || !finite(observer.coi)) return std::nullopt;
    const auto w =
        unit_vector(observer.coi - observer.eye);  // empty if equal, or too far apart for double
    if (!w) return std::nullopt;
    ViewBasis b;
    b.w = *w;

    const auto* hint = std::get_if<UpHint>(&observer.up);
    b.up_used = hint ? hint->up : Vec3{0, 1, 0};
    const auto up = unit_vector(b.up_used);
    if (!up) return std::nullopt;

    Vec3 u = cross(b.w, *up);
    if (length(u) < kDegenerateUp) {
        b.degenerate_up = true;
        if (previous_u && finite(*previous_u)) {
            // Keep last frame's u, minus its component along the new w.
            u = *previous_u - dot(*previous_u, b.w) * b.w;
        }
        if (!previous_u || !(length(u) > kDegenerateUp)) {
            b.up_used = fallback_up(b.w);
            u = cross(b.w, b.up_used);
        }
    }
    b.u = normalized(u);
    b.v = normalized(cross(b.u, b.w));

    if (const auto* tilt = std::get_if<HeadTilt>(&observer.up)) {
        // Roll the head counter-clockwise (as the observer sees it) by tilt.
        const double c = std::cos(tilt->tilt.value), s = std::sin(tilt->tilt.value);
        const Vec3 u0 = b.u, v0 = b.v;
        b.u = c * u0 + s * v0;
        b.v = c * v0 - s * u0;
    }
    return b;
}

Mat4 world_to_eye(const ViewBasis& basis, Vec3 eye) {
    return Mat4::affine(Mat3::from_rows(basis.u, basis.v, basis.w)) * Mat4::translation(-eye);
}

Mat4 eye_to_clip(const Perspective& p) {
    assert(p.angle_of_view.value > 0 && p.angle_of_view.value < 3.14159265358979 && p.aspect > 0 &&
           p.near > 0 && p.far > p.near);
    const double t = std::tan(0.5 * p.angle_of_view.value);
    const double n = p.near, f = p.far;
    Mat4 m;
    if (p.axis == FovAxis::Vertical) {
        m(0, 0) = 1.0 / p.aspect;
        m(1, 1) = 1.0;
    } else {
        m(0, 0) = 1.0;
        m(1, 1) = p.aspect;
    }
    m(2, 2) = t * f / (f - n);
    m(2, 3) = -t * f * n / (f - n);
    m(3, 2) = t;
    return m;
}

Mat4 image_to_screen(Viewport viewport) {
    const double w = viewport.width, h = viewport.height;
    Mat4 m = Mat4::identity();
    m(0, 0) = 0.5 * w;
    m(0, 3) = 0.5 * w;
    m(1, 1) = -0.5 * h;
    m(1, 3) = 0.5 * h;
    return m;
}

PipelinePoint run_pipeline(const StageMatrices& stages, Viewport viewport, Vec3 object_point) {
    PipelinePoint out;
    out.object = object_point;
    out.world = stages.object_to_world.transform_point(object_point);
    out.eye = stages.world_to_eye.transform_point(out.world);
    out.clip = stages.eye_to_clip * Vec4{out.eye.x, out.eye.y, out.eye.z, 1.0};
    const Vec4& c = out.clip;
    if (c.w > 0) {
        const Vec3 ndc{c.x / c.w, c.y / c.w, c.z / c.w};
        out.ndc = ndc;
        out.screen = image_to_screen(viewport).transform_point(ndc);
        out.inside = std::fabs(c.x) <= c.w && std::fabs(c.y) <= c.w && c.z >= 0 && c.z <= c.w;
    }
    return out;
}

}  // namespace attitude
