// Scenario files (SPEC section 7, docs/scenarios.md): one JSON file that the
// viewer, the screenshot generator and the golden tests all read. It names the
// model and its placement, the two keys, the methods and their options, the t
// values or frame count, the layout, the observer and view volume, the image,
// the overlays, the lighting and the golden-image tolerances. A scenario with
// a roundoff section is the chapter's moon-orbit experiment instead (section
// 2.1.8): the orbit run the ways it lists, drawn one viewport per way.
//
// Map of this header:
//   Scenario            the plain struct, every field with its default
//   parse_scenario      JSON text -> Scenario, strict; messages name the JSON path
//   load_scenario_file  the same from a file (regular, at most 1 MiB)
//   to_json             Scenario -> JSON that parses back to the same Scenario
//   apply_override      one `--set KEY=VALUE`, the same rules as the file
//   check_complete      what a renderer checks before drawing (keys present)
//   presets             the chapter's examples shipped in assets/scenarios/
//   helpers             t values, per-frame observer, perspective, options
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model_placement.hpp"
#include "core/result.hpp"
#include "math/interpolate.hpp"
#include "math/orientation.hpp"
#include "math/pipeline.hpp"
#include "math/roundoff.hpp"
#include "math/sequence.hpp"

namespace attitude {

// The model path that names the bundled aircraft (assets/aircraft.glb); the
// renderer resolves it against the installation or the repository.
inline constexpr std::string_view kBuiltinAircraft = "builtin:aircraft";

// Coordinates and lengths (the observer's points, near, far, the arc's
// radius) are at most this in magnitude: beyond it they carry no meaning for
// a scene and only invite overflow in the products of the pipeline.
inline constexpr double kMaxCoordinate = 1e12;

// A key's time in a sequence is at most this in magnitude (a scenario file's
// keys[i].time, the viewer's key times).
inline constexpr double kMaxKeyTime = 1e9;

enum class Layout {
    Single,  // "single": one viewport, one method; each t is a frame of its own
    Row,     // "row": one viewport per method, side by side; each t is a frame of its own
    Grid,    // "grid": one image, a row per method, a column per t value (a filmstrip)
    Auto,    // "auto": one viewport per method in the rows and columns that make the cells' smaller
             // side largest for the image (a 2 x 3 arrangement in a tall image); each t a frame of
             // its own
};

enum class ArcPlane {
    XY,  // the arc runs from +x over +y to -x
    YZ,  // the arc runs from +z over +y to -z
};

enum class RoundoffPrecision {
    Float,   // "float": the scalar type of the run is float
    Double,  // "double"
};

// A colour as a scenario file gives it: sRGB-encoded components in [0, 1]
// (as "#rrggbb" writes them; the frame decodes them to linear for the
// clear, scene/frame.cpp), kept in double so that a file's numbers and hex
// digits read back exactly. The draw colour is attitude::Color (float).
struct Rgba {
    double r = 0, g = 0, b = 0, a = 1;
    friend bool operator==(const Rgba&, const Rgba&) = default;
};

// What a size in a scenario is given in: pixels, or points (1/72 inch) at
// the image's print resolution (image.dpi).
enum class SizeUnit { Pixels, Points };

struct Scenario {
    struct Model {
        // A relative path in a file is resolved against the file's folder.
        std::string path{kBuiltinAircraft};
        ModelPlacement placement = ModelPlacement::Fit;
        std::optional<int> scene;  // empty: the file's default scene, else scene 0
        friend bool operator==(const Model&, const Model&) = default;
    };
    struct Keys {
        // Required in a scenario file; empty in a default-constructed Scenario
        // until an override sets them (check_complete says so).
        std::optional<Orientation> from, to;
        // A keyframe sequence (SPEC section 9), from the file's array form
        // "keys": [{"time": 0, "spec": SPEC}, ...]: two or more keys at
        // strictly increasing times. Empty for the two-key form. When set,
        // from and to are its first and last keys (set_sequence keeps them
        // so, and keys.from / keys.to overrides change those two keys).
        std::vector<Keyframe> sequence;
        // "N" or "N:NODE" ("keys": {"animation": "0:Tail"}): the keys are the
        // rotation channel of the model's animation N that turns node NODE
        // (an index or a name; without it the first rotation channel), read
        // from the model file by scene::read_animation_keys into sequence and
        // tangents, the channel's own sampler added to curves. Editing a key
        // (set_sequence, keys.from, keys.to, keys=) makes the keys authored
        // and clears it.
        std::string animation;
        std::vector<CubicTangents> tangents;  // a CUBICSPLINE channel's, once read
        // Equal when both are in the same authored form with numbers that
        // agree to 1e-14 relative: writing a key as text and reading it back
        // is exact only up to rounding (degrees, renormalised axes).
        friend bool operator==(const Keys&, const Keys&);
    };
    struct ObserverSettings {
        Vec3 eye{3.5, 2.2, 5.0};  // in front of the aircraft (+z), to its left (+x), above
        Vec3 coi{0, 0, 0};
        Vec3 up{0, 1, 0};                // the up hint; ignored when tilt_deg is set
        std::optional<double> tilt_deg;  // head tilt instead of an up hint (world y, then rolled)
        double fov_deg = 24;             // full angle of view along fov_axis, for each viewport
        FovAxis fov_axis = FovAxis::Horizontal;
        // "fixed": fov_deg along fov_axis in every viewport. "fit": each
        // viewport's angle spans its smaller side and frames the model's
        // bounding sphere about the point it turns about (scene/frame.hpp,
        // stage_matrices), so a wide cell shows the whole aircraft and a
        // model of any size fills its cell alike; fov_deg and fov_axis are
        // then not used. Fit by default; a scenario (or --set) that gives
        // fov_deg or fov_axis without framing is fixed, at the angle given.
        enum class Framing { Fixed, Fit };
        Framing framing = Framing::Fit;
        double near = 0.1;
        double far = 100;
        friend bool operator==(const ObserverSettings&, const ObserverSettings&) = default;
    };
    // The observer moves on a circle about the COI, over the top, across the
    // frames: frame i of n is at angle from + (to - from) i / (n - 1), measured
    // from the plane's horizontal axis (+x for xy, +z for yz) toward +y, so 90
    // is straight over the COI. observer.eye is ignored while an arc is set.
    struct ObserverArc {
        double from_deg = 0;
        double to_deg = 180;
        double radius = 6;
        ArcPlane plane = ArcPlane::YZ;
        friend bool operator==(const ObserverArc&, const ObserverArc&) = default;
    };
    struct Image {
        int width = 1280;
        int height = 720;
        int samples = 4;  // MSAA samples per pixel: 1, 2, 4 or 8
        Rgba background{0x20 / 255.0, 0x24 / 255.0, 0x2a / 255.0, 1.0};  // "#20242a"
        bool transparent = false;  // write the background's alpha (PNG with transparency)
        // The print resolution in dots per inch ((0, 100000]): recorded in
        // a PNG's pHYs chunk, and what sizes in points (label_size "9pt")
        // are turned into pixels with. None: no print size.
        std::optional<double> dpi;
        friend bool operator==(const Image&, const Image&) = default;
    };
    struct Overlays {
        bool labels = true;         // method name and t in each viewport
        bool world_axes = true;     // world x, y, z at the origin
        bool ground_grid = false;   // a grid in the plane y = 0
        bool local_axes = true;     // the aircraft's own axes
        bool key_ghosts = true;     // faint copies at the two keys
        bool nose_path = true;      // the path the nose tip traces from t = 0 to 1
        bool rotation_axis = true;  // the axis of the rotation from K0 to the current orientation
        // Every label of a frame has one size, in pixels per em (4 to 400),
        // or in points when label_size_unit says so ("9pt" in a file: 9 *
        // image.dpi / 72 pixels, which must come to 4 to 400); none: the
        // image height / 40 (18 at 720 rows) and at least 12, made smaller
        // (down to 9) where the longest label would not fit its viewport.
        std::optional<double> label_size;
        // The labels' colour; none ("auto"): light or dark, whichever
        // contrasts more with the background.
        std::optional<Rgba> label_color;
        // The overlay lines' width in pixels (0.5 to 64), or in points
        // ("0.75pt", with image.dpi); none: 1.5 per 720 rows of the image,
        // at least 1.
        std::optional<double> line_width;
        // What label_size and line_width are given in. (Set fields by name:
        // positional initialisation of this struct breaks as fields join it.)
        SizeUnit label_size_unit = SizeUnit::Pixels;
        SizeUnit line_width_unit = SizeUnit::Pixels;
        // The fixed-angle method's viewport shows its angles as a gimbal
        // (scene/gimbal_rings.hpp): three rings, each labelled with its
        // angle, and a GIMBAL LOCK banner when two coincide.
        bool gimbal_rings = false;
        // A vertex of the model (an index into every primitive's positions
        // in turn) marked with a cross in every viewport, where each method
        // puts it: the viewer's Ctrl+click pick, drawn by attitude shot of
        // its export as on screen. None: no mark.
        std::optional<int> picked_vertex;
        friend bool operator==(const Overlays&, const Overlays&) = default;
    };
    struct Lighting {
        Vec3 direction{0.4, 1.0, 0.6};  // world space, from the scene toward the light; any length
        double ambient = 0.25;          // 0..1
        friend bool operator==(const Lighting&, const Lighting&) = default;
    };
    struct Golden {
        // From measurements (docs/golden.md): re-renders and other
        // LP_NUM_THREADS give identical bytes, while a key off by half a
        // degree changes 0.09 % of pixels and a 10-degree light change moves
        // pixels by up to 14 levels, which looser defaults let through.
        int per_pixel_threshold = 2;  // a pixel differs when a channel differs by more (0..255)
        double max_differing_fraction = 0.0002;  // at most this fraction of pixels may differ
        double min_ssim = 0.999;                 // and the SSIM must be at least this
        friend bool operator==(const Golden&, const Golden&) = default;
    };

    // The moon-orbit round-off experiment (chapter section 2.1.8, Figures 2.11
    // to 2.13; math/roundoff.hpp). When present, attitude shot draws one
    // viewport per approach instead of the interpolation methods; keys,
    // methods, t, layout and the observer are not used.
    struct Roundoff {
        long frames = 100000;        // simulated animation frames, 1 .. 10^7
        int frames_per_orbit = 360;  // 3 .. 10^6
        RoundoffPrecision precision = RoundoffPrecision::Float;
        bool orthonormalize =
            false;  // update-matrix only: the chapter's cross-product fix every frame
        std::vector<OrbitApproach> approaches{OrbitApproach::TransformPoints,
                                              OrbitApproach::UpdateMatrix,
                                              OrbitApproach::RebuildFromAngle};
        // Every departure from the exact orbit except the moon's place along it
        // (distance from the earth, size, shear, scatter) is drawn this many
        // times larger; 1 draws the run as it is.
        double magnify = 100;
        friend bool operator==(const Roundoff&, const Roundoff&) = default;
    };

    std::string name;
    std::string description;
    Model model;
    Keys keys;
    std::vector<Method> methods = std::vector<Method>(kFiveMethods.begin(), kFiveMethods.end());
    // The orientation curves through the keys (SPEC section 9), shown after
    // the methods: bezier-slerp, squad, rotation-spline, fixed-catmull-rom,
    // gltf-step, gltf-linear. With two keys each is a curve through two keys.
    std::vector<Curve> curves;
    AxisOrder order = AxisOrder::xyz();  // for fixed and euler lerp
    bool long_way = false;               // slerp and nlerp take the path longer than 180 degrees
    // Exactly one of t and frames is in effect: with frames, t is empty and the
    // t values are i / (frames - 1).
    std::vector<double> t{0.5};
    std::optional<int> frames;
    Layout layout = Layout::Row;
    ObserverSettings observer;
    std::optional<ObserverArc> observer_arc;
    Image image;
    Overlays overlays;
    Lighting lighting;
    Golden golden;
    std::optional<Roundoff> roundoff;

    friend bool operator==(const Scenario&, const Scenario&) = default;
};

// Parses and validates a scenario. `source_name` starts every message, which
// then gives the JSON path and the problem:
//   "shot.json: $.observer.fov_deg: 200 is out of range (must be in (0, 180))".
// Unknown fields, duplicate fields, wrong types and bad values are errors. A
// relative model path is resolved against `base_folder` (empty: left as is).
Result<Scenario> parse_scenario(std::string_view json_text, const std::string& source_name,
                                const std::string& base_folder);

// Reads a regular file of at most 1 MiB and parses it with the file's folder
// (made absolute) as the base folder; messages start with `path`.
Result<Scenario> load_scenario_file(const std::string& path);

// Every field written out, keys through to_spec, so that parse_scenario of the
// result gives back an equal Scenario (the model path is written resolved).
// Keys that are not set are left out, and such a file does not parse.
std::string to_json(const Scenario& scenario);

// One command-line override, `--set KEY=VALUE`, with KEY a dotted field path
// ("observer.eye", "keys.from", "image.width", "t", "methods", ...) and VALUE
// as on the command line: numbers and vectors comma-separated
// ("observer.eye=0,1,-5"), lists comma-separated ("methods=slerp,fixed",
// "t=0,0.5,1"), booleans true or false, "model.scene=null", "observer_arc=none",
// "roundoff=none".
// Shorthands: "background" for image.background, "size=WxH" for the image size.
// Setting t clears frames and the reverse; setting observer.up clears
// observer.tilt_deg and the reverse; setting an observer_arc field creates the
// arc with its defaults first, and a roundoff field the roundoff section. The
// value is checked by the rules of the file, and the scenario as it then
// stands by the rules between fields, so overrides
// apply in order ("--set observer.far=500 --set observer.near=200"). On error
// the scenario is unchanged and the message starts "--set KEY: ".
Result<bool> apply_override(Scenario& scenario, const std::string& key, const std::string& value);

// The same for "KEY=VALUE" as typed after --set.
Result<bool> apply_override(Scenario& scenario, const std::string& assignment);

// Several overrides taken as one command line: each value is checked as
// apply_override checks it, in order, but the rules between fields only once
// all are in, so the order they were typed in (and shorthand options before
// --set ones) does not matter: "--layout single --set methods=slerp" is one
// slerp viewport. A disagreement left at the end is reported as
// apply_override would have reported it for the first override after which
// the fields stopped agreeing. `named`: how a message names the override,
// the option as typed ("--size 100000x100000") in place of "--set size";
// empty: "--set KEY". On error the scenario is unchanged.
struct Override {
    std::string key, value;
    std::string named;
};
Result<bool> apply_overrides(Scenario& scenario, const std::vector<Override>& overrides);
// "KEY=VALUE" as typed after --set, split (the message apply_override gives
// for a missing '=').
Result<Override> parse_override(const std::string& assignment);

// The dotted keys apply_override accepts, for --help.
std::vector<std::string> override_keys();

// What a renderer checks before drawing: both keys set (a round-off scenario
// needs none), and keys.animation read (scene::read_animation_keys). A parsed file always passes; a
// default Scenario with overrides may not.
Result<bool> check_complete(const Scenario& scenario);

// ---- presets ----------------------------------------------------------------

// What attitude shot and attitude view show when given no scenario: the
// default Scenario with the chapter's gimbal-lock keys, fixed xyz (0, 90, 0)
// to (90, 45, 90), and the five methods.
Scenario bundled_comparison();

// The chapter's examples, each a file NAME.json in assets/scenarios/.
std::vector<std::string> preset_names();
Result<Scenario> load_preset(const std::string& name, const std::string& presets_folder);

// ---- helpers for the renderers ------------------------------------------------

// The keys as a sequence: keys.sequence, or the two keys at times 0 and 1
// (where every piecewise method at time t is the two-key method at t).
// Empty when a key is not set.
std::vector<Keyframe> keyframes(const Scenario& scenario);

// Sets keys.sequence (it must pass sequence_problem) and keys.from / keys.to
// to its first and last keys; the keys are then authored: keys.animation and
// keys.tangents are cleared, and gltf-cubicspline (which needs the tangents)
// leaves curves.
void set_sequence(Scenario& scenario, std::vector<Keyframe> keys);

// The time a t value stands for: the first key's time + t (last - first);
// t itself for two keys.
double sequence_time(const Scenario& scenario, double t);

// The ids a scenario's curves field accepts, for messages and --help.
std::string curve_list_text();

// "TIME:SPEC;TIME:SPEC;..." as --set keys= takes it (a spec holds commas and
// colons but no semicolon); messages name the key by its index.
Result<std::vector<Keyframe>> parse_keyframes(const std::string& text);

// The t values in order: t, or i / (frames - 1) for i = 0 .. frames - 1.
std::vector<double> t_values(const Scenario& scenario);

// A size given in `unit` in pixels of the image: points are value * dpi / 72
// (a scenario with a size in points has image.dpi: check_complete).
double size_in_pixels(double value, SizeUnit unit, std::optional<double> dpi);
// The scenario's overlays with label_size and line_width in pixels (what a
// frame is drawn with).
Scenario::Overlays overlays_in_pixels(const Scenario& scenario);

// The observer for frame `frame` (an index into t_values): observer.eye, or the
// point on observer_arc; the up hint or the head tilt.
Observer observer_for_frame(const Scenario& scenario, std::size_t frame);

// The view volume for a viewport of the given aspect (width / height).
Perspective perspective_for(const Scenario& scenario, double aspect);

InterpolationOptions interpolation_options(const Scenario& scenario);

// Names of the round-off approaches and precisions as scenario files write
// them: "transform-points", "update-matrix", "rebuild-from-angle"; "float",
// "double".
std::string_view approach_id(OrbitApproach approach);
std::string_view precision_id(RoundoffPrecision precision);

// The simulated frame counts of a round-off scenario's images: its frames
// alone, or with `frames` (a sequence of n images) round(i / (n - 1) * frames)
// for i = 0 .. n - 1, starting at the initial placement. Empty without a
// roundoff section.
std::vector<long> roundoff_frames(const Scenario& scenario);

}  // namespace attitude
