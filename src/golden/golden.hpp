// The golden-image harness (docs/golden.md): a folder of scenario files, each
// with its committed renders beside it, rendered again and compared.
//
// Map of this header:
//   Backend, DriverRecord   which API, and the renderer and driver strings that made an image
//   Case, find_cases        the scenarios of a goldens folder, checked up front
//   golden_path, ...        the file names: NAME.gl.png, NAME-0003.vulkan.png, NAME.gl.driver.json
//   variants                deliberately wrong renders, for the tests that must fail
//   ImageResult, BackendReport, run_backend   rendering and comparing (or blessing) on one device
//   JSON                    a BackendReport to JSON and back (a worker process hands its report
//   over)
#pragma once

#include <atomic>
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "core/scenario.hpp"
#include "golden/compare.hpp"
#include "model/mesh.hpp"
#include "render/backend.hpp"
#include "render/device.hpp"

namespace attitude::golden {

using render::Backend;  // the one spelling of a backend (render/backend.hpp)

// What made an image: render::DeviceInfo plus the Mesa version on its own.
struct DriverRecord {
    std::string api;  // "OpenGL", "Vulkan"
    std::string
        renderer;  // GL_RENDERER ("llvmpipe (LLVM 15.0.6, 256 bits)") or the Vulkan device name
    std::string version;  // GL_VERSION, or the Vulkan API version and driver info
    std::string context;  // "EGL surfaceless", "OSMesa", "headless"
    std::string mesa;     // "22.3.6", or "" when the strings name no Mesa
    friend bool operator==(const DriverRecord&, const DriverRecord&) = default;
};
DriverRecord driver_record(const render::DeviceInfo& info);
// The version after "Mesa " in a GL_VERSION or Vulkan driver string, "" if none.
std::string mesa_version(std::string_view text);
// One line for people: "OpenGL llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6,
// EGL surfaceless".
std::string describe(const DriverRecord& d);
// "" when the same, else "driver changed since the golden was blessed: OLD -> NEW".
std::string driver_change(const DriverRecord& blessed, const DriverRecord& now);

// One scenario of a goldens folder.
struct Case {
    std::string name;           // the file name without .json
    std::string scenario_path;  // DIR/NAME.json
    Scenario scenario;
    std::size_t frames = 1;  // scene::image_count: one golden per frame
    // Why the file is not a usable scenario (it does not parse, names no
    // valid field, or its model does not load): the message names the file
    // and the JSON path. Such a case is reported, never rendered.
    std::string error;
};

// Every NAME.json in `dir` and its subfolders (not the NAME.BACKEND.driver.json
// records; not hidden folders, the drivers/ folder of golden sets, or a
// results folder inside), named by its path relative to `dir` without .json
// ("gimbal-lock", "figures/gimbal-lock"), in name order, parsed, with its model loaded once to
// check it. `only`: just these names, each of which must exist. A file that is not a usable
// scenario is a case with an error, so that the others still run; the
// errors here (no folder, an unknown --only, no scenario at all) are bad
// input (exit 2) before anything runs.
Result<std::vector<Case>> find_cases(const std::string& dir, const std::vector<std::string>& only,
                                     const std::string& data_folder);

// A path that stays inside the folder it is relative to: not absolute, no
// "..", "." or empty part (names from files that may come from anywhere).
bool is_plain_relative(const std::string& path);

// Golden sets for other drivers or platforms: DIR/drivers/SET/ holds goldens
// and driver records laid out as DIR's own (subfolders too). A run takes a
// case's goldens from the first set (in name order) whose driver record for
// the case and backend names the device's API and renderer, else from DIR.
inline constexpr const char* kDriverSetsFolder = "drivers";
std::vector<std::string> driver_sets(const std::string& dir);  // the SET names, sorted
bool is_set_name(
    const std::string& name);  // letters, digits, '-', '_', '.'; not starting with '.'; at most 64
// The folder with this case's goldens for `device`; *set is the set's name or "".
std::string golden_root(const std::string& dir, const std::string& name, Backend b,
                        const DriverRecord& device, std::string* set);

// The golden files in `dir` and its subfolders (NAME[-NNNN].BACKEND.png,
// NAME.BACKEND.driver.json) that no case accounts for: their scenario is gone, or the file is a
// frame the scenario no longer has (past a shortened sequence; numbered for a single image, or the
// other way round). `cases` must be every scenario of the folder (no --only). Sorted paths.
std::vector<std::string> orphaned_goldens(const std::string& dir, const std::vector<Case>& cases);

// The K-th accepted render of a golden (K >= 2): NAME[-NNNN].BACKEND.K.png.
// A run passes an image that matches the golden or any of these.
std::string alternate_golden(const std::string& golden, int k);

// NAME.BACKEND.png, or NAME-NNNN.BACKEND.png when the scenario has several frames.
std::string golden_file_name(const std::string& name, std::size_t frame, std::size_t frames,
                             Backend b);
std::string driver_file_name(const std::string& name, Backend b);  // NAME.BACKEND.driver.json

// ---- variants: deliberately wrong renders -------------------------------------

// key-off-half-degree, methods-swapped, t-off-0.02, fov-off-1-degree,
// light-changed, culling-reversed (docs/golden.md says what each does).
std::vector<std::string> variant_names();
// Changes the scenario or the loaded model; an error when the name is unknown
// or the variant cannot apply to this scenario (methods-swapped needs two).
Result<bool> apply_variant(const std::string& variant, Scenario& scenario, model::Model& model);

// ---- rendering and comparing --------------------------------------------------

// NotRun: the run was interrupted (SIGINT, SIGTERM) before this image.
enum class Status { Passed, Failed, Missing, Error, Blessed, NotRun };
// "passed", "failed", "missing", "error", "blessed", "not-run"
std::string_view status_name(Status s);

struct ImageResult {
    std::string name;  // the scenario
    Backend backend = Backend::Gl;
    std::size_t frame = 0, frames = 1;
    Status status = Status::Error;
    std::string message;  // the comparison's summary, or what went wrong, and the driver note
    Tolerance tolerance;
    std::optional<Comparison> comparison;
    std::string golden;                  // the golden's path
    std::string expected, actual, diff;  // files written into the results folder (names), or ""
    std::optional<DriverRecord> blessed_with;  // the golden's driver record, when there is one
    std::string driver_note;                   // driver_change(...) (passed or not), or ""
    bool bad_scenario = false;  // Error because the scenario file is not usable (exit 2)
    std::string description;    // the scenario's own
    std::string
        golden_set;      // the driver set the golden came from (drivers/SET/), or "" for DIR's own
    double seconds = 0;  // rendering and comparing this image
};

struct BackendReport {
    Backend backend = Backend::Gl;
    bool device_ok = false;
    std::string device_error;  // why the device could not be made
    DriverRecord device;
    std::vector<ImageResult> images;
    double seconds = 0;
};

struct RunOptions {
    std::string dir;          // the goldens folder
    std::string results;      // the results folder (run only)
    std::string data_folder;  // the bundled aircraft
    std::string variant;      // "" or one of variant_names(): test-only
    render::GlContextKind gl_context = render::GlContextKind::Auto;  // the OpenGL backend's
    bool bless = false;
    std::string set;         // bless: write into DIR/drivers/SET/ instead of DIR
    bool write_all = false;  // write the actual image of passing comparisons too
    bool quiet = false;
    // Set (by a signal handler) to stop: the cases not begun are NotRun.
    const std::atomic<bool>* stop = nullptr;
};

// Makes the backend's device, then renders every case in order on it; for a
// run compares each frame with its golden and writes what failed into
// options.results, for bless writes the goldens and driver records of every
// case whose frames all rendered. Progress lines go to `progress`.
BackendReport run_backend(Backend backend, const std::vector<Case>& cases,
                          const RunOptions& options, std::ostream& progress);

// golden bless --from RESULTS (bless_from.cpp): the actual image of every
// failed or missing golden in a run's results folder becomes that golden,
// byte for byte, with the run's device as its driver record; only for the
// scenarios in `cases` and the backends given. Errors: no report there, an
// image that does not read, a write that fails.
struct BlessedFrom {
    std::vector<std::string> written;  // each golden (with its size and source) and record
    std::vector<std::string> skipped;  // why an image of the report was not taken
};
// With `set`, into DIR/drivers/SET/ instead of DIR.
Result<BlessedFrom> bless_from_results(const std::string& results, const std::string& dir,
                                       const std::vector<Case>& cases,
                                       const std::vector<Backend>& backends,
                                       const std::string& set = "");

// The driver record written beside a case's goldens by bless (and bless
// --from): the scenario, backend, frame count, what blessed it and the device.
std::string driver_record_text(const std::string& scenario, Backend backend, std::size_t frames,
                               const std::string& blessed_by, const DriverRecord& device);

std::string to_json(const BackendReport& report);
Result<BackendReport> backend_report_from_json(const std::string& text);

}  // namespace attitude::golden
