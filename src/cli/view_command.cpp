// attitude view: the teaching viewer (docs/viewer.md). Reads a scenario the
// way attitude shot does (a file, a preset, or the bundled comparison, then
// --set overrides), opens a window for the backend asked for and hands over
// to viewer/viewer_app.cpp. Without a display it fails with a message (exit
// 1), or with --fallback PATH renders the same scenario headless to PATH.
#include <algorithm>
#include <charconv>
#include <iostream>
#include <ostream>

#include "cli/commands.hpp"
#include "core/numbers.hpp"
#include "core/scenario.hpp"
#include "render/heap_tuning.hpp"
#include "render/window.hpp"
#include "scene/shot.hpp"
#include "viewer/viewer_app.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::cli {

namespace {

bool parse_size(const std::string& text, int& width, int& height) {
    const std::size_t x = text.find('x');
    if (x == std::string::npos) return false;
    const char* begin = text.data();
    const char* end = begin + text.size();
    auto w = std::from_chars(begin, begin + x, width);
    auto h = std::from_chars(begin + x + 1, end, height);
    return w.ec == std::errc{} && w.ptr == begin + x && h.ec == std::errc{} && h.ptr == end &&
           width >= 64 && height >= 64 && width <= 16384 && height <= 16384;
}

}  // namespace

CLI::App* add_view_command(CLI::App& app, ViewArgs& a) {
    CLI::App* sub = app.add_subcommand(
        "view",
        "Open the teaching viewer: a window with the five methods and panels (docs/viewer.md).");
    sub->add_option("SCENARIO,--scenario", a.scenario,
                    "a scenario file to start from (docs/scenarios.md), by position or after "
                    "--scenario; default: the "
                    "bundled comparison");
    sub->add_option("--preset", a.preset,
                    "start from one of the chapter's presets: " + preset_list_text());
    sub->add_option("--set", a.sets,
                    "override a scenario field, KEY=VALUE (repeat), as for attitude shot");
    add_device_options(sub, a.device, kViewDevices);
    sub->add_option("--size", a.size, "window size WIDTHxHEIGHT in screen coordinates")
        ->capture_default_str();
    sub->add_flag("--no-vsync", a.no_vsync,
                  "draw as fast as possible instead of waiting for the display");
    sub->add_option("--ui-scale", a.ui_scale,
                    "the panels' size, 0.75 to 2.5 (a projector: 1.5 or 2; Ctrl+= and Ctrl+- step "
                    "it while running); "
                    "default: the monitor's content scale");
    sub->add_option(
        "--open", a.open, "panels open from the start, comma-separated: " + [] {
            std::string names;
            for (const auto& n : viewer::panel_names())
                names += (names.empty() ? "" : ", ") + n;
            return names;
        }());
    sub->add_flag("--play", a.play, "start playing (Space pauses)");
    sub->add_flag("--print-frame-times", a.print_frame_times,
                  "for benchmarks: at exit, print the frames' median and 95th-percentile times "
                  "(the first two left out)");
    sub->add_option("--fallback", a.fallback,
                    "when no window can be opened (no display), render the scenario headless to "
                    "this PNG instead "
                    "(as attitude shot -o PATH would) and exit 0");
    sub->add_option("--screenshot-dir", a.screenshot_dir, "where F12 writes attitude-view-NNNN.png")
        ->capture_default_str();
    sub->add_option("--exit-after-frames", a.exit_after_frames,
                    "for tests and scripts: quit after N frames (0: never)");
    sub->add_option(
        "--export-on-exit", a.export_on_exit,
        "for tests and scripts: write the current setup as a scenario file when the viewer quits");
    sub->add_option("--drop", a.drops,
                    "for tests and scripts: after the first frame, open this model as if it had "
                    "been dropped on "
                    "the window (repeat for several: one is opened each frame)");
    sub->add_option("--slow-frames", a.slow_frames_ms,
                    "for tests: make every frame take at least MS milliseconds, as on a slow "
                    "machine (200: 5 fps); "
                    "no key press or click is lost however slow the frames are");
    sub->add_flag(
        "--print-fields", a.print_fields,
        "for tests and scripts: print where each named field of the panels is, in window "
        "coordinates, "
        "when it first shows and whenever it moves, and where each docked panel and the frame are");
    sub->add_flag("--print-text", a.print_text,
                  "for tests and scripts: with each screenshot (F12), print every line of text the "
                  "panels and the "
                  "frame show at that frame ('attitude view: panel text: ...', 'attitude view: "
                  "frame text: ...') "
                  "and any character the face has no glyph for");
    sub->add_option(
        "--moving-samples", a.moving_samples,
        "samples per pixel while the picture moves (playing, dragging): 1, 2, 4 or 8, at most the "
        "scenario's image.samples (default 1: moving frames fast, every still frame, screenshot "
        "and "
        "export at the scenario's samples; the scenario's own count draws every frame alike)");
    sub->add_option("--vk-present", a.vk_present,
                    "how the Vulkan window shows its frames: auto (X11 shared memory for a CPU "
                    "device such as "
                    "lavapipe on an X server without DRI3, where the swapchain copies each frame "
                    "through the X "
                    "socket; else the swapchain), swapchain, or x11-shm")
        ->capture_default_str();
    sub->add_flag("--print-input-times", a.print_input_times,
                  "for benchmarks: print 'attitude view: key K shown at T' (T: CLOCK_MONOTONIC "
                  "seconds) when the "
                  "frame that took each key press has been presented");
    sub->add_flag("--print-device-objects", a.print_device_objects,
                  "for tests: when quitting, print how many meshes, textures and geometries the "
                  "device holds");
    return sub;
}

int run_view(const ViewArgs& a, std::ostream& out, std::ostream& err) {
    // As for attitude shot: the frame's buffers, the panels' draw lists and
    // llvmpipe's allocations reuse pages already faulted in, frame after
    // frame (render/heap_tuning.hpp); without it a viewer frame at 1600x900
    // spent about a tenth of its time in page faults.
    render::tune_heap_for_rendering();
    const auto bad = [&](const std::string& m) { return print_error(err, m), kExitBadInput; };
    auto start = starting_scenario(a.scenario, a.preset);
    if (!start) return bad(start.error().message);
    Scenario s = std::move(start).value();
    // One batch: the rules between fields once every --set is in.
    std::vector<Override> overrides;
    for (const std::string& assignment : a.sets) {
        auto o = parse_override(assignment);
        if (!o) return bad(o.error().message);
        overrides.push_back(std::move(o).value());
    }
    if (auto r = apply_overrides(s, overrides); !r) return bad(r.error().message);
    // A scenario's keys may be a rotation channel of its model's (the file does not hold them).
    if (auto keys = scene::read_animation_keys(s); !keys) return bad(keys.error().message);
    if (auto complete = check_complete(s); !complete) return bad(complete.error().message);
    const auto devices = parse_device_args(a.device, kViewDevices);
    if (!devices) return bad(devices.error().message);
    const render::Backend backend = devices->backends.front();
    render::WindowOptions window_options;
    if (!parse_size(a.size, window_options.width, window_options.height))
        return bad("--size '" + a.size + "': expected WIDTHxHEIGHT, each 64 to 16384");
    if (a.exit_after_frames < 0) return bad("--exit-after-frames: must be 0 or more");
    if (a.slow_frames_ms < 0 || a.slow_frames_ms > 5000)
        return bad("--slow-frames: expected milliseconds from 0 to 5000");
    if (a.screenshot_dir.empty()) return bad("--screenshot-dir: empty");
    int moving_samples = 1;
    if (!a.moving_samples.empty()) {
        if (a.moving_samples == "1")
            moving_samples = 1;
        else if (a.moving_samples == "2")
            moving_samples = 2;
        else if (a.moving_samples == "4")
            moving_samples = 4;
        else if (a.moving_samples == "8")
            moving_samples = 8;
        else
            return bad("--moving-samples '" + a.moving_samples +
                       "': expected 1, 2, 4 or 8 samples per pixel");
    }
    auto vk_present = render::VulkanOptions::Present::Auto;
    if (a.vk_present == "swapchain")
        vk_present = render::VulkanOptions::Present::Swapchain;
    else if (a.vk_present == "x11-shm")
        vk_present = render::VulkanOptions::Present::SharedMemory;
    else if (a.vk_present != "auto")
        return bad("--vk-present '" + a.vk_present + "': expected auto, swapchain or x11-shm");
    if (a.vk_present != "auto" && backend != render::Backend::Vulkan)
        return bad("--vk-present: only with --backend vulkan");
    double ui_scale = 0;
    if (!a.ui_scale.empty()) {
        auto parsed = parse_number(a.ui_scale);
        if (!parsed || *parsed < 0.75 || *parsed > 2.5)
            return bad("--ui-scale '" + a.ui_scale +
                       "': expected a number from 0.75 to 2.5 (1: the default size)");
        ui_scale = *parsed;
    }
    std::vector<std::string> open_panels;
    if (!a.open.empty()) {
        std::string rest = a.open;
        for (std::size_t at = 0; at <= rest.size();) {
            const std::size_t comma = std::min(rest.find(',', at), rest.size());
            const std::string name = rest.substr(at, comma - at);
            const auto& known = viewer::panel_names();
            if (std::find(known.begin(), known.end(), name) == known.end()) {
                std::string list;
                for (const auto& n : known)
                    list += (list.empty() ? "" : ", ") + n;
                return bad("--open " + a.open + ": no panel '" + name + "' (panels: " + list + ")");
            }
            open_panels.push_back(name);
            at = comma + 1;
        }
    }
    window_options.title =
        "attitude view" +
        (a.preset.empty() ? a.scenario.empty() ? "" : " - " + a.scenario : " - " + a.preset);

    auto window = render::open_window(backend, window_options);
    if (!window) {
        if (a.fallback.empty()) return print_error(err, window.error().message), kExitFailure;
        ShotArgs shot;
        shot.scenario = a.scenario;
        shot.preset = a.preset;
        shot.sets = a.sets;
        shot.output = a.fallback;
        shot.device = a.device;
        shot.quiet = true;
        const int status = run_shot(shot, out, err);
        if (status != kExitOk) return status;
        out << "no display (" << window.error().message << "): wrote " << a.fallback
            << " instead\n";
        return kExitOk;
    }

    viewer::ViewerOptions options;
    options.scenario = std::move(s);
    options.preset = a.preset;
    options.overridden = !a.sets.empty();
    options.backend = backend;
    options.vulkan_options = devices->headless.vulkan;
    options.vulkan_options.present = vk_present;
    options.vsync = !a.no_vsync;
    options.data_folder = data_folder();
    options.screenshot_dir = a.screenshot_dir;
    options.exit_after_frames = a.exit_after_frames;
    options.export_on_exit = a.export_on_exit;
    options.drop_after_first_frame = a.drops;
    options.print_device_objects = a.print_device_objects;
    options.ui_scale = ui_scale;
    options.open_panels = std::move(open_panels);
    options.play = a.play;
    options.print_frame_times = a.print_frame_times;
    options.slow_frames_ms = a.slow_frames_ms;
    options.print_fields = a.print_fields;
    options.print_text = a.print_text;
    options.moving_samples = moving_samples;
    options.print_input_times = a.print_input_times;
    options.start_card = a.scenario.empty() && a.preset.empty() && a.sets.empty();
    return viewer::run_viewer(**window, options, out, err);
}

}  // namespace attitude::cli
