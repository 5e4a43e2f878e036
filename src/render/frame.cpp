#include "render/frame.hpp"

#include <cmath>
#include <cstdio>

#include <stb/stb_easy_font.h>

namespace attitude::render {

namespace {


void add_line(std::vector<LineVertex>& out, Vec3 a, Vec3 b, Color c) {
    out.push_back({{float(a.x), float(a.y), float(a.z)}, {c.r, c.g, c.b, c.a}});
    out.push_back({{float(b.x), float(b.y), float(b.z)}, {c.r, c.g, c.b, c.a}});
}

std::string label_text(Method m, double t, const Interpolated& r, const Interpolated& slerp, const FrameSpec& spec) {
    char line[160];
    const double from_slerp = Degrees(rotation_angle_between(r.quat, slerp.quat)).value;
    if (m == Method::MatrixLerp)
        std::snprintf(line, sizeof line, "%s  t=%.2f\ndet %.3f err %.3f", std::string(method_id(m)).c_str(), t,
                      r.matrix.determinant(), orthonormality_error(r.matrix));
    else if (m == Method::Slerp)
        std::snprintf(line, sizeof line, "%s  t=%.2f\n%.1f of %.1f deg", std::string(method_id(m)).c_str(), t,
                      Degrees(rotation_angle_between(spec.from.quat(), r.quat)).value,
                      Degrees(rotation_angle_between(spec.from.quat(), spec.to.quat())).value);
    else
        std::snprintf(line, sizeof line, "%s  t=%.2f\n%.1f deg from slerp", std::string(method_id(m)).c_str(), t,
                      from_slerp < 0.05 ? 0.0 : from_slerp);
    return line;
}

}  // namespace

// stb_easy_font's quads, in pixels with y down, as triangles in NDC of the
// whole frame (the overlay shader then runs with identity stages).
void add_text(std::vector<LineVertex>& out, const std::string& text, float x, float y, float scale, Color c,
              int frame_w, int frame_h) {
    static char buffer[200000];
    std::string copy = text;
    const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer, sizeof buffer);
    const auto* v = reinterpret_cast<const float*>(buffer);  // x, y, z, colour (4 bytes) per vertex
    const auto ndc = [&](float px, float py) {
        return LineVertex{{(x + px * scale) / float(frame_w) * 2.0f - 1.0f, 1.0f - (y + py * scale) / float(frame_h) * 2.0f, 0.0f},
                          {c.r, c.g, c.b, c.a}};
    };
    for (int q = 0; q < quads; ++q) {
        const float* p = v + q * 16;
        const LineVertex a = ndc(p[0], p[1]), b = ndc(p[4], p[5]), cc = ndc(p[8], p[9]), d = ndc(p[12], p[13]);
        out.insert(out.end(), {a, cc, b, a, d, cc});
    }
}


Color srgb_to_linear(Color c) {
    const auto f = [](float v) {
        return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
    };
    return {f(c.r), f(c.g), f(c.b), c.a};
}

std::vector<ViewportPlan> plan_viewports(const FrameSpec& spec) {
    std::vector<ViewportPlan> plans;
    const int w = spec.width, h = spec.height;
    const auto cell = [&](int col, int cols, int row, int rows) {
        const int x0 = col * w / cols, x1 = (col + 1) * w / cols;
        const int y0 = row * h / rows, y1 = (row + 1) * h / rows;
        return Rect{x0, y0, x1 - x0, y1 - y0};
    };
    const int nm = static_cast<int>(spec.methods.size()), nt = static_cast<int>(spec.ts.size());
    switch (spec.layout) {
        case Layout::Single:
            plans.push_back({{0, 0, w, h}, spec.methods.front(), spec.ts.front()});
            break;
        case Layout::Row:
            for (int m = 0; m < nm; ++m) plans.push_back({cell(m, nm, 0, 1), spec.methods[static_cast<std::size_t>(m)], spec.ts.front()});
            break;
        case Layout::Grid:  // methods down, t across: a filmstrip per method
            for (int m = 0; m < nm; ++m)
                for (int t = 0; t < nt; ++t)
                    plans.push_back({cell(t, nt, m, nm), spec.methods[static_cast<std::size_t>(m)], spec.ts[static_cast<std::size_t>(t)]});
            break;
    }
    return plans;
}

StageMatrices stage_matrices(const FrameSpec& spec, const Rect& viewport, const Mat3& object_rotation) {
    StageMatrices s;
    s.object_to_world = Mat4::affine(object_rotation);
    const auto basis = view_basis(spec.observer);
    // The scenario validated EYE != COI; a degenerate up has a fallback.
    s.world_to_eye = basis ? world_to_eye(*basis, spec.observer.eye) : Mat4::identity();
    FovAxis axis = spec.fov_axis;
    if (spec.fov_on_smaller_side) axis = viewport.width < viewport.height ? FovAxis::Horizontal : FovAxis::Vertical;
    s.eye_to_clip = eye_to_clip({spec.angle_of_view, axis,
                                 static_cast<double>(viewport.width) / std::max(1, viewport.height), spec.near, spec.far});
    return s;
}

DrawUniforms draw_uniforms(const StageMatrices& st, const FrameSpec& spec) {
    DrawUniforms u;
    u.object_to_world = st.object_to_world.to_column_major_float();
    u.world_to_eye = st.world_to_eye.to_column_major_float();
    u.eye_to_clip = st.eye_to_clip.to_column_major_float();
    u.normal_to_world = Mat4::affine(cofactor(st.object_to_world.upper3x3())).to_column_major_float();
    const Vec3 l = unit_vector(spec.light_direction).value_or(Vec3{0, 1, 0});
    u.light_to_world = {float(l.x), float(l.y), float(l.z), float(spec.ambient)};
    u.eye_position = {float(spec.observer.eye.x), float(spec.observer.eye.y), float(spec.observer.eye.z), 1};
    return u;
}

Result<FrameRenderer> FrameRenderer::create(Device& device, const model::Model& model) {
    MeshUpload up;
    std::vector<TextureId> textures;
    for (const auto& t : model.textures) {
        auto id = device.create_texture(t.width, t.height, t.rgba.data(), t.repeat_s, t.nearest);
        if (!id) return id.error();
        textures.push_back(*id);
    }
    for (const auto& p : model.primitives) {
        MeshPart part;
        part.first_index = static_cast<std::uint32_t>(up.indices.size());
        part.index_count = static_cast<std::uint32_t>(p.indices.size());
        const auto base = static_cast<std::uint32_t>(up.vertices.size());
        if (p.material >= 0) {
            const auto& m = model.materials[static_cast<std::size_t>(p.material)];
            part.base_color = {m.base_color[0], m.base_color[1], m.base_color[2], m.base_color[3]};
            part.texture = m.base_color_texture >= 0 && !p.texcoords.empty() ? textures[static_cast<std::size_t>(m.base_color_texture)] : -1;
            part.double_sided = m.double_sided;
        } else {
            part.base_color = {0.8f, 0.8f, 0.8f, 1.0f};
        }
        part.vertex_colors = !p.colors.empty();
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            MeshVertex mv{};
            mv.position[0] = p.positions[v].x, mv.position[1] = p.positions[v].y, mv.position[2] = p.positions[v].z;
            mv.normal[0] = p.normals[v].x, mv.normal[1] = p.normals[v].y, mv.normal[2] = p.normals[v].z;
            for (int k = 0; k < 4; ++k) mv.color[k] = p.colors.empty() ? 1.0f : p.colors[v][static_cast<std::size_t>(k)];
            if (!p.texcoords.empty()) mv.texcoord[0] = p.texcoords[v][0], mv.texcoord[1] = p.texcoords[v][1];
            up.vertices.push_back(mv);
        }
        for (std::uint32_t i : p.indices) up.indices.push_back(base + i);
        up.parts.push_back(part);
    }
    auto mesh = device.create_mesh(up);
    if (!mesh) return mesh.error();
    FrameRenderer r(device, *mesh);
    r.lines_ = device.create_geometry(Topology::Lines);
    r.text_ = device.create_geometry(Topology::Triangles);
    return r;
}

Result<Image> FrameRenderer::render(const FrameSpec& spec, const UiDrawList* ui, bool capture) {
    Color clear = srgb_to_linear(spec.background);
    if (spec.transparent) clear = {0, 0, 0, 0};
    auto begun = device_->begin_frame(spec.width, spec.height, spec.samples, clear);
    if (!begun) return begun.error();
    if (capture) device_->request_capture();

    std::vector<LineVertex> text;
    const float scale = std::max(1.0f, float(std::min(spec.width, spec.height)) / 300.0f);
    for (const ViewportPlan& plan : plan_viewports(spec)) {
        device_->set_viewport(plan.rect);
        const Interpolated r = interpolate(plan.method, spec.from, spec.to, plan.t, spec.options);
        const Interpolated slerp = interpolate(Method::Slerp, spec.from, spec.to, plan.t, spec.options);
        const StageMatrices st = stage_matrices(spec, plan.rect, r.matrix);
        const DrawState opaque;
        device_->draw_mesh(mesh_, draw_uniforms(st, spec), opaque);

        // World-space overlays: identity object-to-world, the view's stages.
        StageMatrices world = st;
        world.object_to_world = Mat4::identity();
        std::vector<LineVertex> lines;
        const Overlays& o = spec.overlays;
        if (o.world_axes) {
            add_line(lines, {0, 0, 0}, {1.6, 0, 0}, {0.9f, 0.2f, 0.2f, 1});
            add_line(lines, {0, 0, 0}, {0, 1.6, 0}, {0.2f, 0.8f, 0.2f, 1});
            add_line(lines, {0, 0, 0}, {0, 0, 1.6}, {0.25f, 0.45f, 1.0f, 1});
        }
        if (o.ground_grid)
            for (int k = -4; k <= 4; ++k) {
                const double g = k * 0.5;
                add_line(lines, {g, -1.2, -2}, {g, -1.2, 2}, {0.4f, 0.4f, 0.45f, 1});
                add_line(lines, {-2, -1.2, g}, {2, -1.2, g}, {0.4f, 0.4f, 0.45f, 1});
            }
        if (o.local_axes) {
            const Mat3& m = r.matrix;
            add_line(lines, {0, 0, 0}, 1.25 * m.column(0), {1.0f, 0.55f, 0.55f, 1});
            add_line(lines, {0, 0, 0}, 1.25 * m.column(1), {0.55f, 1.0f, 0.55f, 1});
            add_line(lines, {0, 0, 0}, 1.25 * m.column(2), {0.6f, 0.75f, 1.0f, 1});
        }
        if (o.nose_path) {
            // The nose tip's path over t in [0, 1], pushed out onto a sphere of
            // radius 1.3 so that it stays visible around the model.
            Vec3 previous{};
            for (int i = 0; i <= 64; ++i) {
                const Interpolated s = interpolate(plan.method, spec.from, spec.to, i / 64.0, spec.options);
                const Vec3 nose = s.matrix * Vec3{0, 0, 1};
                const Vec3 p = 1.3 * unit_vector(nose).value_or(Vec3{0, 0, 1});
                if (i > 0) add_line(lines, previous, p, {1.0f, 0.8f, 0.2f, 1});
                previous = p;
            }
        }
        if (o.rotation_axis && plan.method == Method::AxisAngleLerp) {
            const AxisAngle aa = axis_angle_lerp(spec.from.axis_angle(), spec.to.axis_angle(), plan.t);
            const Vec3 a = unit_vector(aa.axis).value_or(Vec3{1, 0, 0});
            add_line(lines, -1.5 * a, 1.5 * a, {0.95f, 0.3f, 0.95f, 1});
        }
        device_->update_geometry(lines_, lines);
        device_->draw_geometry(lines_, draw_uniforms(world, spec), DrawState{true, true, false, false});

        if (o.key_ghosts) {
            const DrawState ghost{true, false, true, true};
            for (const Orientation* k : {&spec.from, &spec.to}) {
                const StageMatrices gs = stage_matrices(spec, plan.rect, k->matrix());
                device_->draw_mesh(mesh_, draw_uniforms(gs, spec), ghost, 0.22f);
            }
        }
        if (o.labels) {
            // Small enough that the longest line fits its viewport.
            const std::string label = label_text(plan.method, plan.t, r, slerp, spec);
            std::size_t longest = 0, run = 0;
            for (char ch : label) run = ch == '\n' ? (longest = std::max(longest, run), 0) : run + 1;
            longest = std::max(longest, run);
            const float fit = float(plan.rect.width - 8) / (6.0f * float(std::max<std::size_t>(longest, 1)));
            const float s = std::max(1.0f, std::min(scale, fit));
            add_text(text, label, float(plan.rect.x) + 4 * s, float(plan.rect.y) + 4 * s, s, {0.92f, 0.92f, 0.92f, 1},
                     spec.width, spec.height);
        }
    }
    if (!text.empty()) {
        device_->set_viewport({0, 0, spec.width, spec.height});
        StageMatrices identity;
        device_->update_geometry(text_, text);
        device_->draw_geometry(text_, draw_uniforms(identity, spec), DrawState{false, false, false, true});
    }
    if (ui) device_->draw_ui(*ui);
    return device_->end_frame();
}

}  // namespace attitude::render
