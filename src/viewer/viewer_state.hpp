// CHANGED: kRoundoffPresetName is now "round-off", the core preset
// (assets/scenarios/round-off.json, a scenario with a roundoff section), no
// longer a viewer-only "moon-roundoff"; preset_guides() has exactly one entry
// per preset_names(). Round-off scenarios are held beside the interpolation
// state (roundoff_scenario()). Everything else only grew.
//
// The teaching viewer's state and commands (issue 6), apart from any UI: no
// window, no GPU, no ImGui. The window code reads this state, draws it, and
// turns mouse and keyboard input into the calls below; everything here is
// unit-tested on the CPU (tests/viewer/).
//
// The Scenario (core/scenario.hpp) is the single source of truth for what is
// drawn: keys, methods, order, long way, observer, overlays, image. What only
// the viewer has (t, playback, selection, editing forms, pick, messages) lives
// beside it in ViewerState. exported_scenario() is the frame on screen as a
// scenario: scene::Shot of state.exported_scenario() plans what the window
// draws, and `attitude shot` renders the exported file identically.
//
// Map of this header:
//   Message                     a small plain type
//   KeyForms, key editing       one key in every representation; set from any
//   Playback                    t, play/pause, loop/ping-pong, speed, stepping
//   MethodReadout, MethodPlot   what each method gives at t, and over t
//   observer navigation         orbit, pan, zoom as pure functions of pixels
//   picking                     the vertex under the mouse through the pipeline
//   gimbal rings                the fixed-angle method's three rings
//   presets, round-off          the chapter's presets with what to look for;
//                               the moon experiment as plot data
//   Command, Shortcut           every keyboard command, for the F1 help
//   ViewerState                 the whole state and its commands
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "core/scenario.hpp"
#include "math/arcball.hpp"
#include "math/interpolate.hpp"
#include "math/orientation.hpp"
#include "math/pipeline.hpp"
#include "math/roundoff.hpp"
#include "math/sequence.hpp"
#include "scene/draw_types.hpp"
#include "scene/gimbal_rings.hpp"

namespace attitude::viewer {

// The last thing worth telling the user: a refused edit, a model that did not
// load, the fallback an observer edit took. The window shows it in a status
// line; each command that fails sets an Error, some successes set an Info.
struct Message {
    enum class Level { None, Info, Error };
    Level level = Level::None;
    std::string text;
};

// ---- key editing ------------------------------------------------------------

// One key read in every representation. `authored` is the form the methods use
// (SPEC section 4): editing a form makes it the authored one, and the others
// are then re-read from it (conversions of math/rotation.hpp, canonical where
// the authored form is another). Angles are degrees where people type them.
struct KeyForms {
    Representation authored = Representation::Quaternion;
    std::string spec;                   // core/orientation_spec.hpp text, e.g. "fixed:xyz:0,90,0"
    AxisOrder order;                    // the order `fixed` and `euler` are read in
    std::array<double, 3> fixed_deg{};  // fixed angles a, b, c in `order`
    std::array<double, 3> euler_deg{};  // Euler angles a, b, c in `order`
    Vec3 axis{1, 0, 0};  // axis-angle: unit axis and angle in degrees, [0, 180] unless authored
    double angle_deg = 0;
    Quat quat;                     // w, x, y, z; unit
    Vec3 exp_map;                  // radians, |v| <= pi
    Mat3 matrix;                   // the rotation matrix (an authored matrix as given)
    Vec3 look_direction{0, 0, 1};  // where the nose (+z) points: matrix column 2
    Vec3 look_up{0, 1, 0};         // the up hint: authored, or matrix column 1
};

KeyForms key_forms(const Orientation& key, AxisOrder order);

// Builders for each representation. Each validates and returns the key in that
// authored form, or an error naming the problem ("axis-angle: the axis is
// zero"); on error the caller's key stays as it was. Not finite input is
// refused everywhere.
Result<Orientation> key_from_fixed(AxisOrder order, std::array<double, 3> degrees);
Result<Orientation> key_from_euler(AxisOrder order, std::array<double, 3> degrees);
Result<Orientation> key_from_axis_angle(Vec3 axis, double angle_deg);  // axis != 0, normalised
Result<Orientation> key_from_quat(Quat q);  // q != 0, normalised, sign kept
Result<Orientation> key_from_exp_map(Vec3 v_radians);
Result<Orientation> key_from_matrix(const Mat3& m);               // a rotation within 1e-6
Result<Orientation> key_from_look(Vec3 direction, Vec3 up_hint);  // non-zero, not parallel
Result<Orientation> key_from_spec(std::string_view spec);         // the spec language

// ---- forms edited as a whole
// A form of several numbers (a quaternion's four, a matrix's nine, the nose
// and up hint, the observer's eye, COI and up) is edited as a draft: typing,
// and Tab between its fields, change only the draft; Enter or Apply hands
// all of it over at once (a new matrix cannot be typed one row at a time:
// each row alone would make a non-rotation, and a quaternion renormalised
// after each component would undo the next). A refusal stays beside the
// form with the draft as it was typed.
//
// The fields hold text, read through the one number grammar of the spec
// language and scenario files (core/numbers.hpp) when the draft is applied:
// "1e-3" is 0.001 and "1E13" 1e13, while "1-3", "-" or "1.2.3" are refused
// naming the field. A field not typed into keeps the full-precision number
// it stands for (its text shows six digits of it).
struct FormDraft {
    std::vector<double> values;      // the numbers the fields stand for
    std::vector<std::string> texts;  // what the fields show, as typed
    std::vector<bool> typed;         // typed into since the draft last followed
    bool edited = false;             // typed into since the last apply or revert
    std::string refusal;             // why the last apply was refused, or empty

    // While not edited the draft shows `current` (a drag in the ball or a
    // preset moves the key under it).
    void follow(std::vector<double> current);
    // The text of field `field` as the user left it.
    void type(std::size_t field, std::string text);
    void edit() { edited = true; }
    void revert() { edited = false, refusal.clear(); }
    // The numbers to apply: the typed fields read by parse_number, the others
    // as they were. `names` names each field for the message ("EYE x:
    // '1.2.3' is not a number"); the first that does not read is refused.
    Result<std::vector<double>> read(const std::vector<std::string>& names) const;
    // Accepted: the draft follows the key again; refused: it keeps what was
    // typed and says why.
    void applied(const Result<bool>& result) {
        if (result)
            revert();
        else
            refusal = result.error().message;
    }
};

// The names of a form's fields, for FormDraft::read's messages: quaternion
// "quaternion w" ... "quaternion z"; "matrix row 0 column 0" ...; look
// "nose along x" ... "up hint z"; the observer "EYE x" ... "UP z".
std::vector<std::string> form_field_names(Representation r);
std::vector<std::string> observer_field_names();

// The numbers a key's form shows, in its fields' order: quaternion w, x, y,
// z; matrix row by row; look: the nose direction, then the up hint. Empty for
// the other forms (their fields apply while they are dragged).
std::vector<double> key_form_values(const KeyForms& forms, Representation r);
// The key those numbers make, through the builders above; a count that is
// not the form's is refused.
Result<Orientation> key_from_form(Representation r, const std::vector<double>& values);
// A refused matrix form (nine numbers, row by row) that is nearly a rotation,
// as one typed with four or five digits is: the rotation nearest it (the
// Frobenius norm), offered beside the refusal, row by row. None when the
// numbers are not finite, the determinant is not positive, the nearest
// rotation is not unique, or the matrix is further from it than
// kNearRotationOffer (a typo, not rounding: nothing to guess).
inline constexpr double kNearRotationOffer = 0.05;
std::optional<std::vector<double>> nearest_rotation_offer(const std::vector<double>& matrix_rows);

// The same rotation as `q`, written in `representation` (the arcball and
// "copy into key" keep a key's authored form): fixed/euler in `order`, look
// with the new matrix's column 1 as the up hint.
Orientation key_in_representation(Quat q, Representation representation, AxisOrder order);

// ---- time -------------------------------------------------------------------

enum class LoopMode {
    Once,      // play from t to 1 and stop
    Loop,      // 1 wraps to 0
    PingPong,  // bounce between 0 and 1
};
std::string_view loop_mode_name(LoopMode mode);  // "once", "loop", "ping-pong"

// t and how it moves. At speed 1 one pass from 0 to 1 takes seconds_per_pass.
class Playback {
  public:
    static constexpr double kDefaultSecondsPerPass = 4.0;
    static constexpr double kMinSpeed = 0.01, kMaxSpeed = 100.0;

    double t() const { return t_; }
    bool playing() const { return playing_; }
    LoopMode loop_mode() const { return loop_; }
    double speed() const { return speed_; }
    int frames_per_second() const { return fps_; }
    bool moving_forward() const { return forward_; }  // ping-pong's current direction

    void set_t(double t);  // clamped to [0, 1]; NaN is ignored
    void play();           // in Once mode at t = 1, starts again from 0
    void pause() { playing_ = false; }
    void toggle_play() { playing_ ? pause() : play(); }
    void set_loop_mode(LoopMode mode) { loop_ = mode; }
    void set_speed(double speed);         // clamped to [kMinSpeed, kMaxSpeed]; NaN ignored
    void set_frames_per_second(int fps);  // clamped to [1, 1000]
    // How long one pass takes at speed 1: kDefaultSecondsPerPass for two
    // keys, a sequence's own duration (its keys' times are seconds, as in
    // glTF), clamped to [0.25, 3600]; NaN is ignored.
    double seconds_per_pass() const { return seconds_per_pass_; }
    void set_seconds_per_pass(double seconds);

    // Moves t by dt seconds of play (nothing while paused, for dt <= 0 or not
    // finite). Once stops at 1; Loop wraps; PingPong reflects at 0 and 1 any
    // number of times. t never leaves [0, 1], for any dt.
    void advance(double dt_seconds);
    // One frame (1 / frames_per_second seconds at the current speed) forward
    // (+1) or back (-1), clamped to [0, 1], and pauses.
    void step_frame(int direction);
    // The change in t that one step_frame makes.
    double frame_step() const;

  private:
    double t_ = 0.5;
    bool playing_ = false;
    LoopMode loop_ = LoopMode::PingPong;
    double speed_ = 1.0;
    int fps_ = 60;
    bool forward_ = true;
    double seconds_per_pass_ = kDefaultSecondsPerPass;
};

// ---- readouts and plots -----------------------------------------------------

// What one method (or curve) gives at the current t (the panel "per method").
struct MethodReadout {
    Method method = Method::Slerp;
    std::optional<Curve> curve;  // a curve through the keys instead of `method`
    Mat3 matrix;                 // the raw result: not a rotation for matrix lerp
    double determinant = 1;
    double orthonormality_error = 0;  // ‖MᵀM − I‖_F
    // The rest describe `quat`: the result's rotation, for matrix lerp its
    // nearest rotation (is_nearest_rotation, and nearest_rotation_unique as
    // math/rotation.hpp's nearest_rotation says).
    Quat quat;
    bool is_nearest_rotation = false;
    bool nearest_rotation_unique = true;
    std::array<double, 3> fixed_deg{};  // fixed angles in the scenario's order
    AxisOrder order;
    Vec3 axis{1, 0, 0};  // canonical axis-angle, angle in [0, 180]
    double angle_deg = 0;
    Vec3 exp_map;                   // radians
    double degrees_from_slerp = 0;  // rotation angle between this and slerp at the same t
    std::size_t segment = 0;        // keys segment and segment + 1
    double angular_speed_deg =
        0;  // |angular velocity|, degrees per unit of the keys' time (Sequence::sample)
};

MethodReadout method_readout(Method method, const Orientation& k0, const Orientation& k1, double t,
                             const InterpolationOptions& options);
// The same for a sequence at the keys' time `time`, "slerp" being piecewise
// slerp; for two keys at times 0 and 1 it is method_readout at t = time.
MethodReadout sequence_readout(SequenceMethod shown, const Sequence& sequence, double time);

// A method sampled over t. t[i] = i / (samples - 1). Angular speed is in
// DEGREES PER UNIT t, one value per interval [t[i], t[i+1]] (at speed_t[i],
// the interval's midpoint): the rotation angle between consecutive samples
// divided by the step. For slerp it is the constant angle between the keys.
// For a sequence t runs over the whole of it (the keys' time first + t
// (last - first)) and the speed is per unit of the keys' time.
struct MethodPlot {
    Method method = Method::Slerp;
    std::optional<Curve> curve;  // a curve through the keys instead of `method`
    std::vector<double> key_t;   // where each key is, in t (0 and 1 for two keys)
    std::vector<double> t;
    std::vector<double> degrees_from_slerp;  // per t
    std::vector<double> determinant;         // per t
    std::vector<double> speed_t;             // size samples - 1
    std::vector<double> angular_speed_deg;   // size samples - 1, degrees per unit t
};

MethodPlot method_plot(Method method, const Orientation& k0, const Orientation& k1,
                       const InterpolationOptions& options, int samples = 101);  // samples >= 2
MethodPlot sequence_plot(SequenceMethod shown, const Sequence& sequence, int samples = 101);

// One quantity's plot: every shown method's (and curve's) values over t on
// one set of axes, so that they are compared at a glance.
enum class PlotQuantity { AngularSpeed, DegreesFromSlerp, Determinant };
inline constexpr PlotQuantity kPlotQuantities[] = {
    PlotQuantity::AngularSpeed, PlotQuantity::DegreesFromSlerp, PlotQuantity::Determinant};
// The title with its unit: "angular speed (deg per unit t)", and for a
// sequence "(deg/s of the keys' time)"; "degrees from slerp" (a sequence:
// "from piecewise slerp"); "determinant".
std::string plot_title(PlotQuantity q, bool sequence);
// A method plot's values of the quantity, and the t each stands at.
const std::vector<double>& plot_values(const MethodPlot& p, PlotQuantity q);
const std::vector<double>& plot_times(const MethodPlot& p, PlotQuantity q);

// The y axis a quantity's curves are drawn on: from 0 (the determinant:
// from the lowest value when that is below 0) up to a round number (1, 2,
// 2.5 or 5 times a power of ten) at or above the highest value, and at
// least the quantity's own span (10 deg per unit t, 5 degrees, 1), so that a
// flat line reads as flat and a 0.1-degree wobble as small; `ticks` at the
// bottom, the middle and the top.
struct PlotAxis {
    double lo = 0, hi = 1;
    std::vector<double> ticks;
};
PlotAxis plot_axis(PlotQuantity q, const std::vector<MethodPlot>& plots);
double nice_ceiling(double v);  // the least 1, 2, 2.5 or 5 x 10^k at or above v; v > 0

// The value a plot's samples give at t (linear between samples, the ends
// held): what hovering over a plot reads out.
double plot_value_at(const MethodPlot& p, PlotQuantity q, double t);

// ---- observer navigation ------------------------------------------------------
// Pure functions of mouse deltas in pixels (x right, y down) and the viewport's
// size; each returns the new observer settings (fov, near, far, up kept).

// Orbit about the COI: a drag across the viewport's width turns the eye 180
// degrees about the world up (+y) through the COI (drag right: the eye goes
// left, the scene seems to turn right); across its height, 90 degrees of
// elevation. Elevation stays within ±kMaxOrbitElevationDeg, short of the poles
// where the up hint would be parallel to the view. Distance to the COI kept.
inline constexpr double kMaxOrbitElevationDeg = 85.0;
Scenario::ObserverSettings orbited(const Scenario::ObserverSettings& observer, double dx_px,
                                   double dy_px, int viewport_width, int viewport_height);

// Pan: EYE and COI move together in the view plane (u, v) so that the point at
// the COI follows the mouse: a drag of the viewport's fov-axis extent moves
// them by the visible width (or height) at the COI's distance.
Scenario::ObserverSettings panned(const Scenario::ObserverSettings& observer, double dx_px,
                                  double dy_px, int viewport_width, int viewport_height);

// Zoom: the distance from EYE to COI is multiplied by 0.9^steps (positive steps,
// e.g. mouse wheel up, come closer), along the view direction, and clamped to
// [kMinZoomDistance, 0.9 * far]. The COI stays.
inline constexpr double kMinZoomDistance = 0.05;
Scenario::ObserverSettings zoomed(const Scenario::ObserverSettings& observer, double steps);

// ---- picking ----------------------------------------------------------------

// A vertex under the mouse, with its coordinates in every space of the
// pipeline (math/pipeline.hpp; screen relative to the viewport's top left).
struct VertexPick {
    std::size_t vertex = 0;         // index into the list given
    Method method = Method::Slerp;  // the viewport's method (ViewerState::pick)
    std::optional<Curve> curve;     // or the viewport's curve
    double distance_px = 0;         // from the mouse, on screen
    PipelinePoint point;
};

// With `triangles` (indices into the vertices): the front-most triangle under
// the mouse, and of its three corners the one nearest the mouse on screen,
// however far that is, so that a click anywhere on the aircraft picks a
// vertex of the part clicked. Otherwise (no triangles, or none under the
// mouse): the vertex nearest the mouse within max_distance_px, among those
// inside the view volume (clip w > 0 and NDC within the volume), a tie
// within half a pixel going to the one nearer the eye. Mouse in frame
// pixels; `viewport` where the viewport lies in the frame.
std::optional<VertexPick> pick_vertex(std::span<const Vec3> object_vertices,
                                      const StageMatrices& stages, const Rect& viewport,
                                      double mouse_x, double mouse_y, double max_distance_px = 6.0,
                                      std::span<const std::array<std::uint32_t, 3>> triangles = {});

// ---- gimbal rings -------------------------------------------------------------
// The fixed-angle method's gimbal is plan content (scene/gimbal_rings.hpp,
// overlays.gimbal_rings): the viewer shows what attitude shot draws.
using scene::gimbal_rings;
using scene::GimbalRing;
using scene::GimbalRings;

// ---- presets and the round-off experiment -------------------------------------

// A menu entry: a preset scenario (assets/scenarios/NAME.json), the moon
// round-off experiment among them (is_roundoff: its scenario has a roundoff
// section), each with a paragraph saying what to look for.
struct PresetGuide {
    std::string name;   // the file name without .json
    std::string title;  // for the menu
    std::string what_to_look_for;
    bool is_roundoff = false;
};
inline constexpr std::string_view kRoundoffPresetName = "round-off";
// One per preset of core's preset_names(), in its order.
const std::vector<PresetGuide>& preset_guides();
const PresetGuide* find_preset_guide(std::string_view name);  // nullptr when unknown

// The chapter's moon (section 2.1.8, Figures 2.11 to 2.13) as plot data: the
// three approaches in float and in double, and the matrix-update approach with
// the per-frame orthonormalisation on: eight series of samples over frames.
struct RoundoffSeries {
    OrbitApproach approach = OrbitApproach::TransformPoints;
    bool single_precision = false;  // float, else double
    bool orthonormalized = false;   // UpdateMatrix with orthonormalize_each_frame
    std::string label;              // "update matrix, float, orthonormalised"
    std::vector<OrbitSample> samples;
};
struct RoundoffExperiment {
    OrbitSetup setup;
    std::vector<RoundoffSeries> series;
};
RoundoffExperiment run_roundoff_experiment(const OrbitSetup& setup = {});
// The setup of a scenario's roundoff section (frames, frames per orbit; 100
// samples over the run), for run_roundoff_experiment.
OrbitSetup orbit_setup_for(const Scenario::Roundoff& roundoff);

// ---- commands and shortcuts ----------------------------------------------------

enum class Command {
    TogglePlay,
    StepForward,
    StepBack,
    CycleLoopMode,
    SpeedUp,
    SlowDown,
    GoToStart,
    GoToEnd,
    SelectKey0,
    SelectKey1,
    SwapKeys,
    CopyToKey0,
    CopyToKey1,  // the selected method's result at t (selected_method())
    ToggleLongWay,
    Reset,
    ResetView,
    ToggleGimbalRings,
    ToggleHelp,
    Screenshot,
    ExportScenario,  // the window does these; run() only records the request
    // Methods on and off, in kAllMethods order; the fixed-angle order; the
    // method the readouts, copy and picking use.
    ToggleMatrixLerp,
    ToggleFixedLerp,
    ToggleAxisAngleLerp,
    ToggleSlerp,
    ToggleExpMapLerp,
    ToggleMatrixLerpOrtho,
    ToggleEulerLerp,
    ToggleNlerp,
    CycleOrder,
    SelectNextMethod,
    // The keyboard's way to the selected key (K0 <-> K1); the Keys panel's
    // tabs select one directly (SelectKey0, SelectKey1: menu-only).
    SwitchKey,
    // Requests for the window, recorded like Screenshot (take_request()).
    ScreenshotWithPanels,
    NextPreset,
    PreviousPreset,
    // The docked columns on and off (dock_layout): the frame takes the room.
    ToggleLeftColumn,
    ToggleRightColumn,
    // The panels' scale a step up and down (the window rebuilds its font).
    LargerPanels,
    SmallerPanels,
    Quit,  // keep last: kCommandCount counts up to here
};
inline constexpr int kCommandCount = static_cast<int>(Command::Quit) + 1;

// The single table of keyboard shortcuts: the window matches a key press
// against `keys` ("Space", "Right", "Shift+F12", "Ctrl+E", "1") and has no
// bindings of its own; the F1 overlay lists exactly these. No two share a
// key and modifiers (tests/viewer/test_commands.cpp).
struct Shortcut {
    Command command;
    std::string_view keys;
    std::string_view description;
};
std::span<const Shortcut> shortcuts();
// The commands with no shortcut, and where the window offers them instead.
// Every Command is in exactly one of shortcuts() and menu_only_commands().
struct MenuOnlyCommand {
    Command command;
    std::string_view where;
};
std::span<const MenuOnlyCommand> menu_only_commands();

// ---- the window's layout -----------------------------------------------------------

// The docked layout (issue 13): the left column (the attitude panel), the
// right column (Why), the status strip under the frame between them, and
// the frame itself, where the viewports go: nothing the frame shows is
// under a panel. Column widths are the user's (dragging a column's inner
// edge) clamped to [kMinColumn, kMaxColumnShare of the window] in points
// times ui_scale; a hidden column takes no room. When kMinColumn at the UI
// scale is more than kMaxColumnShare of the window (a projector's 1.5 or 2
// in a window narrower than about 1500 pixels), two columns would cut their
// panels off or leave the frame a sliver: one column is shown instead, up
// to kMaxOneColumnShare of the window, and with both columns on it holds the
// right column's panels under the left's (one_column). Rectangles in window
// pixels, y down.
struct DockLayout {
    Rect left, right, status, frame;  // an empty rect for a hidden column
    bool one_column = false;          // the right column's panels are in the left one
    double column_share = 0.3;        // the widest a column may be dragged, a share of the window
};
struct DockRequest {
    int window_width = 1600, window_height = 900;  // pixels
    double ui_scale = 1;                           // pixels per point of the panels
    bool left_shown = true, right_shown = true;
    double left_width = 430, right_width = 440;  // points, as the user left them
};
// kMinColumn: the narrowest column (points) in which no panel cuts its
// content off (`attitude view --print-fields` says when one does; at scale 1
// the right column cuts at 288 pixels and fits at 307).
// kStatusHeight: the status line, its sparkline and two lines of messages
// (more scroll), so that a message does not move the frame.
inline constexpr double kMinColumn = 300, kMaxColumnShare = 0.3, kMaxOneColumnShare = 0.6,
                        kStatusHeight = 96;
DockLayout dock_layout(const DockRequest& request);
bool overlaps(const Rect& a, const Rect& b);  // share an interior point

// ---- the state ------------------------------------------------------------------

class ViewerState {
  public:
    // A state showing `scenario` (its keys must be set: check_complete). t
    // starts at its first t value; an observer arc is followed (see below).
    // `reset()` comes back here.
    static Result<ViewerState> from_scenario(const Scenario& scenario);
    // The default: builtin aircraft, keys fixed:xyz:0,0,0 and
    // fixed:xyz:90,45,90 (the chapter's pair), the five methods.
    ViewerState();

    const Scenario& scenario() const { return scenario_; }

    // ---- open, reset, presets, export
    Result<bool> open_scenario_file(const std::string& path);  // on error nothing changes
    Result<bool> open_preset(const std::string& name, const std::string& presets_folder);
    // A scenario with a roundoff section (the round-off preset, or such a
    // file) does not replace the keys and methods: it is held beside them and
    // roundoff_active() is set until another scenario or preset is opened or
    // close_roundoff() is called. While active, exported_scenario() is that
    // scenario (image size = frame size), and reset() keeps it.
    bool roundoff_active() const { return roundoff_.has_value(); }
    const Scenario* roundoff_scenario() const { return roundoff_ ? &*roundoff_ : nullptr; }
    void close_roundoff() { roundoff_.reset(); }
    // The eight series (run_roundoff_experiment) for the active round-off
    // scenario's frames, or for OrbitSetup{} when none is active.
    RoundoffExperiment roundoff_experiment() const;
    const std::string& preset_name() const { return preset_name_; }  // "" when not from a preset
    void reset();       // back to the scenario or preset it was opened with, t included
    void reset_view();  // only the observer back to it

    // The frame on screen as a scenario: t = [current t], no frames, no arc
    // (its eye is the current one), layout auto (the rows and columns that
    // suit the frame's shape; single when it was single and one method or
    // curve is on), image size = frame size, fov_axis cell_fov_axis(); once
    // the keys, methods, curves, order, long way or model differ from what
    // was opened, the name gets "-edited" and the description says so.
    // to_json of it parses back to an equal Scenario.
    Scenario exported_scenario() const;
    std::string exported_json() const;

    // ---- the frame's size (what the docked columns leave of the window:
    // dock_layout), clamped to [16, 8192]
    void set_frame_size(int width, int height);
    // The model's radius about the origin (ModelRef::radius_about_origin): what
    // observer.framing "fit" frames in stages_for, as the frame's plan does.
    void set_model_radius(double radius) { model_radius_ = radius; }
    int frame_width() const { return scenario_.image.width; }
    int frame_height() const { return scenario_.image.height; }
    // Each method's viewport in the frame: scene::layout_cells of
    // exported_scenario() (auto: row by row in the methods' order, then the
    // curves'), in the frame's pixels.
    struct ViewportCell {
        Rect rect;
        Method method;
        std::optional<Curve> curve;  // the methods' cells first, then the curves'
    };
    std::vector<ViewportCell> viewport_cells() const;
    // The stages of a viewport of exported_scenario() showing `rotation`:
    // scene::stage_matrices, what the plan gives its draws.
    StageMatrices stages_for(const Rect& viewport, const Mat3& rotation) const;
    // The axis the observer's angle of view spans in exported_scenario():
    // for a row, each cell's smaller side (horizontal for the tall cells of
    // a row), so that every cell sees at least fov_deg across and up,
    // whatever the scenario authored (a grid's vertical angle was for its
    // wide cells); a single viewport keeps the scenario's own axis.
    FovAxis cell_fov_axis() const;

    // ---- keys: two (K0 at t = 0, K1 at t = 1), or a keyframe sequence
    // (Scenario::Keys::sequence) of key_count() keys at their times, where t
    // runs over the whole sequence. Indices below are clamped to the keys.
    int key_count() const;
    bool is_sequence() const { return !scenario_.keys.sequence.empty(); }
    const Orientation& key(int index) const;
    double key_time(int index) const;  // 0 and 1 for two keys
    double current_time() const;       // the keys' time the current t stands for
    Sequence sequence() const;         // the keys with the scenario's options
    int selected_key() const { return selected_key_; }
    void select_key(int index);
    // The timeline's edits. add_key_at_t: the selected method's result at t
    // becomes a key there (two keys become a sequence at times 0 and 1);
    // refused on a key's own time. delete_key: refused with two keys left.
    // set_key_time: refused unless finite and strictly between the
    // neighbours' times; set_key_time_text reads the time as typed, by the
    // spec grammar ("1e-3"), refusing text that is not one number. Each says
    // why in the message.
    Result<bool> add_key_at_t();
    Result<bool> delete_key(int index);
    Result<bool> set_key_time(int index, double time);
    Result<bool> set_key_time_text(int index, std::string_view typed);
    // The form each key's editor shows and the order its fixed/euler fields
    // use; the key's authored form is what counts for the methods.
    Representation editor_representation(int index) const;
    void set_editor_representation(int index, Representation r);
    AxisOrder editor_order(int index) const;
    void set_editor_order(int index, AxisOrder order);
    KeyForms key_forms_of(int index) const;  // key_forms(key(index), editor_order(index))
    // Set a key from a builder's result: on error the key is unchanged and
    // the message says why (prefixed "key 0: "). The editor then shows the
    // new authored form.
    Result<bool> set_key(int index, const Result<Orientation>& value);
    void swap_keys();
    // Method m's result at the current t into a key, written in that key's
    // current authored form. Matrix lerp's result is usually no rotation:
    // its nearest rotation is copied and the message says so (and whether it
    // was unique).
    Result<bool> copy_interpolated_to_key(Method m, int index);

    // ---- arcball drag on a key, in a view with `basis` (the key's own view or
    // the main one). begin, then update with each mouse position: the key is
    // the start key rotated (in world space) by the drag from the start point,
    // snapped to 15-degree steps of the drag's angle when `snap`. end() keeps
    // it, cancel() restores the start key.
    static constexpr double kArcballSnapDeg = 15.0;
    void begin_arcball(int key_index, const ArcballCircle& ball, const ViewBasis& basis,
                       double mouse_x, double mouse_y);
    void update_arcball(double mouse_x, double mouse_y, bool snap);
    void end_arcball();
    void cancel_arcball();
    bool arcball_active() const { return arcball_.has_value(); }

    // ---- time
    Playback& playback() { return playback_; }
    const Playback& playback() const { return playback_; }
    double t() const { return playback_.t(); }

    // ---- methods, curves and options
    bool curve_enabled(Curve c) const;
    void set_curve_enabled(
        Curve c, bool on);  // in kCurves order; gltf-cubicspline only with a file's tangents
    bool method_enabled(Method m) const;
    // Keeps the methods in kAllMethods order; refuses to turn off the last one.
    Result<bool> set_method_enabled(Method m, bool on);
    Method selected_method() const { return selected_method_; }  // for readouts, copy and picking
    void select_method(Method m) { selected_method_ = m; }
    void set_order(AxisOrder order) { scenario_.order = order; }  // fixed and euler lerp
    void set_long_way(bool long_way) { scenario_.long_way = long_way; }
    InterpolationOptions options() const { return interpolation_options(scenario_); }

    // ---- overlays: the scenario's, the gimbal rings among them (plan content)
    Scenario::Overlays& overlays() { return scenario_.overlays; }
    bool gimbal_rings_shown() const { return scenario_.overlays.gimbal_rings; }
    void show_gimbal_rings(bool on) { scenario_.overlays.gimbal_rings = on; }
    // The fixed-angle method's rings at the current t (its interpolated
    // fixed angles in the scenario's order).
    GimbalRings current_gimbal_rings() const;
    bool help_shown() const { return help_shown_; }
    void show_help(bool on) { help_shown_ = on; }

    // ---- the docked columns (dock_layout): shown or not, and their widths
    // in points as the user dragged them (the layout clamps them).
    bool left_column_shown() const { return left_column_shown_; }
    bool right_column_shown() const { return right_column_shown_; }
    void show_left_column(bool on) { left_column_shown_ = on; }
    void show_right_column(bool on) { right_column_shown_ = on; }
    void set_column_widths(double left_points, double right_points);  // non-finite values ignored
    DockRequest dock_request(int window_width, int window_height, double ui_scale) const;

    // ---- readouts and plots for every enabled method
    std::vector<MethodReadout> readouts() const;
    std::vector<MethodPlot> plots(int samples = 101) const;

    // ---- observer
    // A scenario's observer_arc (up-vector-flip) is kept and followed: the eye
    // is on the arc at the current t, as `attitude shot` puts frame i at its t.
    // Orbit, pan, zoom and set_observer take the camera off the arc first
    // (the eye stays where it is), and an Info message says so. Pan and
    // zoom on a fitted view fix the angle it shows first (an Info says so).
    bool observer_on_arc() const { return scenario_.observer_arc.has_value(); }
    Scenario::ObserverSettings current_observer() const;  // eye on the arc at t when on one
    void orbit(double dx_px, double dy_px, int viewport_width, int viewport_height);
    void pan(double dx_px, double dy_px, int viewport_width, int viewport_height);
    void zoom(double steps);
    // EYE, COI, UP typed in: refused when not finite, EYE == COI or UP == 0.
    // UP parallel to the view is accepted: the pipeline's fallback
    // (math/pipeline.hpp view_basis) replaces it, and an Info message says so.
    // Clears any head tilt.
    Result<bool> set_observer(Vec3 eye, Vec3 coi, Vec3 up);
    // observer.framing: "fit" frames the model in each viewport, "fixed"
    // keeps fov_deg (scene/frame.hpp, angle_framing_sphere).
    void set_framing(Scenario::ObserverSettings::Framing framing) {
        scenario_.observer.framing = framing;
    }
    std::optional<ViewBasis> view_basis_now() const;  // of the current observer

    // ---- picking in the frame (viewport_cells()), object vertices of the model
    // with the viewport's method's orientation at t; the result is kept.
    std::optional<VertexPick> pick(std::span<const Vec3> object_vertices,
                                   std::span<const std::array<std::uint32_t, 3>> triangles,
                                   double mouse_x, double mouse_y);
    // The pick is also the scenario's overlays.picked_vertex, so that the
    // frame plan marks it and the export draws it as the window does.
    const std::optional<VertexPick>& picked() const { return picked_; }
    void clear_pick() { set_pick(std::nullopt); }

    // ---- the model: a path is checked (a regular file, .gltf or .glb, any
    // case), then pending until the window has loaded it; then accept or
    // reject. On reject the previous model stays and the message says why.
    Result<bool> request_model(const std::string& path);
    const std::optional<std::string>& pending_model() const { return pending_model_; }
    void accept_pending_model();  // scenario.model.path = the pending path
    void reject_pending_model(const std::string& message);

    // ---- commands from the keyboard (shortcuts()); Screenshot,
    // ScreenshotWithPanels, ExportScenario, NextPreset, PreviousPreset and
    // Quit are recorded for the window: take_request() returns and removes
    // the oldest one not yet taken (several may come in one frame).
    Result<bool> run(Command command);
    std::optional<Command> take_request();

    // ---- messages
    const Message& message() const { return message_; }
    void clear_message() { message_ = {}; }

  private:
    Scenario scenario_;
    double model_radius_ = 0;  // set_model_radius
    Scenario opened_;          // what reset() comes back to
    std::string preset_name_;
    std::optional<Scenario> roundoff_;
    Playback playback_;
    double opened_t_ = 0.5;
    int selected_key_ = 0;
    // One per key (key_count()).
    std::vector<Representation> editor_representation_{Representation::Fixed,
                                                       Representation::Fixed};
    std::vector<AxisOrder> editor_order_{AxisOrder::xyz(), AxisOrder::xyz()};
    Method selected_method_ = Method::Slerp;
    bool help_shown_ = false;
    bool left_column_shown_ = true, right_column_shown_ = true;
    double left_column_width_ = 430, right_column_width_ = 440;
    struct ArcballDrag {
        int key_index = 0;
        Orientation start_key;
        ArcballCircle ball;
        ViewBasis basis;
        Vec3 start_point;
    };
    std::optional<ArcballDrag> arcball_;
    std::optional<VertexPick> picked_;
    void set_pick(std::optional<VertexPick> pick);
    std::optional<std::string> pending_model_;
    std::vector<Command> requests_;  // oldest first
    Message message_;

    void adopt(const Scenario& scenario);  // a newly opened scenario becomes state and reset target
    void write_key(int index, const Orientation& key);  // the key, the sequence's and from / to
    void reset_editors();  // one editor form and order per key, from the keys
    int clamped_key(int index) const { return std::clamp(index, 0, key_count() - 1); }
    void leave_arc();  // the camera off the arc, where it is now
    // An orbit's, pan's or zoom's observer, kept within the scenario's limits.
    void take_navigation(const Scenario::ObserverSettings& moved);
    // Fit framing becomes fixed at the angle the first cell shows, along
    // cell_fov_axis() (pan, zoom: scene::observer_at_shown_angle).
    void fix_fitted_angle();
    void set_error(std::string text);
    void set_info(std::string text);
};

}  // namespace attitude::viewer
