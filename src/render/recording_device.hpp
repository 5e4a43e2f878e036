// A device that draws nothing and records every call: the frame plan and
// render::Painter are tested with it on the CPU, with no driver (tests/scene,
// ctest label cpu). It also counts what it holds, as the real devices do, so
// that the tests can prove what is replaced is freed.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "render/device.hpp"

namespace attitude::render {

struct RecordedCall {
    enum class Verb {
        CreateMesh,
        DestroyMesh,
        CreateTexture,
        DestroyTexture,
        CreateGeometry,
        UpdateGeometry,
        DestroyGeometry,
        BeginFrame,
        SetViewport,
        DrawMesh,
        DrawGeometry,
        DrawUi,
        SetDrawnArea,
        EndFrame,
        ReadPixels,
    };
    Verb verb = Verb::BeginFrame;
    int id = -1;                          // the mesh, texture or geometry
    Rect rect;                            // SetViewport; BeginFrame: 0, 0, width, height
    int samples = 0;                      // BeginFrame
    Color clear;                          // BeginFrame
    DrawUniforms uniforms{};              // DrawMesh, DrawGeometry
    DrawState state;                      // DrawMesh, DrawGeometry
    float opacity = 1;                    // DrawMesh
    Topology topology = Topology::Lines;  // CreateGeometry, DrawGeometry
    std::vector<LineVertex> vertices;     // UpdateGeometry; DrawGeometry: what was drawn
    TextureDesc texture;                  // CreateTexture (its pixels are not kept)
    UiDrawList ui;                        // DrawUi: the list as drawn
    std::vector<Rect> rects;              // SetDrawnArea
};

class RecordingDevice final : public Device {
  public:
    RecordingDevice();
    const DeviceInfo& info() const override { return info_; }

    Result<MeshId> create_mesh(const MeshUpload& mesh) override;
    void destroy_mesh(MeshId mesh) override;
    Result<TextureId> create_texture(const TextureDesc& texture) override;
    void destroy_texture(TextureId texture) override;
    GeometryId create_geometry(Topology topology) override;
    void update_geometry(GeometryId id, const std::vector<LineVertex>& vertices) override;
    void destroy_geometry(GeometryId id) override;
    LiveObjects live_objects() const override;

    Result<bool> begin_frame(int width, int height, int samples, Color clear) override;
    void set_viewport(Rect r) override;
    void draw_mesh(MeshId mesh, const DrawUniforms& u, const DrawState& s,
                   float opacity = 1.0f) override;
    void draw_geometry(GeometryId g, const DrawUniforms& u, const DrawState& s) override;
    void draw_ui(const UiDrawList& ui) override;
    void set_drawn_area(const std::vector<Rect>& rects) override;
    Result<bool> end_frame() override;
    // A width x height image of zeros, once a frame has ended (as the real
    // devices: an error during a frame or before any).
    Result<Image> read_pixels() override;
    Result<std::vector<std::array<float, 4>>> capture_clip_positions(
        MeshId mesh, const DrawUniforms& u) override;

    const std::vector<RecordedCall>& calls() const { return calls_; }
    // The calls of the last frame, begin_frame to end_frame.
    std::vector<RecordedCall> last_frame() const;
    void clear_calls() { calls_.clear(); }
    // The upload of each live mesh.
    const MeshUpload& mesh(MeshId id) const { return meshes_.at(id); }

  private:
    DeviceInfo info_;
    std::vector<RecordedCall> calls_;
    std::map<MeshId, MeshUpload> meshes_;
    std::set<TextureId> textures_;
    std::map<GeometryId, std::pair<Topology, std::vector<LineVertex>>> geometry_;
    int next_id_ = 1;
    int width_ = 0, height_ = 0;
    bool in_frame_ = false, frame_ended_ = false;
};

// "draw_mesh", "set_viewport", ...: for test messages.
std::string verb_name(RecordedCall::Verb verb);

}  // namespace attitude::render
