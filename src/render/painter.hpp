// Draws a frame plan (scene/plan.hpp) on a device, deciding nothing: the
// viewports in order with their draws, then the frame-wide lines and the
// labels, then the caller's user interface. Keeps each model's mesh and
// textures on the device while a ModelRef to the model lives, and frees them
// at the next draw after the last one is gone (the viewer replacing its
// model), and the overlay buffers it reuses from frame to frame.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/device.hpp"
#include "render/label_font.hpp"
#include "scene/plan.hpp"

namespace attitude::render {

// The model's primitives as one mesh upload (textures given as device ids,
// one per model texture, in order).
MeshUpload mesh_upload(const model::Model& model, const std::vector<TextureId>& textures);

class Painter {
  public:
    // The device must outlive the painter.
    explicit Painter(Device& device) : device_(&device) {}
    ~Painter();
    Painter(const Painter&) = delete;
    Painter& operator=(const Painter&) = delete;
    Painter(Painter&& other) noexcept;
    Painter& operator=(Painter&& other) noexcept;

    // Draws the plan as one frame, begin_frame to end_frame; `ui`, when
    // given, over it (Device::draw_ui). The pixels are then the device's
    // read_pixels.
    Result<bool> draw(const scene::Plan& plan, const UiDrawList* ui = nullptr);
    // draw, then read_pixels: what shot and golden write.
    Result<Image> draw_image(const scene::Plan& plan, const UiDrawList* ui = nullptr);

    // Off: the device resolves the whole frame, not only where the frame's
    // draws reached (Device::set_drawn_area). For the tests that prove the
    // drawn area changes no pixel; on by default.
    void set_drawn_area_enabled(bool enabled) { drawn_area_enabled_ = enabled; }

    // Models whose meshes are on the device now.
    std::size_t cached_models() const { return cache_.size(); }
    // Drops the meshes of models no ModelRef holds any more (draw does this
    // first); returns how many went.
    std::size_t release_unused();

  private:
    struct CachedModel {
        std::uint64_t id = 0;
        std::weak_ptr<const model::Model> model;
        MeshId mesh = -1;
        std::vector<TextureId> textures;
        // The corners of the box around the uploaded positions, which bound
        // where a draw of the mesh lands (render/drawn_area.hpp).
        std::vector<std::array<float, 3>> box_corners;
    };
    Result<const CachedModel*> mesh_for(const scene::ModelRef& model);
    GeometryId geometry(Topology topology, std::size_t index);
    void release(CachedModel& cached);
    void release_all();

    // The labels' atlas for a pixel size, made at the first frame that asks
    // for it (a few sizes are kept: the viewer changes size with the window).
    struct CachedFont {
        int size = 0, halo = 0;
        LabelFont font;
        TextureId texture = -1;
    };
    Result<const CachedFont*> font_for(int size, int halo);

    Device* device_;
    std::vector<CachedModel> cache_;
    // Overlay buffers, reused in order each frame: lines and triangles.
    std::vector<GeometryId> lines_, triangles_;
    std::vector<CachedFont> fonts_;  // most recently used last
    bool drawn_area_enabled_ = true;
};

}  // namespace attitude::render
