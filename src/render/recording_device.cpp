#include "render/recording_device.hpp"

namespace attitude::render {

namespace {

RecordedCall call(RecordedCall::Verb verb, int id = -1) {
    RecordedCall c;
    c.verb = verb;
    c.id = id;
    return c;
}

}  // namespace

RecordingDevice::RecordingDevice() {
    info_ = {"none", "recording device", "1", "recording"};
}

Result<MeshId> RecordingDevice::create_mesh(const MeshUpload& mesh) {
    const MeshId id = next_id_++;
    meshes_[id] = mesh;
    calls_.push_back(call(RecordedCall::Verb::CreateMesh, id));
    return id;
}

void RecordingDevice::destroy_mesh(MeshId id) {
    calls_.push_back(call(RecordedCall::Verb::DestroyMesh, id));
    meshes_.erase(id);
}

Result<TextureId> RecordingDevice::create_texture(const TextureDesc& texture) {
    if (texture.width <= 0 || texture.height <= 0 || !texture.srgb_rgba)
        return error("recording device: a texture needs pixels and a positive size");
    const TextureId id = next_id_++;
    textures_.insert(id);
    RecordedCall c = call(RecordedCall::Verb::CreateTexture, id);
    c.texture = texture;
    c.texture.srgb_rgba = nullptr;
    calls_.push_back(std::move(c));
    return id;
}

void RecordingDevice::destroy_texture(TextureId id) {
    calls_.push_back(call(RecordedCall::Verb::DestroyTexture, id));
    textures_.erase(id);
}

GeometryId RecordingDevice::create_geometry(Topology topology) {
    const GeometryId id = next_id_++;
    geometry_[id] = {topology, {}};
    RecordedCall c = call(RecordedCall::Verb::CreateGeometry, id);
    c.topology = topology;
    calls_.push_back(std::move(c));
    return id;
}

void RecordingDevice::update_geometry(GeometryId id, const std::vector<LineVertex>& vertices) {
    geometry_.at(id).second = vertices;
    RecordedCall c = call(RecordedCall::Verb::UpdateGeometry, id);
    c.vertices = vertices;
    calls_.push_back(std::move(c));
}

void RecordingDevice::destroy_geometry(GeometryId id) {
    calls_.push_back(call(RecordedCall::Verb::DestroyGeometry, id));
    geometry_.erase(id);
}

LiveObjects RecordingDevice::live_objects() const {
    return {meshes_.size(), textures_.size(), geometry_.size()};
}

Result<bool> RecordingDevice::begin_frame(int width, int height, int samples, Color clear) {
    frame_ended_ = false;
    if (width <= 0 || height <= 0)
        return error("recording device: a frame needs a positive size, not " +
                     std::to_string(width) + "x" + std::to_string(height));
    width_ = width;
    height_ = height;
    in_frame_ = true;
    RecordedCall c = call(RecordedCall::Verb::BeginFrame);
    c.rect = {0, 0, width, height};
    c.samples = samples;
    c.clear = clear;
    calls_.push_back(std::move(c));
    return true;
}

void RecordingDevice::set_viewport(Rect r) {
    RecordedCall c = call(RecordedCall::Verb::SetViewport);
    c.rect = r;
    calls_.push_back(std::move(c));
}

void RecordingDevice::draw_mesh(MeshId mesh, const DrawUniforms& u, const DrawState& s,
                                float opacity) {
    RecordedCall c = call(RecordedCall::Verb::DrawMesh, mesh);
    c.uniforms = u;
    c.state = s;
    c.opacity = opacity;
    calls_.push_back(std::move(c));
}

void RecordingDevice::draw_geometry(GeometryId g, const DrawUniforms& u, const DrawState& s) {
    const auto& [topology, vertices] = geometry_.at(g);
    RecordedCall c = call(RecordedCall::Verb::DrawGeometry, g);
    c.uniforms = u;
    c.state = s;
    c.topology = topology;
    c.vertices = vertices;
    calls_.push_back(std::move(c));
}

void RecordingDevice::draw_ui(const UiDrawList& ui) {
    RecordedCall c = call(RecordedCall::Verb::DrawUi);
    c.ui = ui;
    calls_.push_back(std::move(c));
}

void RecordingDevice::set_drawn_area(const std::vector<Rect>& rects) {
    RecordedCall c = call(RecordedCall::Verb::SetDrawnArea);
    c.rects = rects;
    calls_.push_back(std::move(c));
}

Result<bool> RecordingDevice::end_frame() {
    if (!in_frame_) return error("recording device: end_frame without begin_frame");
    in_frame_ = false;
    calls_.push_back(call(RecordedCall::Verb::EndFrame));
    frame_ended_ = true;
    return true;
}

Result<Image> RecordingDevice::read_pixels() {
    calls_.push_back(call(RecordedCall::Verb::ReadPixels));
    if (in_frame_) return error("recording device: read_pixels during a frame");
    if (!frame_ended_) return error("recording device: read_pixels before a frame has ended");
    Image image;
    image.width = width_;
    image.height = height_;
    image.rgba.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4, 0);
    return image;
}

Result<std::vector<std::array<float, 4>>> RecordingDevice::capture_clip_positions(
    MeshId, const DrawUniforms&) {
    return error("recording device: it runs no shaders");
}

std::vector<RecordedCall> RecordingDevice::last_frame() const {
    std::size_t begin = calls_.size();
    for (std::size_t i = calls_.size(); i-- > 0;)
        if (calls_[i].verb == RecordedCall::Verb::BeginFrame) {
            begin = i;
            break;
        }
    return {calls_.begin() + static_cast<std::ptrdiff_t>(begin), calls_.end()};
}

std::string verb_name(RecordedCall::Verb verb) {
    using V = RecordedCall::Verb;
    switch (verb) {
        case V::CreateMesh:
            return "create_mesh";
        case V::DestroyMesh:
            return "destroy_mesh";
        case V::CreateTexture:
            return "create_texture";
        case V::DestroyTexture:
            return "destroy_texture";
        case V::CreateGeometry:
            return "create_geometry";
        case V::UpdateGeometry:
            return "update_geometry";
        case V::DestroyGeometry:
            return "destroy_geometry";
        case V::BeginFrame:
            return "begin_frame";
        case V::SetViewport:
            return "set_viewport";
        case V::DrawMesh:
            return "draw_mesh";
        case V::DrawGeometry:
            return "draw_geometry";
        case V::DrawUi:
            return "draw_ui";
        case V::SetDrawnArea:
            return "set_drawn_area";
        case V::EndFrame:
            return "end_frame";
        case V::ReadPixels:
            return "read_pixels";
    }
    return "?";
}

}  // namespace attitude::render
