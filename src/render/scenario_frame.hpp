// From a scenario (core/scenario.hpp) to what the renderer draws: the frame
// specs of its frames and its model. Shared by attitude shot, attitude golden
// and the viewer, so that all three draw a scenario the same way.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "model/mesh.hpp"
#include "render/frame.hpp"

namespace attitude::render {

// How many images the scenario makes: one for a grid (every t at once),
// else one per t value.
std::size_t frame_count(const Scenario& scenario);

// The frame at index `frame` (< frame_count): a grid shows every t at once;
// single and row layouts show the frame's own t.
FrameSpec frame_spec(const Scenario& scenario, std::size_t frame);

// The scenario's model, with "builtin:aircraft" read from data_folder.
Result<model::Model> load_scenario_model(const Scenario& scenario, const std::string& data_folder);

}  // namespace attitude::render
