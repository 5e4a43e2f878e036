// The subcommands. Each has an argument struct that CLI11 fills, a function
// that registers its options, and a run function that returns the exit status
// and writes results to `out` and errors to `err`.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "cli/device_options.hpp"
#include "cli/format.hpp"
#include "core/result.hpp"
#include "core/scenario.hpp"
#include "render/device.hpp"

namespace attitude::cli {

struct InterpArgs {
    std::string from, to;
    std::vector<std::string> keys;  // --key TIME:SPEC, a sequence (SPEC section 9)
    std::string at;                 // --at T,T,...: sample times of a sequence
    std::string model, animation;   // --model FILE --animation N[:NODE]: a glTF channel's keys
    std::string
        scenario;  // --scenario FILE: a scenario's keys, methods, curves, order, long way, t
    bool t_given = false;
    bool order_given = false;
    std::vector<std::string> methods;
    std::string t_values = "0,0.25,0.5,0.75,1";
    std::string order = "xyz";
    bool long_way = false;
    bool json = false;
};
CLI::App* add_interp_command(CLI::App& app, InterpArgs& args);
int run_interp(const InterpArgs& args, std::ostream& out, std::ostream& err);
// The sequence form, --key TIME:SPEC repeated (interp_sequence.cpp).
int run_interp_sequence(const InterpArgs& args, std::ostream& out, std::ostream& err);

struct ExportArgs {
    InterpArgs keys;             // --from/--to, --key or --model/--animation; --order, --long-way
    std::string duration = "1";  // seconds from K0 to K1 (two keys)
    std::string method;
    std::string tolerance = "0.01";  // degrees
    std::string aircraft;            // the .glb to animate; default the bundled aircraft
    std::string output;
};
CLI::App* add_export_command(CLI::App& app, ExportArgs& args);
int run_export(const ExportArgs& args, std::ostream& out, std::ostream& err);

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
    std::string scenario_from;  // --scenario-from PNG: the scenario a PNG of attitude shot carries
    std::string dpi;            // --dpi N: the PNG's pHYs chunk (print size)
    bool no_embedded_scenario = false;  // leave the scenario out of the PNG
    bool crop = false;                  // --crop: trim to the drawn content plus a margin
    std::string crop_margin;            // --crop-margin PX (default: the image height / 45)
    std::string fps;                    // --fps N: an animated output's frame rate (default 30)
    std::vector<std::string> sets;
    std::string from, to, methods, t, frames, layout, size, model, background;
    bool transparent = false;
    DeviceArgs device;  // --backend, --gl-context, --vk-device, --validation
    bool quiet = false;
};
CLI::App* add_shot_command(CLI::App& app, ShotArgs& args);
int run_shot(const ShotArgs& args, std::ostream& out, std::ostream& err);

struct ViewArgs {
    std::string scenario, preset;
    std::vector<std::string> sets;
    DeviceArgs device;  // --backend, --vk-device
    std::string size = "1600x900";
    std::string fallback;              // --fallback PATH: no display, render headless there instead
    std::string screenshot_dir = ".";  // where F12 writes
    int exit_after_frames = 0;         // tests and scripts: quit after N frames
    std::string export_on_exit;  // tests and scripts: write the setup as a scenario when quitting
    std::vector<std::string>
        drops;  // tests and scripts: models opened after the first frame, as if dropped
    bool print_device_objects = false;  // tests: the device's live objects at exit
    bool no_vsync = false;
    std::string ui_scale;  // --ui-scale S: the panels' scale (default: the monitor's content scale)
    std::string open;      // --open a,b: panels open from the start
    bool play = false;     // --play: start playing
    bool print_frame_times = false;  // benchmarks: the frames' median and p95 at exit
    int slow_frames_ms = 0;          // tests: every frame takes at least this long (--slow-frames)
    bool print_fields = false;       // tests: where the named fields are (--print-fields)
    bool print_text = false;     // tests: the words on screen with each screenshot (--print-text)
    std::string moving_samples;  // --moving-samples N: samples per pixel while the picture moves
    std::string vk_present = "auto";  // --vk-present: how the Vulkan window shows its frames
    bool print_input_times = false;   // benchmarks: when each key press reached the screen
};
CLI::App* add_view_command(CLI::App& app, ViewArgs& args);
int run_view(const ViewArgs& args, std::ostream& out, std::ostream& err);

// attitude golden run|bless (docs/golden.md).
struct GoldenArgs {
    std::string mode;       // "run", "bless" or "merge": which subcommand was given
    std::string dir = ".";  // the scenarios and their goldens
    DeviceArgs device{"all", "auto", "", false};  // --backend (one, or all), --gl-context
    std::string results;                          // run: default DIR/../golden-results
    std::vector<std::string> only;
    int jobs = 0;             // not given: one process per backend, at most one per core
    bool jobs_given = false;  // --jobs was given (0 is then refused)
    std::string junit;        // run: also write JUnit XML here
    bool strict = false;      // run: golden files no scenario accounts for fail the run
    std::string from;         // bless: take the images of this results folder instead of rendering
    bool quiet = false;
    bool keep_passing = false;  // run: write actual images of passes too
    std::string variant;        // test-only (hidden): a deliberately wrong render
    std::string worker;         // internal (hidden): one backend, report to this file
    std::string shard;          // run: "K/N", only shard K of N of the cases
    std::string set;            // bless: into DIR/drivers/SET/, a golden set for another driver
    std::vector<std::string> inputs;  // merge: the results folders to join
};
CLI::App* add_golden_command(CLI::App& app, GoldenArgs& args);
int run_golden(const GoldenArgs& args, std::ostream& out, std::ostream& err);

// Where the bundled aircraft and the preset scenarios live: $ATTITUDE_DATA_DIR,
// else an installed copy's PREFIX/share/attitude, else the checkout's assets/
// (cli/data_folder.cpp).
std::string data_folder();

// --gl-context's values (shot, golden): auto, egl, egl-device, osmesa. The
// error is the message for exit status 2.
inline constexpr const char* kGlContextHelp =
    "headless OpenGL context: auto (OSMesa, then EGL surfaceless, then the EGL device platform), "
    "egl "
    "(surfaceless: a GPU where EGL finds one), egl-device (EGL_EXT_platform_device: a GPU's DRM "
    "node or "
    "Mesa's software device) or osmesa";
Result<render::GlContextKind> parse_gl_context(const std::string& value);

// The scenario `shot` and `view` start from before their overrides: a file, a
// preset, or the bundled comparison (the gimbal-lock keys, five methods).
// Both given, or a bad file or preset name: the message for exit status 2.
Result<Scenario> starting_scenario(const std::string& scenario_file, const std::string& preset,
                                   const std::string& scenario_png = "");

// The scenario that attitude shot embedded in a PNG it wrote (its iTXt chunk
// attitude-scenario), parsed as a scenario file in the PNG's folder, and the
// crop it applied (attitude-crop), if any.
struct EmbeddedFigure {
    Scenario scenario;
    std::optional<std::array<int, 4>> crop;  // x, y, width, height in the scenario's image
};
Result<EmbeddedFigure> scenario_from_png(const std::string& path);

// The presets' names, comma-separated, for shot's and view's --help.
std::string preset_list_text();

}  // namespace attitude::cli
