// From a scenario (core/scenario.hpp) and its model to the plans of its
// images: the one place that decides what attitude shot, attitude golden and
// the viewer draw. A Shot is made once per scenario; it alone decides
// between the interpolation frame (scene/frame.hpp) and the round-off
// experiment (scene/roundoff.hpp), and runs the experiment once.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/scenario.hpp"
#include "model/mesh.hpp"
#include "scene/frame.hpp"
#include "scene/plan.hpp"
#include "scene/roundoff.hpp"

namespace attitude::scene {

// The scenario's model, with "builtin:aircraft" read from data_folder.
Result<model::Model> load_scenario_model(const Scenario& scenario, const std::string& data_folder);

// With keys.animation set ("N[:NODE]"), reads that rotation channel from the
// scenario's model file into keys.sequence and keys.tangents and adds the
// channel's own sampler (gltf-step, gltf-linear or gltf-cubicspline) to
// curves unless it is listed; without it, does nothing. Every command that
// reads a scenario calls it before check_complete (the keys are not in the
// file; the bundled aircraft has none). Errors name keys.animation and the
// file: "keys.animation '0:Tail': plane.glb: animation 0 turns no node
// 'Tail' (its rotation channels turn 1 "Fin")".
Result<bool> read_animation_keys(Scenario& scenario);

// overlays.picked_vertex names a vertex of `model`, or is none; the message
// names the field and the model's range. Shot::create checks it, and the
// viewer when it opens a scenario.
Result<bool> check_picked_vertex(const Scenario& scenario, const model::Model& model);

// The interpolation frame at index `frame` (< the shot's image_count): a
// grid shows every t at once; single and row layouts show the frame's own t.
FrameSpec frame_spec(const Scenario& scenario, std::size_t frame);

// The observer at the fixed angle of view that shows in the scenario's
// first viewport the picture its framing shows there: with fit framing, the
// angle fit gives a model of `model_radius` (radius_about_origin); along
// `axis`, or the side that angle spans. Where the viewer's wheel starts
// zooming from, and what golden's fov-off-1-degree widens.
Scenario::ObserverSettings observer_at_shown_angle(const Scenario& scenario, double model_radius,
                                                   std::optional<FovAxis> axis = std::nullopt);

// How many images the scenario makes (Shot::image_count), without running
// a round-off experiment.
std::size_t image_count(const Scenario& scenario);

class Shot {
  public:
    // `scenario` must be complete (check_complete). Errors, naming the
    // field: a round-off run too large for its model.
    static Result<Shot> create(const Scenario& scenario, ModelRef model);

    const Scenario& scenario() const { return scenario_; }
    const ModelRef& model() const { return model_; }
    bool is_roundoff() const { return run_.has_value(); }

    // How many images the scenario makes: one per round-off frame count; for
    // the interpolation frame one for a grid (every t at once), else one per
    // t value.
    std::size_t image_count() const;

    // Image `image` (< image_count) at the scenario's size, or at another
    // (the viewer's window).
    Plan plan(std::size_t image) const;
    Plan plan(std::size_t image, int width, int height) const;

    // The round-off run (nullptr for the interpolation frame), and its
    // report for stdout: one line per image and approach
    // (roundoff_report_line).
    const RoundoffRun* roundoff_run() const { return run_ ? &*run_ : nullptr; }
    std::vector<std::string> report_lines() const;

  private:
    Shot(const Scenario& s, ModelRef m) : scenario_(s), model_(std::move(m)) {}
    Scenario scenario_;
    ModelRef model_;
    std::optional<RoundoffRun> run_;
    MoonModel moon_;
};

}  // namespace attitude::scene
