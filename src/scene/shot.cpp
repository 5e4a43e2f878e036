#include "scene/shot.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "model/gltf_loader.hpp"
#include "model/rotation_channel.hpp"

namespace attitude::scene {

ModelRef share_model(model::Model model) {
    static std::atomic<std::uint64_t> next_id{1};
    const double radius = radius_about_origin(model);
    return {std::make_shared<const model::Model>(std::move(model)), next_id.fetch_add(1), radius};
}

Result<model::Model> load_scenario_model(const Scenario& s, const std::string& data_folder) {
    model::LoadOptions load;
    load.placement = s.model.placement;
    load.scene = s.model.scene;
    const std::string path =
        s.model.path == kBuiltinAircraft ? data_folder + "/aircraft.glb" : s.model.path;
    return model::load_gltf(path, load);
}

Result<bool> read_animation_keys(Scenario& s) {
    if (s.keys.animation.empty() || s.roundoff) return true;
    const std::string what = "keys.animation '" + s.keys.animation + "'";
    if (s.model.path == kBuiltinAircraft)
        return error(what + ": the bundled aircraft has no animations (set model.path)");
    auto selector = model::parse_channel_selector(s.keys.animation);
    if (!selector) return error(what + ": " + selector.error().message);
    model::LoadOptions load;
    load.decode_images = false;
    load.placement = s.model.placement;
    load.scene = s.model.scene;
    auto loaded = model::load_gltf(s.model.path, load);
    if (!loaded) return error(what + ": " + loaded.error().message);
    auto channel = model::select_rotation_channel(*loaded, *selector, s.model.path);
    if (!channel) {
        const std::string& why =
            channel.error().message;  // the loader's and the count's name the file
        return error(what + ": " +
                     (why.starts_with(s.model.path) ? why : s.model.path + ": " + why));
    }
    model::ChannelKeys keys = model::channel_keys(**channel);
    const std::string animation = s.keys.animation;
    std::vector<Curve> curves = s.curves;
    if (std::find(curves.begin(), curves.end(), Curve::GltfCubicSpline) != curves.end() &&
        keys.tangents.empty())
        return error(what + ": curves lists gltf-cubicspline, but " + s.model.path + ": " +
                     (**channel).source + " is " + (**channel).interpolation +
                     ", without tangents");
    set_sequence(s, std::move(keys.keys));  // clears animation, tangents and gltf-cubicspline
    s.keys.animation = animation;
    s.keys.tangents = std::move(keys.tangents);
    if (std::find(curves.begin(), curves.end(), keys.sampler) == curves.end())
        curves.push_back(keys.sampler);
    s.curves = std::move(curves);
    return true;
}

FrameSpec frame_spec(const Scenario& s, std::size_t frame) {
    const std::vector<double> ts = t_values(s);
    const bool grid = s.layout == Layout::Grid;
    FrameSpec f(s);  // the scenario says which side the angle spans: not fov_on_smaller_side
    // A round-off scenario has no keys (its frame shows none).
    f.from = s.keys.from.value_or(Orientation{});
    f.to = s.keys.to.value_or(Orientation{});
    f.sequence = s.keys.sequence;
    f.tangents = s.keys.tangents;
    f.options = interpolation_options(s);
    f.ts = grid ? ts : std::vector<double>{ts.at(frame)};
    f.observer = observer_for_frame(s, grid ? 0 : frame);
    return f;
}

Scenario::ObserverSettings observer_at_shown_angle(const Scenario& scenario, double model_radius,
                                                   std::optional<FovAxis> axis) {
    FrameSpec spec = frame_spec(scenario, 0);
    spec.model_radius = model_radius;
    const std::vector<Cell> cells = layout_cells(spec);
    Scenario::ObserverSettings shown = scenario.observer;
    if (cells.empty()) return shown;
    const Rect& r = cells.front().rect;
    const AngleOfView a = angle_of_view_in(spec, r);
    const FovAxis wanted = axis.value_or(a.axis);
    // Along the other side, the same picture's angle: the half angles'
    // tangents are in the ratio of the sides (Eq 2.6).
    double half_tangent = std::tan(0.5 * a.angle.value);
    if (a.axis != wanted) {
        const double aspect = double(r.width) / std::max(1, r.height);
        half_tangent =
            a.axis == FovAxis::Horizontal ? half_tangent / aspect : half_tangent * aspect;
    }
    shown.fov_deg = std::clamp(to_degrees(2 * std::atan(half_tangent)), 1e-3, 179.0);
    shown.fov_axis = wanted;
    shown.framing = Scenario::ObserverSettings::Framing::Fixed;
    return shown;
}

Result<bool> check_picked_vertex(const Scenario& scenario, const model::Model& model) {
    const auto& vertex = scenario.overlays.picked_vertex;
    if (!vertex || model_vertex(model, *vertex)) return true;
    std::size_t count = 0;
    for (const auto& primitive : model.primitives)
        count += primitive.positions.size();
    return error("overlays.picked_vertex: " + std::to_string(*vertex) +
                 " is past the model's vertices (" + std::to_string(count) + ": 0 to " +
                 std::to_string(count == 0 ? 0 : count - 1) + ")");
}

Result<Shot> Shot::create(const Scenario& scenario, ModelRef model) {
    if (!model.model) return error("internal error: a shot without a model");
    if (!scenario.roundoff && (!scenario.keys.from || !scenario.keys.to))
        return error("internal error: a shot of an incomplete scenario");
    if (auto pick = check_picked_vertex(scenario, *model.model); !pick) return pick.error();
    Shot shot(scenario, std::move(model));
    if (scenario.roundoff) {
        shot.moon_ = moon_model(*shot.model_.model, OrbitSetup{}.moon_radius);
        auto run = run_roundoff(scenario, shot.moon_);
        if (!run) return run.error();
        shot.run_ = std::move(run).value();
    }
    return shot;
}

std::size_t image_count(const Scenario& s) {
    if (s.roundoff) return roundoff_frames(s).size();
    return s.layout == Layout::Grid ? 1 : t_values(s).size();
}

std::size_t Shot::image_count() const {
    return run_ ? run_->at_frames.size() : scene::image_count(scenario_);
}

Plan Shot::plan(std::size_t image) const {
    return plan(image, scenario_.image.width, scenario_.image.height);
}

Plan Shot::plan(std::size_t image, int width, int height) const {
    if (run_) {
        Plan p = plan_roundoff(scenario_, *run_, moon_, image, width, height);
        p.model = model_;
        return p;
    }
    FrameSpec spec = frame_spec(scenario_, image);
    spec.width = width;
    spec.height = height;
    spec.model_radius = model_.radius_about_origin;
    return plan_frame(spec, model_);
}

std::vector<std::string> Shot::report_lines() const {
    std::vector<std::string> lines;
    if (!run_) return lines;
    for (std::size_t i = 0; i < run_->at_frames.size(); ++i)
        for (std::size_t k = 0; k < run_->approaches.size(); ++k)
            lines.push_back(
                roundoff_report_line(run_->approaches[k], *scenario_.roundoff, run_->states[k][i]));
    return lines;
}

}  // namespace attitude::scene
