#include "scene/gimbal_rings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "scene/frame.hpp"

namespace attitude::scene {

GimbalRings gimbal_rings(const FixedAngles& angles, double outer_radius, int segments) {
    segments = std::max(segments, 8);
    const auto& axes = angles.order.axes;
    const auto unit_axis = [](Axis a) {
        Vec3 e{};
        e[static_cast<int>(a)] = 1;
        return e;
    };
    // Eq 2.23 read as a gimbal: R = R(c) R(b) R(a), outermost first.
    const Mat3 outer = rotation_about(axes[2], angles.c);
    const Mat3 middle = outer * rotation_about(axes[1], angles.b);
    const Mat3 inner = middle * rotation_about(axes[0], angles.a);
    const std::array<const Mat3*, 3> frames{&outer, &middle, &inner};
    const std::array<Axis, 3> ring_axes{axes[2], axes[1], axes[0]};
    const std::array<char, 3> names{'c', 'b', 'a'};
    const std::array<double, 3> scale{1.0, 0.85, 0.7};

    GimbalRings out;
    for (std::size_t k = 0; k < 3; ++k) {
        GimbalRing& ring = out.rings[k];
        ring.angle_name = names[k];
        ring.local_axis = ring_axes[k];
        ring.radius = outer_radius * scale[k];
        // Each ring spins about its axis inside the ring that carries it, so
        // its axis is the carrier's frame applied to the local axis.
        const Mat3& carrier = k == 0 ? Mat3::identity() : *frames[k - 1];
        ring.axis = carrier * unit_axis(ring_axes[k]);
        const int i = (static_cast<int>(ring_axes[k]) + 1) % 3,
                  j = (static_cast<int>(ring_axes[k]) + 2) % 3;
        Vec3 ei{}, ej{};
        ei[i] = 1;
        ej[j] = 1;
        for (int s = 0; s <= segments; ++s) {
            const double phi = 2.0 * std::numbers::pi * (s == segments ? 0 : s) / segments;
            ring.points.push_back(*frames[k] *
                                  (ring.radius * (std::cos(phi) * ei + std::sin(phi) * ej)));
        }
    }
    out.lock_alignment = std::fabs(dot(out.rings[0].axis, out.rings[2].axis));
    out.near_lock = out.lock_alignment > std::cos(to_radians(5.0));
    return out;
}

namespace {

// DejaVu Sans Mono's line height per em (2384 / 2048 units).
constexpr double kLineHeightPerEm = 2384.0 / 2048.0;

// A colour (sRGB-encoded) as the frame's lines are drawn on `background`:
// linear, and darkened on a light background to 3:1 contrast.
Color ink_on(Color srgb, Color background) {
    std::vector<LineVertex> one{{{0, 0, 0}, {0, 0, 0, 0}}};
    const Color linear = srgb_to_linear(srgb);
    one[0].color[0] = linear.r, one[0].color[1] = linear.g, one[0].color[2] = linear.b,
    one[0].color[3] = linear.a;
    fit_lines_to_background(one, background);
    return {one[0].color[0], one[0].color[1], one[0].color[2], one[0].color[3]};
}

// `text` broken at spaces into lines of at most `columns` characters.
std::string wrapped(const std::string& text, std::size_t columns) {
    std::string out, line;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find(' ', start);
        if (end == std::string::npos) end = text.size();
        const std::string word = text.substr(start, end - start);
        if (!line.empty() && line.size() + 1 + word.size() > columns) {
            out += (out.empty() ? "" : "\n") + line;
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
        start = end + 1;
    }
    return out + (out.empty() ? "" : "\n") + line;
}

void add_banner(ViewportPlan& vp, const DrawUniforms& frame_uniforms, const GimbalStyle& style,
                bool roomy, std::vector<TextRun>& labels) {
    const Rect& r = vp.rect;
    const double size = double(style.label_size);
    const double advance = kLabelAdvancePerEm * size;
    const auto columns =
        static_cast<std::size_t>(std::max(1.0, std::floor((r.width - 12) / advance)));
    const std::string text =
        wrapped(roomy ? "GIMBAL LOCK: rings c and a turn about one line" : "GIMBAL LOCK", columns);
    const double height = double(line_count(text)) * kLineHeightPerEm * size + 8;
    // Two triangles in the viewport's normalised device coordinates (y up).
    const float top = float(-1 + 2 * std::min(height, double(r.height)) / r.height);
    const Color fill = srgb_to_linear({0.35f, 0.08f, 0.05f, 0.85f});
    std::vector<LineVertex> quad;
    for (const auto& [x, y] : {std::pair{-1.0f, -1.0f},
                               {1.0f, -1.0f},
                               {1.0f, top},
                               {-1.0f, -1.0f},
                               {1.0f, top},
                               {-1.0f, top}})
        quad.push_back({{x, y, 0}, {fill.r, fill.g, fill.b, fill.a}});
    vp.draws.push_back(GeometryDraw{
        Topology::Triangles, std::move(quad), frame_uniforms,
        DrawState{
            .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = true}});
    labels.push_back({text, float(r.x + 6), float(r.y + r.height - height + 4), style.label_size,
                      srgb_to_linear({1.0f, 0.75f, 0.6f, 1}), Color{0, 0, 0, 0}, r, 1});
}

}  // namespace

void draw_gimbal_rings(ViewportPlan& vp, const GimbalRings& rings, const AxisOrder& order,
                       const StageMatrices& world, const DrawUniforms& world_uniforms,
                       const DrawUniforms& frame_uniforms, const GimbalStyle& style,
                       std::vector<TextRun>& labels) {
    const Rect& r = vp.rect;
    const Color colours[3] = {
        {0.95f, 0.55f, 0.2f, 1}, {0.85f, 0.85f, 0.3f, 1}, {0.3f, 0.85f, 0.9f, 1}};
    // Wider than the other overlays, and wider still at the lock, so that
    // the rings read as the thing the figure is about.
    DrawUniforms wide = world_uniforms;
    wide.line[2] = float(style.line_width * (rings.near_lock ? 2.0 : 4.0 / 3.0));
    const DrawState over_everything{
        .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = true};
    // In a narrow cell (a row of eight at 1280 wide) the labels are the
    // angles' letters, so that they do not cover the rings they explain.
    const double size = double(style.label_size);
    const double advance = kLabelAdvancePerEm * size;
    const double line_height = kLineHeightPerEm * size;
    const bool roomy = r.width >= 12 * size;
    struct Box {
        double x0, y0, x1, y1;
    };
    // The viewport's own labels (its method and t) are in place already: a
    // ring's label goes below them, not over them.
    std::vector<Box> placed;
    for (const TextRun& t : labels) {
        if (!(t.clip == r)) continue;
        const double em = double(t.size);
        placed.push_back(
            {double(t.x) - r.x, double(t.y) - r.y,
             double(t.x) - r.x + double(longest_line(t.text)) * kLabelAdvancePerEm * em,
             double(t.y) - r.y + double(line_count(t.text)) * kLineHeightPerEm * em});
    }
    for (std::size_t i = 0; i < 3; ++i) {
        const GimbalRing& ring = rings.rings[i];
        const Color ink = ink_on(colours[i], style.background);
        std::vector<LineVertex> lines;
        for (std::size_t k = 0; k + 1 < ring.points.size(); ++k)
            for (const Vec3& p : {ring.points[k], ring.points[k + 1]})
                lines.push_back(
                    {{float(p.x), float(p.y), float(p.z)}, {ink.r, ink.g, ink.b, ink.a}});
        vp.draws.push_back(GeometryDraw{Topology::Lines, std::move(lines), wide, over_everything});

        // The label at the ring's highest point on screen.
        std::optional<Vec3> top;
        for (const Vec3& p : ring.points) {
            const PipelinePoint q = run_pipeline(world, {r.width, r.height}, p);
            if (q.screen && (!top || q.screen->y < top->y)) top = q.screen;
        }
        if (!top) continue;
        const char axis = ring.local_axis == Axis::X ? 'x' : ring.local_axis == Axis::Y ? 'y' : 'z';
        const std::string text =
            roomy ? std::string(1, ring.angle_name) + " (" + order.name() + " " + axis + ")"
                  : std::string(1, ring.angle_name);
        const double width = double(text.size()) * advance;
        const double x = std::clamp(top->x + 4, 2.0, std::max(2.0, r.width - width - 2));
        double y = std::max(top->y - line_height - 2, 2 + double(i) * line_height);
        for (bool moved = true; moved;) {
            moved = false;
            for (const Box& b : placed)
                if (x < b.x1 && x + width > b.x0 && y < b.y1 && y + line_height > b.y0)
                    y = b.y1, moved = true;
        }
        placed.push_back({x, y, x + width, y + line_height});
        labels.push_back({text, float(r.x + x), float(r.y + y), style.label_size, ink, style.halo,
                          r, style.halo_width});
    }
    if (rings.near_lock) add_banner(vp, frame_uniforms, style, roomy, labels);
}

}  // namespace attitude::scene
