#include "render/painter.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include "render/drawn_area.hpp"

namespace attitude::render {

namespace {

Wrap wrap_of(bool repeat, bool mirror) {
    if (mirror) return Wrap::MirroredRepeat;
    return repeat ? Wrap::Repeat : Wrap::ClampToEdge;
}

}  // namespace

MeshUpload mesh_upload(const model::Model& model, const std::vector<TextureId>& textures) {
    MeshUpload up;
    for (const auto& p : model.primitives) {
        MeshPart part;
        part.first_index = static_cast<std::uint32_t>(up.indices.size());
        part.index_count = static_cast<std::uint32_t>(p.indices.size());
        const auto base = static_cast<std::uint32_t>(up.vertices.size());
        if (p.material >= 0) {
            const auto& m = model.materials[static_cast<std::size_t>(p.material)];
            part.base_color = {m.base_color[0], m.base_color[1], m.base_color[2], m.base_color[3]};
            part.texture = m.base_color_texture >= 0 && !p.texcoords.empty()
                               ? textures.at(static_cast<std::size_t>(m.base_color_texture))
                               : -1;
            part.double_sided = m.double_sided;
            part.blend = m.blend;
        } else {
            part.base_color = {0.8f, 0.8f, 0.8f, 1.0f};
        }
        part.vertex_colors = !p.colors.empty();
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            MeshVertex mv{};
            mv.position[0] = p.positions[v].x, mv.position[1] = p.positions[v].y,
            mv.position[2] = p.positions[v].z;
            mv.normal[0] = p.normals[v].x, mv.normal[1] = p.normals[v].y,
            mv.normal[2] = p.normals[v].z;
            for (int k = 0; k < 4; ++k)
                mv.color[k] = p.colors.empty() ? 1.0f : p.colors[v][static_cast<std::size_t>(k)];
            if (!p.texcoords.empty())
                mv.texcoord[0] = p.texcoords[v][0], mv.texcoord[1] = p.texcoords[v][1];
            up.vertices.push_back(mv);
        }
        for (std::uint32_t i : p.indices)
            up.indices.push_back(base + i);
        up.parts.push_back(part);
    }
    // Blended parts last, so that the opaque ones behind them are drawn
    // first (part_state, render/frame_checks.hpp).
    std::stable_partition(up.parts.begin(), up.parts.end(),
                          [](const MeshPart& p) { return !p.blend; });
    return up;
}

Painter::~Painter() {
    release_all();
}

Painter::Painter(Painter&& other) noexcept
    : device_(other.device_),
      cache_(std::move(other.cache_)),
      lines_(std::move(other.lines_)),
      triangles_(std::move(other.triangles_)),
      fonts_(std::move(other.fonts_)) {
    other.fonts_.clear();
    other.cache_.clear();
    other.lines_.clear();
    other.triangles_.clear();
}

Painter& Painter::operator=(Painter&& other) noexcept {
    if (this != &other) {
        release_all();
        device_ = other.device_;
        cache_ = std::move(other.cache_);
        lines_ = std::move(other.lines_);
        triangles_ = std::move(other.triangles_);
        fonts_ = std::move(other.fonts_);
        other.fonts_.clear();
        other.cache_.clear();
        other.lines_.clear();
        other.triangles_.clear();
    }
    return *this;
}

void Painter::release(CachedModel& cached) {
    device_->destroy_mesh(cached.mesh);
    for (TextureId t : cached.textures)
        device_->destroy_texture(t);
    cached.mesh = -1;
    cached.textures.clear();
}

void Painter::release_all() {
    for (CachedModel& c : cache_)
        release(c);
    cache_.clear();
    for (GeometryId g : lines_)
        device_->destroy_geometry(g);
    for (GeometryId g : triangles_)
        device_->destroy_geometry(g);
    lines_.clear();
    triangles_.clear();
    for (const CachedFont& f : fonts_)
        device_->destroy_texture(f.texture);
    fonts_.clear();
}

Result<const Painter::CachedFont*> Painter::font_for(int size, int halo) {
    for (std::size_t i = 0; i < fonts_.size(); ++i)
        if (fonts_[i].size == size && fonts_[i].halo == halo) {
            std::rotate(fonts_.begin() + static_cast<std::ptrdiff_t>(i),
                        fonts_.begin() + static_cast<std::ptrdiff_t>(i) + 1, fonts_.end());
            return &fonts_.back();
        }
    auto font = LabelFont::create(size, halo);
    if (!font) return font.error();
    auto texture = device_->create_texture({font->atlas_width(), font->atlas_height(),
                                            font->atlas_rgba().data(), Wrap::ClampToEdge,
                                            Wrap::ClampToEdge, true});
    if (!texture) return texture.error();
    constexpr std::size_t kKept = 4;
    if (fonts_.size() == kKept) {
        device_->destroy_texture(fonts_.front().texture);
        fonts_.erase(fonts_.begin());
    }
    fonts_.push_back({size, halo, std::move(font).value(), *texture});
    return &fonts_.back();
}

std::size_t Painter::release_unused() {
    std::size_t released = 0;
    for (CachedModel& c : cache_)
        if (c.model.expired()) {
            release(c);
            ++released;
        }
    std::erase_if(cache_, [](const CachedModel& c) { return c.mesh < 0; });
    return released;
}

Result<const Painter::CachedModel*> Painter::mesh_for(const scene::ModelRef& ref) {
    for (const CachedModel& c : cache_)
        if (c.id == ref.id) return &c;
    if (!ref.model) return error("internal error: a plan draws a mesh without a model");
    CachedModel cached;
    cached.id = ref.id;
    cached.model = ref.model;
    for (const auto& t : ref.model->textures) {
        auto id = device_->create_texture({t.width, t.height, t.rgba.data(),
                                           wrap_of(t.repeat_s, t.mirror_s),
                                           wrap_of(t.repeat_t, t.mirror_t), t.nearest});
        if (!id) {
            release(cached);
            return id.error();
        }
        cached.textures.push_back(*id);
    }
    const MeshUpload upload = mesh_upload(*ref.model, cached.textures);
    auto mesh = device_->create_mesh(upload);
    if (!mesh) {
        release(cached);
        return mesh.error();
    }
    cached.mesh = *mesh;
    static_assert(sizeof(MeshVertex) % sizeof(float) == 0 && offsetof(MeshVertex, position) == 0);
    cached.box_corners = upload.vertices.empty()
                             ? std::vector<std::array<float, 3>>{}
                             : box_corners(upload.vertices.front().position, upload.vertices.size(),
                                           sizeof(MeshVertex) / sizeof(float));
    cache_.push_back(std::move(cached));
    return &cache_.back();
}

GeometryId Painter::geometry(Topology topology, std::size_t index) {
    std::vector<GeometryId>& pool = topology == Topology::Lines ? lines_ : triangles_;
    while (pool.size() <= index)
        pool.push_back(device_->create_geometry(topology));
    return pool[index];
}

Result<bool> Painter::draw(const scene::Plan& plan, const UiDrawList* ui) {
    release_unused();
    // The mesh before the frame: an upload that fails leaves no frame begun.
    const CachedModel* mesh = nullptr;
    const bool draws_mesh =
        std::any_of(plan.viewports.begin(), plan.viewports.end(), [](const scene::ViewportPlan& v) {
            return std::any_of(v.draws.begin(), v.draws.end(), [](const scene::Draw& d) {
                return std::holds_alternative<scene::MeshDraw>(d);
            });
        });
    if (draws_mesh) {
        auto m = mesh_for(plan.model);
        if (!m) return m.error();
        mesh = *m;
    }

    // The labels in the frame's face, their atlases made before the frame
    // begins (a failure then leaves no frame begun, like the mesh's).
    UiDrawList labels;
    for (const scene::TextRun& run : plan.labels) {
        if (run.text.empty()) continue;
        auto font = font_for(std::clamp(static_cast<int>(std::lround(run.size)), 4, 400),
                             std::clamp(run.halo_width, 1, 64));
        if (!font) return font.error();
        add_label(labels, (*font)->font, (*font)->texture, run, plan.width, plan.height);
    }

    auto begun = device_->begin_frame(plan.width, plan.height, plan.samples, plan.clear);
    if (!begun) return begun.error();

    // Each viewport's draws and the frame's lines, and the box each reached
    // (render/drawn_area.hpp), for the device's resolve.
    std::vector<Rect> drawn;
    const auto add_drawn = [&](const PixelBox& box) {
        if (!box.empty()) drawn.push_back({box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0});
    };
    std::size_t used_lines = 0, used_triangles = 0;
    const auto draw_geometry = [&](Topology topology, const std::vector<LineVertex>& vertices,
                                   const DrawUniforms& u, const DrawState& state,
                                   const Rect& viewport) {
        const GeometryId g =
            geometry(topology, topology == Topology::Lines ? used_lines++ : used_triangles++);
        device_->update_geometry(g, vertices);
        device_->draw_geometry(g, u, state);
        return drawn_box(u, vertices, topology, viewport, plan.width, plan.height);
    };
    for (const scene::ViewportPlan& vp : plan.viewports) {
        device_->set_viewport(vp.rect);
        PixelBox reached;
        for (const scene::Draw& d : vp.draws) {
            if (const auto* m = std::get_if<scene::MeshDraw>(&d)) {
                device_->draw_mesh(mesh->mesh, m->uniforms, m->state, m->opacity);
                reached = hull(reached, drawn_box(m->uniforms, mesh->box_corners, vp.rect,
                                                  plan.width, plan.height, kTrianglePad));
            } else if (const auto* g = std::get_if<scene::GeometryDraw>(&d)) {
                reached = hull(reached, draw_geometry(g->topology, g->vertices, g->uniforms,
                                                      g->state, vp.rect));
            }
        }
        add_drawn(reached);
    }
    if (!plan.frame_lines.empty()) {
        const Rect frame{0, 0, plan.width, plan.height};
        device_->set_viewport(frame);
        add_drawn(draw_geometry(Topology::Lines, plan.frame_lines, plan.frame_uniforms,
                                DrawState{.depth_test = false,
                                          .depth_write = false,
                                          .cull_back_faces = false,
                                          .blend = false},
                                frame));
    }
    if (drawn_area_enabled_) device_->set_drawn_area(drawn);
    // The labels after every line.
    if (!labels.commands.empty()) device_->draw_ui(labels);
    if (ui) device_->draw_ui(*ui);
    return device_->end_frame();
}

Result<Image> Painter::draw_image(const scene::Plan& plan, const UiDrawList* ui) {
    if (auto drawn = draw(plan, ui); !drawn) return drawn.error();
    return device_->read_pixels();
}

}  // namespace attitude::render
