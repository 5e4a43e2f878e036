// The teaching viewer (attitude view): a GLFW window drawn by either device,
// the five methods side by side across it, and Dear ImGui panels over them.
#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "render/device.hpp"
#include "render/window.hpp"

namespace attitude::viewer {

struct ViewerOptions {
    Scenario scenario;        // complete (check_complete passed)
    std::string preset;       // the preset it came from, if any (the presets menu marks it)
    bool overridden = false;  // --set changed the scenario: start from `scenario`, not the preset
    render::Backend backend = render::Backend::Gl;
    render::VulkanOptions vulkan_options;
    bool vsync = true;
    std::string data_folder;           // the bundled aircraft and the presets
    std::string screenshot_dir = ".";  // where F12 writes attitude-view-NNNN.png
    // For tests and scripts: quit after this many frames (0: run until
    // closed), and write the setup as a scenario file when quitting.
    int exit_after_frames = 0;
    std::string export_on_exit;
    // For tests and scripts (--drop): after the first frame, open these
    // models as if they had been dropped on the window, through the drop
    // callback itself.
    std::vector<std::string> drop_after_first_frame;
    // For tests: when quitting, print the device's live objects (a model
    // replaced by another must leave the device).
    bool print_device_objects = false;
    // The panels' scale, 0.75 to 2.5 (Ctrl+= and Ctrl+- step it); 0: the
    // monitor's content scale.
    double ui_scale = 0;
    // Panels open from the start (--open), by the names of panel_names():
    // a lesson's screen set up from the command line, and the README's image.
    std::vector<std::string> open_panels;
    // The "start here" card at the top of the left column: on the default
    // screen (no scenario file, preset or override), until hidden or a
    // preset is opened.
    bool start_card = false;
    // For benchmarks (tools/bench/viewer_bench.sh): start playing, and at
    // exit print the frames' times (median and 95th percentile).
    bool play = false;
    bool print_frame_times = false;
    // For tests: every frame takes at least this many milliseconds (a slow
    // machine: input must still arrive whole), and the named fields print
    // where they are ("attitude view: field NAME at X,Y WxH") so that xdotool
    // can aim at them.
    int slow_frames_ms = 0;
    bool print_fields = false;
    // With each screenshot, the text the panels and the frame show (tests).
    bool print_text = false;
    // Samples per pixel while the picture moves (playing, a drag, a dragged
    // slider), at most the scenario's: multisampling is half of a frame on
    // llvmpipe, and motion hides the edges it smooths. Every frame drawn
    // while still, every screenshot and export, has the scenario's samples
    // (as Blender's viewport refines once navigation stops).
    int moving_samples = 1;
    // For benchmarks: print "attitude view: key K shown at T" (T in seconds
    // of CLOCK_MONOTONIC) once the frame that took a key press is presented.
    bool print_input_times = false;
};

// The panels --open names, in the order the columns show them: time, keys,
// methods, observer, model, readouts, plots, pipeline.
const std::vector<std::string>& panel_names();

// Runs the viewer in an open window until it is closed (Esc, the window's
// close button, or exit_after_frames). Returns the exit status: 0 on a clean
// close, 1 when the device or the first frame fails (the message on `err`).
int run_viewer(render::Window& window, const ViewerOptions& options, std::ostream& out,
               std::ostream& err);

}  // namespace attitude::viewer
