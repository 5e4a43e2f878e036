#include "scene/roundoff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace attitude::scene {

namespace {

// The camera stands above the orbit's plane (+z), tilted toward -y so that
// the plane reads as a plane, with world y up the screen.
const Vec3 kViewDirection{0, -0.55, 1};
constexpr double kFovDeg = 30;
// Half the extent the orbit's view shows, in orbit radii: the orbit, the
// moon, and room for a moon magnified off the orbit.
constexpr double kViewHalfExtentRadii = 1.3;
constexpr float kGhostOpacity = 0.22f;
// Transform-points steps every point every frame: beyond this many point
// steps a run takes minutes.
constexpr double kMaxPointSteps = 2e9;

void add_line(std::vector<LineVertex>& out, Vec3 a, Vec3 b, Color c) {
    out.push_back({{float(a.x), float(a.y), float(a.z)}, {c.r, c.g, c.b, c.a}});
    out.push_back({{float(b.x), float(b.y), float(b.z)}, {c.r, c.g, c.b, c.a}});
}

// 100000 -> "1e5", 250000 -> "2.5e5"; others as they are.
std::string frames_text(long frames) {
    if (frames >= 10000) {
        int exponent = 0;
        long mantissa = frames;
        while (mantissa % 10 == 0) {
            mantissa /= 10;
            ++exponent;
        }
        if (mantissa < 10) return std::to_string(mantissa) + "e" + std::to_string(exponent);
        if (mantissa < 100 && exponent > 0)
            return std::to_string(mantissa / 10) + "." + std::to_string(mantissa % 10) + "e" +
                   std::to_string(exponent + 1);
    }
    return std::to_string(frames);
}

Vec3 ring_object_point(const OrbitSetup& s, int k) {
    const double a = 2.0 * std::numbers::pi * k / s.moon_points;
    return {s.moon_radius * std::cos(a), 0, s.moon_radius * std::sin(a)};
}

// Flat-shaded triangles with the lighting of shaders/aircraft.frag baked into
// their colours (two-sided: the normal is turned toward the eye), so that a
// moon whose vertices the run moved one by one needs no mesh of its own.
void add_lit_triangles(std::vector<LineVertex>& out, const MoonModel& moon,
                       const std::vector<Vec3>& positions, Vec3 eye, Vec3 light, double ambient,
                       float opacity) {
    for (const MoonModel::Triangle& t : moon.triangles) {
        const Vec3 a = positions[t.a], b = positions[t.b], c = positions[t.c];
        Vec3 n = cross(b - a, c - a);
        double diffuse = 0;
        if (const auto unit = unit_vector(n)) {
            n = *unit;
            if (dot(n, eye - a) < 0) n = -1.0 * n;
            diffuse = std::max(dot(n, light), 0.0);
        }
        const float shade = static_cast<float>(ambient + (1.0 - ambient) * diffuse);
        const float rgba[4] = {t.color.r * shade, t.color.g * shade, t.color.b * shade,
                               t.color.a * opacity};
        for (const Vec3& p : {a, b, c})
            out.push_back(
                {{float(p.x), float(p.y), float(p.z)}, {rgba[0], rgba[1], rgba[2], rgba[3]}});
    }
}

}  // namespace

std::string_view approach_words(OrbitApproach a) {
    switch (a) {
        case OrbitApproach::TransformPoints:
            return "transform points";
        case OrbitApproach::UpdateMatrix:
            return "update matrix";
        case OrbitApproach::RebuildFromAngle:
            return "rebuild from angle";
    }
    return "";
}

OrbitSetup roundoff_setup(const Scenario::Roundoff& r, long frames) {
    OrbitSetup s;
    s.frames_per_orbit = r.frames_per_orbit;
    s.frames = frames;
    s.sample_every = static_cast<int>(std::min<long>(std::max<long>(frames, 1), 1 << 30));
    s.orthonormalize_each_frame = r.orthonormalize;
    return s;
}

MoonModel moon_model(const model::Model& model, double moon_radius) {
    // Columns: the images of x, y, z. Nose +z -> +y (along the orbit at the
    // start), top +y -> +z (out of the orbit's plane), so x -> y x z = -x.
    const Mat3 turn = Mat3::from_columns({-1, 0, 0}, {0, 0, 1}, {0, 1, 0});
    MoonModel moon;
    moon.points.push_back({0, 0, 0});
    for (const model::Primitive& p : model.primitives) {
        Color base{0.8f, 0.8f, 0.8f, 1.0f};
        if (p.material >= 0) {
            const auto& c = model.materials[static_cast<std::size_t>(p.material)].base_color;
            base = {c[0], c[1], c[2], c[3]};
        }
        const auto first = static_cast<std::uint32_t>(moon.points.size());
        for (const auto& v : p.positions)
            moon.points.push_back(moon_radius *
                                  (turn * Vec3{double(v.x), double(v.y), double(v.z)}));
        for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3) {
            Color c = base;
            if (!p.colors.empty()) {  // the first corner's vertex colour for the face
                const auto& vc = p.colors[p.indices[i]];
                c = {c.r * vc[0], c.g * vc[1], c.b * vc[2], c.a * vc[3]};
            }
            moon.triangles.push_back(
                {first + p.indices[i], first + p.indices[i + 1], first + p.indices[i + 2], c});
        }
    }
    return moon;
}

Result<RoundoffRun> run_roundoff(const Scenario& s, const MoonModel& moon) {
    if (!s.roundoff) return error("internal error: not a round-off scenario");
    const Scenario::Roundoff& r = *s.roundoff;
    RoundoffRun run;
    run.at_frames = roundoff_frames(s);
    run.approaches = r.approaches;
    const long last = *std::max_element(run.at_frames.begin(), run.at_frames.end());
    const OrbitSetup setup = roundoff_setup(r, last);
    const double steps =
        static_cast<double>(moon.points.size() + static_cast<std::size_t>(setup.moon_points)) *
        static_cast<double>(last);
    if (std::find(r.approaches.begin(), r.approaches.end(), OrbitApproach::TransformPoints) !=
            r.approaches.end() &&
        steps > kMaxPointSteps) {
        char message[200];
        std::snprintf(message, sizeof message,
                      "roundoff.frames: %ld frames of transform-points on a model of %zu vertices "
                      "is %.2g point "
                      "steps, over the limit of %.0e (fewer frames or a smaller model)",
                      last, moon.points.size() - 1, steps, kMaxPointSteps);
        return error(message);
    }
    for (OrbitApproach a : r.approaches)
        run.states.push_back(r.precision == RoundoffPrecision::Float
                                 ? run_orbit_states<float>(a, setup, moon.points, run.at_frames)
                                 : run_orbit_states<double>(a, setup, moon.points, run.at_frames));
    return run;
}

std::string roundoff_label(OrbitApproach approach, const Scenario::Roundoff& r,
                           const OrbitState& state) {
    const OrbitSample& m = state.sample;
    const bool fixed = r.orthonormalize && approach == OrbitApproach::UpdateMatrix;
    char matrix[40];
    if (state.has_matrix)
        std::snprintf(matrix, sizeof matrix, "%.1e", m.orthonormality);
    else
        std::snprintf(matrix, sizeof matrix, "none");
    char text[320];
    std::snprintf(text, sizeof text,
                  "%s, %s%s\n%s frames (%.1f orbits)\ndrift %.1e  |MtM-I| %s\noff-plane %.1e",
                  std::string(approach_words(approach)).c_str(),
                  std::string(precision_id(r.precision)).c_str(), fixed ? ", orthonormalized" : "",
                  frames_text(state.frame).c_str(),
                  static_cast<double>(state.frame) / r.frames_per_orbit, m.drift, matrix,
                  m.coplanarity);
    return text;
}

std::string roundoff_report_line(OrbitApproach approach, const Scenario::Roundoff& r,
                                 const OrbitState& state) {
    char matrix[40] = "none";
    if (state.has_matrix) std::snprintf(matrix, sizeof matrix, "%.6e", state.sample.orthonormality);
    char line[320];
    std::snprintf(
        line, sizeof line,
        "round-off %s %s%s frame %ld: drift %.6e coplanarity %.6e orthonormality %s",
        std::string(approach_id(approach)).c_str(), std::string(precision_id(r.precision)).c_str(),
        r.orthonormalize && approach == OrbitApproach::UpdateMatrix ? " orthonormalized" : "",
        state.frame, state.sample.drift, state.sample.coplanarity, matrix);
    return line;
}

RoundoffDrawing roundoff_drawing(const OrbitSetup& setup, const MoonModel& moon,
                                 const OrbitState& state, double magnify) {
    const Vec3 centre = state.points.at(0);
    const Mat3 along = detail::rotation_z(std::atan2(centre.y, centre.x));
    const Vec3 offset{setup.orbit_radius, 0, 0};
    const auto drawn = [&](Vec3 object, Vec3 world) {
        const Vec3 rigid = along * (object + offset);
        return rigid + magnify * (world - rigid);
    };
    RoundoffDrawing d;
    for (std::size_t i = 0; i < moon.points.size(); ++i)
        d.moon.push_back(drawn(moon.points[i], state.points[i]));
    for (int k = 0; k < setup.moon_points; ++k)
        d.ring.push_back(
            drawn(ring_object_point(setup, k), state.ring[static_cast<std::size_t>(k)]));
    return d;
}

Plan plan_roundoff(const Scenario& s, const RoundoffRun& run, const MoonModel& moon,
                   std::size_t image, int width, int height) {
    const Scenario::Roundoff& ro = *s.roundoff;
    const OrbitSetup setup = roundoff_setup(ro, run.at_frames.at(image));

    // The scenario's image and lighting; its own cameras (aim, below).
    FrameSpec spec(s);
    spec.width = width;
    spec.height = height;
    spec.angle_of_view = Radians(Degrees(kFovDeg));
    spec.fov_on_smaller_side = true;
    // The camera stands `half_extent / tan(fov / 2)` from what it frames.
    const auto aim = [&](Vec3 focus, Vec3 direction, double half_extent) {
        FrameSpec f = spec;
        const double distance = half_extent / std::tan(to_radians(kFovDeg / 2));
        f.observer =
            Observer{focus + distance * unit_vector(direction).value_or(Vec3{0, 0, 1}), focus};
        f.near = 0.1 * distance;
        f.far = 10 * distance;
        return f;
    };

    Plan plan;
    plan.width = spec.width;
    plan.height = spec.height;
    plan.samples = spec.samples;
    plan.clear = spec.transparent ? Color{0, 0, 0, 0} : srgb_to_linear(spec.background);
    plan.frame_uniforms = draw_uniforms(StageMatrices{}, spec);

    const Vec3 light = unit_vector(spec.light_direction).value_or(Vec3{0, 1, 0});
    const float scale = std::max(1.0f, float(std::min(spec.width, spec.height)) / 300.0f);
    std::vector<LineVertex>& frames = plan.frame_lines;  // in the frame's NDC
    const int n = static_cast<int>(run.approaches.size());
    const Color earth{0.3f, 0.55f, 1.0f, 1}, orbit{0.42f, 0.42f, 0.48f, 1},
        ring{1.0f, 0.8f, 0.2f, 1};
    // The labels first: one size for all of them (label_style), which the
    // layout below leaves room for.
    std::vector<std::string> texts;
    std::vector<LabelRoom> rooms;
    std::string note;
    if (s.overlays.labels) {
        for (int col = 0; col < n; ++col) {
            const int across = (col + 1) * spec.width / n - col * spec.width / n;
            texts.push_back(roundoff_label(run.approaches[static_cast<std::size_t>(col)], ro,
                                           run.states[static_cast<std::size_t>(col)].at(image)));
            rooms.push_back({across, longest_line(texts.back())});
            rooms.push_back({across - 8, std::string("the moon, close up").size()});
        }
        if (ro.magnify != 1) {
            char line[120];
            std::snprintf(line, sizeof line,
                          "moon and ring: error across the orbit drawn x%g, along it as it is",
                          ro.magnify);
            note = line;
            rooms.push_back({spec.width, note.size()});
        }
    }
    const LabelStyle style =
        label_style(overlays_in_pixels(s), spec.background, spec.transparent, spec.height, rooms);
    // DejaVu Sans Mono's line: 2384 of 2048 units per em.
    const double line_height = double(style.size) * 2384.0 / 2048.0, pad = double(style.pad);
    for (int col = 0; col < n; ++col) {
        const int x0 = col * spec.width / n, x1 = (col + 1) * spec.width / n;
        const OrbitState& state = run.states[static_cast<std::size_t>(col)].at(image);
        const RoundoffDrawing drawing = roundoff_drawing(setup, moon, state, ro.magnify);

        // World-space geometry, the same in both views.
        std::vector<LineVertex> lines;
        const double e = 0.12 * setup.orbit_radius;  // the earth: an octahedron's edges
        const Vec3 tips[6] = {{e, 0, 0}, {-e, 0, 0}, {0, e, 0}, {0, -e, 0}, {0, 0, e}, {0, 0, -e}};
        for (int i = 0; i < 2; ++i)
            for (int j = 2; j < 6; ++j)
                add_line(lines, tips[i], tips[j], earth);
        for (int i = 2; i < 4; ++i)
            for (int j = 4; j < 6; ++j)
                add_line(lines, tips[i], tips[j], earth);
        constexpr int kSegments = 720;
        for (int i = 0; i < kSegments; ++i) {
            const double a0 = 2 * std::numbers::pi * i / kSegments,
                         a1 = 2 * std::numbers::pi * (i + 1) / kSegments;
            add_line(lines, setup.orbit_radius * Vec3{std::cos(a0), std::sin(a0), 0},
                     setup.orbit_radius * Vec3{std::cos(a1), std::sin(a1), 0}, orbit);
        }
        const double tick = 0.06 * setup.moon_radius;
        for (std::size_t k = 0; k < drawing.ring.size(); ++k) {
            const Vec3 p = drawing.ring[k], q = drawing.ring[(k + 1) % drawing.ring.size()];
            add_line(lines, p, q, ring);
            for (const Vec3 axis : {Vec3{tick, 0, 0}, Vec3{0, tick, 0}, Vec3{0, 0, tick}})
                add_line(lines, p - axis, p + axis, ring);
        }
        fit_lines_to_background(lines, spec.background);
        const auto draw_scene = [&](const Rect& rect, const FrameSpec& view) {
            ViewportPlan vp;
            vp.rect = rect;
            vp.stages = stage_matrices(view, rect, Mat3::identity());
            const DrawUniforms u = draw_uniforms(vp.stages, view);
            std::vector<LineVertex> lit, ghost;
            add_lit_triangles(lit, moon, drawing.moon, view.observer.eye, light, view.ambient,
                              1.0f);
            add_lit_triangles(ghost, moon, state.exact_points, view.observer.eye, light,
                              view.ambient, kGhostOpacity);
            vp.draws.push_back(GeometryDraw{Topology::Lines, lines, u,
                                            DrawState{.depth_test = true,
                                                      .depth_write = true,
                                                      .cull_back_faces = false,
                                                      .blend = false}});
            vp.draws.push_back(GeometryDraw{Topology::Triangles, std::move(lit), u,
                                            DrawState{.depth_test = true,
                                                      .depth_write = true,
                                                      .cull_back_faces = false,
                                                      .blend = false}});
            vp.draws.push_back(GeometryDraw{Topology::Triangles, std::move(ghost), u,
                                            DrawState{.depth_test = true,
                                                      .depth_write = false,
                                                      .cull_back_faces = false,
                                                      .blend = true}});
            plan.viewports.push_back(std::move(vp));
        };

        // The whole orbit, above its plane, between the label and the close view.
        const int split = spec.height * 11 / 20;
        const int top =
            s.overlays.labels ? static_cast<int>(std::lround(2 * pad + 4 * line_height)) : 0;
        draw_scene({x0, std::min(top, split / 2), x1 - x0, split - std::min(top, split / 2)},
                   aim({0, 0, 0}, kViewDirection, kViewHalfExtentRadii * setup.orbit_radius));

        // A close view of the moon below it: from above and behind its exact
        // place, so that its ring shows as an ellipse and its top faces the eye.
        const Vec3 exact_centre = state.exact_points.at(0), drawn_centre = drawing.moon.at(0);
        const Vec3 focus = 0.5 * (exact_centre + drawn_centre);
        const Vec3 radial =
            unit_vector(Vec3{exact_centre.x, exact_centre.y, 0}).value_or(Vec3{1, 0, 0});
        const Vec3 along{-radial.y, radial.x, 0};
        const double reach = 0.5 * length(drawn_centre - exact_centre) + 2.2 * setup.moon_radius;
        const int below = note.empty() ? static_cast<int>(16 * scale)
                                       : static_cast<int>(std::lround(2 * pad + line_height));
        const Rect inset{x0 + 4, split + 4, x1 - x0 - 8, spec.height - split - 8 - below};
        if (inset.width > 8 && inset.height > 8) {
            draw_scene(inset,
                       aim(focus, -0.9 * along + 1.0 * Vec3{0, 0, 1} + 0.35 * radial, reach));
            // Its frame, in NDC.
            const auto ndc = [&](double px, double py) {
                return Vec3{px / spec.width * 2 - 1, 1 - py / spec.height * 2, 0};
            };
            const double l = inset.x, r = inset.x + inset.width, t = inset.y,
                         bm = inset.y + inset.height;
            const Color edge{0.35f, 0.35f, 0.4f, 1};
            add_line(frames, ndc(l, t), ndc(r, t), edge);
            add_line(frames, ndc(r, t), ndc(r, bm), edge);
            add_line(frames, ndc(r, bm), ndc(l, bm), edge);
            add_line(frames, ndc(l, bm), ndc(l, t), edge);
        }

        if (s.overlays.labels) {
            const Rect column{x0, 0, x1 - x0, spec.height};
            plan.labels.push_back({std::move(texts[static_cast<std::size_t>(col)]),
                                   float(x0) + style.pad, style.pad, style.size, style.inks.main,
                                   style.halo, column, style.halo_width});
            plan.labels.push_back({"the moon, close up", float(inset.x) + style.pad,
                                   float(inset.y) + style.pad, style.size, style.inks.quiet,
                                   style.halo, inset, style.halo_width});
        }
    }
    fit_lines_to_background(plan.frame_lines, spec.background);
    if (!note.empty())
        plan.labels.push_back({note, style.pad, float(spec.height - pad - line_height), style.size,
                               style.inks.note, style.halo, Rect{}, style.halo_width});
    return plan;
}

}  // namespace attitude::scene
