// The subcommands. Each has an argument struct that CLI11 fills, a function
// that registers its options, and a run function that returns the exit status
// and writes results to `out` and errors to `err`.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/format.hpp"

namespace attitude::cli {

struct InterpArgs {
    std::string from, to;
    std::vector<std::string> methods;
    std::string t_values = "0,0.25,0.5,0.75,1";
    std::string order = "xyz";
    bool long_way = false;
    bool json = false;
};
CLI::App* add_interp_command(CLI::App& app, InterpArgs& args);
int run_interp(const InterpArgs& args, std::ostream& out, std::ostream& err);

struct PipelineArgs {
    std::string eye, coi, up;
    std::string tilt;
    bool up_given = false, tilt_given = false;  // an empty value is still a value
    std::string fov, fov_axis = "vertical";
    std::string near, far, size;
    std::vector<std::string> points;
    bool json = false;
};
CLI::App* add_pipeline_command(CLI::App& app, PipelineArgs& args);
int run_pipeline(const PipelineArgs& args, std::ostream& out, std::ostream& err);

struct InfoArgs {
    std::string model;
    int scene = -1;
    bool scene_given = false;
    bool fit = false;
    std::vector<std::string> limits;
    bool json = false;
};
CLI::App* add_info_command(CLI::App& app, InfoArgs& args);
int run_info(const InfoArgs& args, std::ostream& out, std::ostream& err);

struct ShotArgs {
    std::string scenario, preset, output;
    std::vector<std::string> sets;
    std::string from, to, methods, t, frames, layout, size, model, background;
    bool transparent = false;
    std::string backend = "gl";
    std::string gl_context = "auto";
    std::string vk_device;    // --vk-device: a substring of the Vulkan device's name
    bool validation = false;  // --validation: VK_LAYER_KHRONOS_validation, any message fails
    bool quiet = false;
};
CLI::App* add_shot_command(CLI::App& app, ShotArgs& args);
int run_shot(const ShotArgs& args, std::ostream& out, std::ostream& err);

// Where the bundled aircraft and the preset scenarios live.
std::string data_folder();

}  // namespace attitude::cli
