#include "render/scenario_frame.hpp"

#include "model/gltf_loader.hpp"

namespace attitude::render {

namespace {

Layout to_render(attitude::Layout l) {
    switch (l) {
        case attitude::Layout::Single: return Layout::Single;
        case attitude::Layout::Row: return Layout::Row;
        case attitude::Layout::Grid: return Layout::Grid;
    }
    return Layout::Row;
}

}  // namespace

std::size_t frame_count(const Scenario& s) { return s.layout == attitude::Layout::Grid ? 1 : t_values(s).size(); }

FrameSpec frame_spec(const Scenario& s, std::size_t frame) {
    const std::vector<double> ts = t_values(s);
    const bool grid = s.layout == attitude::Layout::Grid;
    FrameSpec f;
    f.from = *s.keys.from;
    f.to = *s.keys.to;
    f.methods = s.methods;
    f.options = interpolation_options(s);
    f.layout = to_render(s.layout);
    f.ts = grid ? ts : std::vector<double>{ts.at(frame)};
    f.observer = observer_for_frame(s, grid ? 0 : frame);
    f.angle_of_view = Radians(Degrees(s.observer.fov_deg));
    f.fov_axis = s.observer.fov_axis;
    f.fov_on_smaller_side = false;  // the scenario says which side the angle spans
    f.near = s.observer.near;
    f.far = s.observer.far;
    f.width = s.image.width;
    f.height = s.image.height;
    f.samples = s.image.samples;
    const auto& b = s.image.background;
    f.background = {static_cast<float>(b.r), static_cast<float>(b.g), static_cast<float>(b.b), static_cast<float>(b.a)};
    f.transparent = s.image.transparent;
    const auto& o = s.overlays;
    f.overlays = {o.labels, o.world_axes, o.ground_grid, o.local_axes, o.key_ghosts, o.nose_path, o.rotation_axis};
    f.light_direction = s.lighting.direction;
    f.ambient = s.lighting.ambient;
    return f;
}

Result<model::Model> load_scenario_model(const Scenario& s, const std::string& data_folder) {
    model::LoadOptions load;
    load.placement = s.model.placement == ModelPlacement::Fit ? model::Placement::FitUnitCube : model::Placement::AsAuthored;
    load.scene = s.model.scene;
    const std::string path = s.model.path == kBuiltinAircraft ? data_folder + "/aircraft.glb" : s.model.path;
    return model::load_gltf(path, load);
}

}  // namespace attitude::render
