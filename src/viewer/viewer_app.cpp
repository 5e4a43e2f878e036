// The viewer's window loop and panels (docs/viewer.md). ViewerState
// (viewer_state.hpp) holds everything that is not UI; this file turns GLFW
// input into its commands, draws the plan scene::Shot makes of its scenario
// with render::Painter, and lays the Dear ImGui panels over the frame through
// Device::draw_ui.
//
// Map of this file:
//   Input, callbacks     GLFW events queued for the frame (keys, drops, wheel)
//   key names            GLFW keys as shortcuts() spells them
//   small helpers        files, numbers, matrices as ImGui tables
//   Viewer               the loop: input, panels, frame, screenshots, export
//     panels             keys, time, methods, overlays, readouts, plots,
//                        pipeline, observer, model, export, presets, help
#include "viewer/viewer_app.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_internal.h>  // the window's content extent, for note_overflow
#include <imgui_stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "model/gltf_loader.hpp"
#include "render/font_face.hpp"
#include "render/image.hpp"
#include "render/painter.hpp"
#include "scene/shot.hpp"
#include "viewer/imgui_draw.hpp"
#include "viewer/input_queue.hpp"
#include "viewer/screen_text.hpp"
#include "viewer/ui_platform.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {

namespace {

// ---- input ------------------------------------------------------------------

struct KeyPress {
    int key;
    int mods;
};

// Filled by the GLFW callbacks, emptied a frame's portion at a time
// (viewer/input_queue.hpp): ImGui 1.86 reads key and button states, so a
// press and release between two frames, or a second press, waits for the
// next frame instead of being lost. ImGui's own callbacks are not installed;
// feed_input() hands it each frame's events.
struct Input {
    InputQueue queue;
    std::vector<KeyPress> keys;  // this frame's presses and repeats, for the shortcuts
    std::vector<std::string> drops;
    double wheel = 0;
    bool activity = false;  // anything at all: the loop stops idling
};

Input& input_of(GLFWwindow* w) {
    return *static_cast<Input*>(glfwGetWindowUserPointer(w));
}
void queue_event(GLFWwindow* w, const InputEvent& e) {
    input_of(w).activity = true;
    input_of(w).queue.push(e);
}

void on_key(GLFWwindow* w, int key, int scancode, int action, int mods) {
    queue_event(w, InputEvent::key(key, scancode, action, mods, glfwGetTime()));
}
void on_char(GLFWwindow* w, unsigned int c) {
    queue_event(w, InputEvent::character(c, glfwGetTime()));
}
void on_drop(GLFWwindow* w, int count, const char** paths) {
    input_of(w).activity = true;
    for (int i = 0; i < count; ++i)
        input_of(w).drops.emplace_back(paths[i]);
}
void on_scroll(GLFWwindow* w, double dx, double dy) {
    queue_event(w, InputEvent::scroll(dx, dy, glfwGetTime()));
}
void on_cursor(GLFWwindow* w, double x, double y) {
    queue_event(w, InputEvent::cursor(x, y, glfwGetTime()));
}
void on_button(GLFWwindow* w, int button, int action, int mods) {
    queue_event(w, InputEvent::button(button, action, mods, glfwGetTime()));
}
void on_focus(GLFWwindow* w, int focused) {
    input_of(w).activity = true;
    ImGui_ImplGlfw_WindowFocusCallback(w, focused);
}
void on_cursor_enter(GLFWwindow* w, int entered) {
    input_of(w).activity = true;
    ImGui_ImplGlfw_CursorEnterCallback(w, entered);
}
void on_size(GLFWwindow* w, int, int) {
    input_of(w).activity = true;
}

// ---- key names, as shortcuts() writes them ("Space", "Shift+Right", "F1") ----

std::string base_key_name(int key) {
    if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z)
        return std::string(1, static_cast<char>('A' + (key - GLFW_KEY_A)));
    if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9)
        return std::string(1, static_cast<char>('0' + (key - GLFW_KEY_0)));
    if (key >= GLFW_KEY_F1 && key <= GLFW_KEY_F25)
        return "F" + std::to_string(key - GLFW_KEY_F1 + 1);
    switch (key) {
        case GLFW_KEY_SPACE:
            return "Space";
        case GLFW_KEY_LEFT:
            return "Left";
        case GLFW_KEY_RIGHT:
            return "Right";
        case GLFW_KEY_UP:
            return "Up";
        case GLFW_KEY_DOWN:
            return "Down";
        case GLFW_KEY_HOME:
            return "Home";
        case GLFW_KEY_END:
            return "End";
        case GLFW_KEY_PAGE_UP:
            return "PageUp";
        case GLFW_KEY_PAGE_DOWN:
            return "PageDown";
        case GLFW_KEY_TAB:
            return "Tab";
        case GLFW_KEY_ESCAPE:
            return "Escape";
        case GLFW_KEY_ENTER:
            return "Enter";
        case GLFW_KEY_BACKSPACE:
            return "Backspace";
        case GLFW_KEY_MINUS:
        case GLFW_KEY_KP_SUBTRACT:
            return "-";
        case GLFW_KEY_EQUAL:
            return "=";
        case GLFW_KEY_KP_ADD:
            return "+";
        case GLFW_KEY_LEFT_BRACKET:
            return "[";
        case GLFW_KEY_RIGHT_BRACKET:
            return "]";
        case GLFW_KEY_COMMA:
            return ",";
        case GLFW_KEY_PERIOD:
            return ".";
        case GLFW_KEY_SLASH:
            return "/";
        default:
            return "";
    }
}

std::string key_name(int key, int mods) {
    std::string base = base_key_name(key);
    if (base.empty()) return "";
    std::string name;
    if (mods & GLFW_MOD_CONTROL) name += "Ctrl+";
    if (mods & GLFW_MOD_ALT) name += "Alt+";
    if (mods & GLFW_MOD_SHIFT) name += "Shift+";
    return name + base;
}

bool same_key_name(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(a[i])) !=
            std::tolower(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}

// The mouse, for the F1 overlay (the keys are all shortcuts()).
struct MouseBinding {
    std::string_view action, description;
};
constexpr MouseBinding kMouseBindings[] = {
    {"left drag", "orbit the observer about the COI (in empty space)"},
    {"middle drag, Shift+left drag", "pan EYE and COI together"},
    {"wheel", "zoom toward the COI"},
    {"right drag", "arcball: turn the selected key in the viewport under the mouse"},
    {"Shift+right drag", "the same, snapped to 15-degree steps"},
    {"drag in a key's ball (Keys panel)", "arcball in the key's own view; Shift snaps"},
    {"Ctrl+left click", "pick the vertex under the mouse (Pipeline panel)"},
    {"drop a .gltf/.glb on the window", "open that model"},
};

// ---- small helpers -------------------------------------------------------------

// dir/attitude-view-NNNN.png with the first number not taken.
std::string next_screenshot_path(const std::string& dir) {
    for (int n = 1;; ++n) {
        char name[64];
        std::snprintf(name, sizeof name, "attitude-view-%04d.png", n);
        const std::string path = (std::filesystem::path(dir) / name).string();
        if (!std::filesystem::exists(path) || n >= 9999) return path;
    }
}

// What "%.Nf" should print for v: 0 where it would print "-0.00" (a value
// that rounds to zero is zero to the reader, whatever its sign).
double tidy(double v, int decimals) {
    return std::fabs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v;
}

void matrix_table(const char* id, const double* values, int rows, int cols) {
    if (!ImGui::BeginTable(id, cols,
                           ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_BordersInnerV))
        return;
    for (int i = 0; i < rows; ++i) {
        ImGui::TableNextRow();
        for (int j = 0; j < cols; ++j) {
            ImGui::TableSetColumnIndex(j);
            ImGui::Text("%8.4f", tidy(values[i * cols + j],
                                      4));  // room for -99.9999; wider values just widen the column
        }
    }
    ImGui::EndTable();
}
void show_matrix(const char* id, const Mat3& m) {
    double v[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            v[i * 3 + j] = m(i, j);
    matrix_table(id, v, 3, 3);
}
void show_matrix(const char* id, const Mat4& m) {
    double v[16];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            v[i * 4 + j] = m(i, j);
    matrix_table(id, v, 4, 4);
}
void show_vec(const char* label, Vec3 v) {
    ImGui::Text("%-7s %9.4f %9.4f %9.4f", label, tidy(v.x, 4), tidy(v.y, 4), tidy(v.z, 4));
}

// A dragged vector (axis, exponential map): each drag step applies.
bool drag_vec3(const char* label, Vec3& v) {
    double a[3] = {v.x, v.y, v.z};
    const bool changed =
        ImGui::DragScalarN(label, ImGuiDataType_Double, a, 3, 0.01f, nullptr, nullptr, "%.4f");
    if (changed) v = {a[0], a[1], a[2]};
    return changed;
}

std::string method_label(Method m) {
    return std::string(method_id(m));
}
// A method's or a curve's id, as the readouts, plots and pick name them.
std::string shown_label(Method m, const std::optional<Curve>& curve) {
    return curve ? std::string(sequence_method_id({*curve, Method::Slerp})) : method_label(m);
}

ImU32 colour(float r, float g, float b, float a = 1.0f) {
    return ImGui::GetColorU32(ImVec4(r, g, b, a));
}

const char* representation_label(Representation r) {
    switch (r) {
        case Representation::Fixed:
            return "fixed angles";
        case Representation::Euler:
            return "Euler angles";
        case Representation::AxisAngle:
            return "axis and angle";
        case Representation::Quaternion:
            return "quaternion";
        case Representation::ExpMap:
            return "exponential map";
        case Representation::Matrix:
            return "matrix";
        case Representation::Look:
            return "nose and up";
    }
    return "?";
}
constexpr Representation kRepresentations[] = {
    Representation::Fixed,      Representation::Euler,  Representation::AxisAngle,
    Representation::Quaternion, Representation::ExpMap, Representation::Matrix,
    Representation::Look};

bool order_combo(const char* label, AxisOrder& order) {
    bool changed = false;
    if (ImGui::BeginCombo(label, order.name().c_str())) {
        for (const AxisOrder& o : AxisOrder::all())
            if (ImGui::Selectable(o.name().c_str(), o == order)) order = o, changed = true;
        ImGui::EndCombo();
    }
    return changed;
}

// ---- the viewer ---------------------------------------------------------------

class Viewer {
  public:
    Viewer(render::Window& window, const ViewerOptions& options, std::ostream& out,
           std::ostream& err)
        : window_(window), options_(options), out_(out), err_(err) {}
    int run();

    // The docked panels, each declared once: the name --open and
    // --print-fields know it by, its header, its column, whether it starts
    // open, and what draws its body. The columns, --open and panel_names()
    // read this table.
    enum class Column { Left, Why };
    struct PanelEntry {
        const char* id;
        const char* title;
        Column column;
        bool open_at_start;
        void (Viewer::*body)();
    };
    static std::span<const PanelEntry> panel_table();

  private:
    void panels_of(Column column);
    // ---- the run loop (start, frames, finish)
    enum class FrameEnd { Drawn, Skipped, Minimised, Quit };
    int start();
    Result<bool> start_panels();
    Result<bool> prepare_frame_shot();
    Result<FrameEnd> frame(double dt, double started);
    Result<bool> save_screenshot(const scene::Plan& frame_plan, const scene::Plan& plan,
                                 const render::UiDrawList& ui);
    void print_keys_shown();
    void note_frame_time(double work_ms, int samples);
    void print_layout(int fb_w, int fb_h);
    int finish(int status);

    // Before a panel's header: opens it on the first frame when --open named it.
    void open_if_asked(const char* panel) const {
        const auto& o = options_.open_panels;
        if (std::find(o.begin(), o.end(), panel) != o.end())
            ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    }

    render::Window& window_;
    const ViewerOptions& options_;
    std::ostream& out_;
    std::ostream& err_;

    Input input_;
    // The mouse as the events fed so far left it (ImGui's backend would poll
    // the window system, which is already past events still queued).
    bool fed_buttons_[5] = {};
    double fed_cursor_x_ = 0, fed_cursor_y_ = 0;
    // --print-fields: where each named field and panel was last printed.
    std::vector<std::pair<std::string, std::array<int, 4>>> printed_fields_;
    void note_field(const std::string& name);
    // --print-fields: where the docked window `name` is, when it moves.
    void note_panel(const std::string& name);
    // "attitude view: KIND NAME at X,Y WxH" unless that is what was last printed.
    void print_rect_once(const char* kind, const std::string& name, float x, float y, float w,
                         float h);
    Rect printed_frame_;             // the frame line's rectangle, last printed
    std::string printed_viewports_;  // --print-fields: the viewport lines, last printed
    static void same_line_if_fits(const char* next_button);
    void fit_next_item(const char* label, float points = 0, float reserve = 0) const;
    static float button_width(const char* label);
    float labelled_item_width(const char* label, float points) const;
    void note_overflow(const std::string& window);
    std::map<std::string, int>
        printed_overflow_;  // --print-fields: each column's last reported overflow
    // Forms edited as a whole (FormDraft), by key and form or "observer".
    std::map<std::string, FormDraft> drafts_;
    // A draft's fields, rows of `per_row` numbers, with apply and revert and
    // its refusal; true when Enter in a field or apply asks for it.
    // The draft told how its apply went; a refusal also on stdout, as the
    // status line's other messages are.
    void applied(FormDraft& d, const Result<bool>& result) {
        d.applied(result);
        if (!result) say(result.error().message);
    }
    bool draft_fields(FormDraft& d, const std::string& field,
                      std::initializer_list<const char*> rows, int per_row, const char* rule);
    // The draft's numbers read (FormDraft::read) and handed to `set`, or the
    // field that did not read refused, its message after `what` ("key 0: ",
    // "observer: ") as set's own are.
    template <class Set>
    void apply_draft(FormDraft& d, const std::string& what, const std::vector<std::string>& names,
                     const Set& set) {
        const auto values = d.read(names);
        if (!values) {
            applied(d, error(what + values.error().message));
            return;
        }
        applied(d, set(*values));
    }
    std::unique_ptr<render::Device> device_;
    // After device_: the painter frees its meshes while the device lives.
    std::optional<render::Painter> painter_;
    scene::ModelRef model_;                                       // the interpolation frame's model
    std::vector<Vec3> object_vertices_;                           // for picking
    std::vector<std::array<std::uint32_t, 3>> object_triangles_;  // indices into object_vertices_
    ViewerState state_;

    // What only the window has.
    std::string status_;  // the last screenshot or export, for the status line
    std::string model_path_text_, export_path_text_ = "attitude-view.json";
    bool screenshot_ = false, screenshot_with_panels_ = false;
    double frame_ms_ = 0;
    // The samples of the frame shown when fewer than the scenario's (moving), else 0.
    int moving_samples_shown_ = 0;
    std::vector<int> frame_samples_;  // --print-frame-times: each timed frame's samples
    std::vector<int>
        keys_to_show_;         // --print-input-times: key presses fed to the frame being drawn
    bool start_card_ = false;  // set from the options in run()
    std::vector<double> frame_times_ms_;  // every frame's after the first two (--print-frame-times)
    std::vector<float> frame_ms_history_ = std::vector<float>(120, 0.0f);
    int frames_drawn_ = 0;
    float ui_scale_ = 1;
    enum class Drag { None, Orbit, Pan, Arcball };
    Drag drag_ = Drag::None;
    Rect drag_viewport_;
    ImVec2 last_mouse_{};
    std::optional<RoundoffExperiment> roundoff_;  // the plots of the round-off scenario on screen
    // What is on screen, as attitude shot draws it: the round-off
    // experiment while one is open (made, and run, once for its scenario),
    // else the interpolation row of exported_scenario() (made again when
    // anything in it changes: a copy of the scenario, cheap).
    std::optional<scene::Shot> shot_;
    int shown_tab_ = -1;

    Result<bool> load_model(const std::string& path, bool first);
    Result<bool> prepare_shot();
    Result<bool> open_dropped_model(const std::string& path);
    void feed_input();
    void handle_keys();
    void handle_drops();
    void handle_mouse();
    void build_panels();
    void panels_why();
    void panel_keys();
    void key_ball(int index);
    void panel_time();
    void panel_methods();
    void panel_readouts();
    void panel_plots();
    void card_start_here();
    void open_preset(
        const PresetGuide& g);  // from the menu or the start card; the status line says how it went
    void timeline();
    int timeline_key_ = -1;  // the key a press on the timeline landed on, or -1
    DockLayout dock_;        // this frame's columns, status strip and frame, in framebuffer pixels
    float fb_scale_ = 1;     // framebuffer pixels per screen coordinate
    float wanted_ui_scale_ = 0;  // a new scale to apply before the next frame, or 0
    std::optional<render::TextureId> font_texture_;
    // The style and the font at ui_scale_ (DejaVu Sans Mono, embedded:
    // render/font_face.hpp), the atlas uploaded to the device again.
    Result<bool> apply_ui_scale(float scale);
    // A docked panel's window: at its rectangle (pixels -> points), opaque,
    // not movable; its width may be dragged (read back after Begin).
    void dock_next_window(const Rect& rect, bool resizable_width);
    void panel_pipeline();
    void panel_observer();
    void panel_model_and_export();
    void menu_presets();
    void window_help();
    void window_status();
    void window_roundoff();
    void export_scenario(const std::string& path);
    void next_preset(int direction);
    void say(const std::string& text) {
        status_ = text;
        out_ << "attitude view: " << text << "\n" << std::flush;
    }
    std::optional<Rect> viewport_at(double frame_x, double frame_y, Method* method = nullptr) const;
    float pixels_per_point() const { return ImGui::GetIO().DisplayFramebufferScale.x; }
};

Result<bool> Viewer::load_model(const std::string& path, bool first) {
    Scenario s = state_.scenario();
    s.model.path = path;
    auto model = scene::load_scenario_model(s, options_.data_folder);
    if (!model) return model.error();
    // The previous model's mesh leaves the device at the next draw, when no
    // plan holds the model any more (render::Painter).
    model_ = scene::share_model(std::move(model).value());
    object_vertices_.clear();
    object_triangles_.clear();
    for (const auto& p : model_.model->primitives) {
        const auto base = static_cast<std::uint32_t>(object_vertices_.size());
        for (const auto& v : p.positions)
            object_vertices_.push_back({double(v.x), double(v.y), double(v.z)});
        for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3)
            object_triangles_.push_back(
                {base + p.indices[i], base + p.indices[i + 1], base + p.indices[i + 2]});
    }
    // A scenario's own pick stays with its model (the plan marks it); a
    // model opened later clears it (its vertices are others).
    if (first) {
        if (auto pick = scene::check_picked_vertex(state_.scenario(), *model_.model); !pick)
            return pick.error();
    } else {
        state_.clear_pick();
        say("opened " + path);
    }
    return true;
}

Result<bool> Viewer::prepare_shot() {
    const Scenario* roundoff = state_.roundoff_scenario();
    if (!roundoff) roundoff_.reset();
    const Scenario wanted = roundoff ? *roundoff : state_.exported_scenario();
    // The row's model is model_ (a file opened again is a new model); the
    // experiment's is its scenario's, loaded when the shot is made.
    if (shot_ && shot_->scenario() == wanted && (roundoff || shot_->model().id == model_.id))
        return true;
    scene::ModelRef model = model_;
    if (roundoff) {
        auto loaded = scene::load_scenario_model(*roundoff, options_.data_folder);
        if (!loaded) return loaded.error();
        model = scene::share_model(std::move(loaded).value());
    }
    if (!roundoff) state_.set_model_radius(model.radius_about_origin);
    auto shot = scene::Shot::create(wanted, std::move(model));
    if (!shot) return shot.error();
    shot_.emplace(std::move(shot).value());
    if (roundoff) {
        roundoff_ = state_.roundoff_experiment();
        say("round-off plots: " + std::to_string(roundoff_->series.size()) +
            " series (three approaches, float and double, orthonormalisation on and off)");
    }
    return true;
}

std::optional<Rect> Viewer::viewport_at(double x, double y, Method* method) const {
    for (const auto& cell : state_.viewport_cells()) {
        const Rect& r = cell.rect;
        if (x >= r.x && y >= r.y && x < r.x + r.width && y < r.y + r.height) {
            if (method && !cell.curve) *method = cell.method;  // a curve's cell selects no method
            return Rect{r.x, r.y, r.width, r.height};
        }
    }
    return std::nullopt;
}

void Viewer::next_preset(int direction) {
    const auto& guides = preset_guides();
    if (guides.empty()) return;
    int index = -1;
    for (std::size_t i = 0; i < guides.size(); ++i)
        if (guides[i].name == state_.preset_name()) index = static_cast<int>(i);
    const int n = static_cast<int>(guides.size());
    index = index < 0 ? (direction > 0 ? 0 : n - 1) : ((index + direction) % n + n) % n;
    const std::string& name = guides[static_cast<std::size_t>(index)].name;
    auto opened = state_.open_preset(name, options_.data_folder + "/scenarios");
    if (!opened) return say("preset " + name + ": " + opened.error().message);
    const std::string model = state_.scenario().model.path;
    if (auto loaded = load_model(model, true); !loaded)
        say("preset " + name + ": " + loaded.error().message);
    else
        say("preset " + name);
}

void Viewer::feed_input() {
    ImGuiIO& io = ImGui::GetIO();
    GLFWwindow* w = window_.handle();
    // Set by ImGui_ImplGlfw_NewFrame: off the window and unfocused it is -FLT_MAX.
    const bool mouse_over = io.MousePos.x > -std::numeric_limits<float>::max();
    io.MouseDoubleClickTime = 0.30f;
    for (const InputEvent& e : input_.queue.take_frame()) {
        switch (e.kind) {
            case InputEvent::Kind::Key:
                ImGui_ImplGlfw_KeyCallback(w, e.code, e.scancode, e.action, e.mods);
                if (e.action != InputEvent::kRelease) input_.keys.push_back({e.code, e.mods});
                if (e.action == InputEvent::kPress && options_.print_input_times)
                    keys_to_show_.push_back(e.code);
                break;
            case InputEvent::Kind::Char:
                ImGui_ImplGlfw_CharCallback(w, static_cast<unsigned>(e.code));
                break;
            case InputEvent::Kind::Button:
                if (e.code >= 0 && e.code < 5)
                    fed_buttons_[e.code] = e.action == InputEvent::kPress;
                // ImGui counts a double click by its frames' times, which at
                // a few frames a second are far apart: the events' times say.
                if (e.action == InputEvent::kPress)
                    io.MouseDoubleClickTime = input_.queue.is_double_click(e) ? 1e6f : 0.0f;
                break;
            case InputEvent::Kind::Cursor:
                fed_cursor_x_ = e.x;
                fed_cursor_y_ = e.y;
                break;
            case InputEvent::Kind::Scroll:
                ImGui_ImplGlfw_ScrollCallback(w, e.x, e.y);
                input_.wheel += e.y;
                break;
        }
    }
    for (int b = 0; b < 5; ++b)
        io.MouseDown[b] = fed_buttons_[b];
    if (mouse_over) io.MousePos = ImVec2(float(fed_cursor_x_), float(fed_cursor_y_));
    if (!input_.queue.empty()) input_.activity = true;  // the rest next frame, without waiting
}

// A hint in the disabled colour, wrapped at the window's edge (a column of
// 240 points is narrower than most hints).
static void hint_wrapped(const std::string& text) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", text.c_str());
    ImGui::PopStyleColor();
}

// The same for an item `width` pixels wide.
static void same_line_if_room(float width) {
    const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    if (ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + width <= right)
        ImGui::SameLine();
}

// A checkbox's (or radio button's) width: its box (a frame's height), the gap and the label.
static float checkbox_width(const char* label) {
    return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x +
           ImGui::CalcTextSize(label).x;
}

// `text` broken into lines (at spaces) no wider than `width` pixels, for a
// button label that would run past a narrow column.
static std::string wrapped_label(const std::string& text, float width) {
    std::string out, line;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find(' ', start), text.size());
        const std::string word = text.substr(start, end - start);
        const std::string longer = line.empty() ? word : line + " " + word;
        if (!line.empty() && ImGui::CalcTextSize(longer.c_str()).x > width) {
            out += (out.empty() ? "" : "\n") + line;
            line = word;
        } else {
            line = longer;
        }
        start = end + 1;
    }
    return out + (out.empty() ? "" : "\n") + line;
}

// On the line of the last item when a button labelled `next_button` still
// fits before the window's right edge; else the button starts a new line
// (a narrow column would cut it off).
void Viewer::same_line_if_fits(const char* next_button) {
    same_line_if_room(ImGui::CalcTextSize(next_button).x + 2 * ImGui::GetStyle().FramePadding.x);
}

// --print-fields: says when something in a column reaches past its right
// edge (cut off: the columns have no horizontal scrollbar), by how many
// pixels, and when it no longer does. The items of this frame so far.
void Viewer::note_overflow(const std::string& window) {
    if (!options_.print_fields) return;
    const ImGuiWindow* w = ImGui::GetCurrentWindow();
    // A pixel is rounding (the clip rectangle's half padding), not a cut.
    const float beyond = w->DC.CursorMaxPos.x - w->InnerClipRect.Max.x;
    const int past = beyond > 1.5f ? int(std::lround(beyond)) : 0;
    int& printed = printed_overflow_[window];
    if (past == printed) return;
    printed = past;
    if (past > 0)
        out_ << "attitude view: panel " << window << " cuts off content " << past
             << " pixels past its edge\n";
    else
        out_ << "attitude view: panel " << window << " fits its content\n";
    out_ << std::flush;
}

// The next item's width: `points` (at the UI scale) at most, and never so
// wide that the item, its label and `reserve` pixels for what follows it on
// the line pass the window's edge (a narrow column, a large UI scale).
void Viewer::fit_next_item(const char* label, float points, float reserve) const {
    const ImGuiStyle& style = ImGui::GetStyle();
    const char* shown_end = ImGui::FindRenderedTextEnd(label);  // the text before any "##"
    const float label_width =
        shown_end > label ? ImGui::CalcTextSize(label, shown_end).x + style.ItemInnerSpacing.x
                          : 0.0f;
    float width = ImGui::GetContentRegionAvail().x - label_width - reserve;
    if (points > 0) width = std::min(width, points * ui_scale_);
    ImGui::SetNextItemWidth(std::max(width, 3 * ImGui::GetFontSize()));
}

// An item `points` wide (at the UI scale) with its label, and the spacing
// before it on a line: what fit_next_item reserves for it.
float Viewer::labelled_item_width(const char* label, float points) const {
    return points * ui_scale_ + ImGui::CalcTextSize(label).x + 2 * ImGui::GetStyle().ItemSpacing.x;
}

// A button's width with its frame, and the spacing before it on a line.
float Viewer::button_width(const char* label) {
    const ImGuiStyle& style = ImGui::GetStyle();
    return ImGui::CalcTextSize(label, ImGui::FindRenderedTextEnd(label)).x +
           2 * style.FramePadding.x + style.ItemSpacing.x;
}

void Viewer::note_field(const std::string& name) {
    if (!options_.print_fields) return;
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    print_rect_once("field", name, a.x, a.y, b.x - a.x, b.y - a.y);
}

void Viewer::note_panel(const std::string& name) {
    if (!options_.print_fields) return;
    const ImVec2 a = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    print_rect_once("panel", name, a.x, a.y, size.x, size.y);
}

void Viewer::print_rect_once(const char* kind, const std::string& name, float x, float y, float w,
                             float h) {
    const std::array<int, 4> rect = {int(std::lround(x)), int(std::lround(y)), int(std::lround(w)),
                                     int(std::lround(h))};
    const std::string key = std::string(kind) + " " + name;
    const auto known = std::find_if(printed_fields_.begin(), printed_fields_.end(),
                                    [&](const auto& f) { return f.first == key; });
    if (known != printed_fields_.end() && known->second == rect) return;
    if (known != printed_fields_.end())
        known->second = rect;
    else
        printed_fields_.emplace_back(key, rect);
    out_ << "attitude view: " << key << " at " << rect[0] << "," << rect[1] << " " << rect[2] << "x"
         << rect[3] << "\n"
         << std::flush;
}

bool Viewer::draft_fields(FormDraft& d, const std::string& field,
                          std::initializer_list<const char*> rows, int per_row, const char* rule) {
    const bool enter = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter), false) ||
                       ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_KeyPadEnter), false);
    bool apply = false;
    int row = 0;
    for (const char* label : rows) {
        // As ImGui's InputScalarN lays out a row, but each field a text that
        // the draft reads through the spec grammar: ImGui's own double
        // fields drop the letter e ("1e-3" became "1-3") and read "1.2.3"
        // as 1.2 without a word.
        fit_next_item(label);
        ImGui::BeginGroup();
        ImGui::PushID(label);
        ImGui::PushMultiItemsWidths(per_row, ImGui::CalcItemWidth());
        for (int i = 0; i < per_row; ++i) {
            const auto k = static_cast<std::size_t>(row * per_row + i);
            ImGui::PushID(i);
            if (i > 0) ImGui::SameLine(0, ImGui::GetStyle().ItemInnerSpacing.x);
            if (k < d.texts.size() &&
                ImGui::InputText("##number", &d.texts[k], ImGuiInputTextFlags_AutoSelectAll))
                d.type(k, d.texts[k]);
            // Enter leaves the field it was pressed in; Tab leaves it too,
            // and only moves on.
            if (ImGui::IsItemDeactivated() && enter) apply = true;
            ImGui::PopID();
            ImGui::PopItemWidth();
        }
        ImGui::SameLine(0, ImGui::GetStyle().ItemInnerSpacing.x);
        ImGui::TextUnformatted(label, ImGui::FindRenderedTextEnd(label));
        ImGui::PopID();
        ImGui::EndGroup();
        note_field(field + "." + std::to_string(row));
        ++row;
    }
    if (!d.edited) ImGui::BeginDisabled();
    if (ImGui::Button("apply")) apply = true;
    note_field(field + ".apply");
    ImGui::SameLine();
    if (ImGui::Button("revert")) d.revert();
    if (!d.edited) ImGui::EndDisabled();
    hint_wrapped(std::string(d.edited ? "edited: " : "") + "Enter or apply sets it (" + rule + ")");
    if (!d.refusal.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
        ImGui::TextWrapped("%s", d.refusal.c_str());
        ImGui::PopStyleColor();
    }
    return apply && d.edited;
}

void Viewer::handle_keys() {
    const ImGuiIO& io = ImGui::GetIO();
    std::vector<KeyPress> keys;
    keys.swap(input_.keys);
    for (const KeyPress& k : keys) {
        // F1 and F12 work even while a text field has focus; every other key
        // belongs to the text field then.
        const bool always = k.key == GLFW_KEY_F1 || k.key == GLFW_KEY_F12;
        if (io.WantCaptureKeyboard && !always) continue;
        // shortcuts() is the one table: the window has no keys of its own.
        const std::string name = key_name(k.key, k.mods);
        if (name.empty()) continue;
        for (const Shortcut& s : shortcuts())
            if (same_key_name(s.keys, name)) {
                (void)state_.run(s.command);  // a refusal shows in the status line
                break;
            }
    }
    while (auto request = state_.take_request()) {
        switch (*request) {
            case Command::Screenshot:
            case Command::ScreenshotWithPanels:
                screenshot_ = true;
                screenshot_with_panels_ = *request == Command::ScreenshotWithPanels;
                break;
            case Command::ExportScenario:
                export_scenario(export_path_text_);
                break;
            case Command::NextPreset:
            case Command::PreviousPreset:
                next_preset(*request == Command::NextPreset ? 1 : -1);
                break;
            case Command::Quit:
                glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE);
                break;
            case Command::LargerPanels:
            case Command::SmallerPanels:
                // Applied before the next frame: ImGui's font atlas may not
                // change inside one.
                wanted_ui_scale_ = std::clamp(
                    ui_scale_ * (*request == Command::LargerPanels ? 1.25f : 0.8f), 0.75f, 2.5f);
                break;
            default:
                break;
        }
    }
}

void Viewer::handle_drops() {
    // One file a frame: each dropped model is drawn (and a replaced one
    // leaves the device at the next draw) before the next one opens.
    if (input_.drops.empty()) return;
    const std::string path = input_.drops.front();
    input_.drops.erase(input_.drops.begin());
    if (!input_.drops.empty()) input_.activity = true;  // come back for the rest
    // The message (stdout and the status line) names the file and the
    // problem; a file that does not load leaves the previous model.
    if (auto requested = state_.request_model(path); !requested) return say(state_.message().text);
    if (auto loaded = load_model(path, false); loaded) {
        state_.accept_pending_model();
    } else {
        state_.reject_pending_model(loaded.error().message);
        say(state_.message().text);
    }
}

void Viewer::handle_mouse() {
    ImGuiIO& io = ImGui::GetIO();
    const float scale = pixels_per_point();
    const ImVec2 mouse = io.MousePos;
    // In the frame's pixels (its top-left corner is where the left column ends).
    const double fx = double(mouse.x) * double(scale) - dock_.frame.x,
                 fy = double(mouse.y) * double(scale) - dock_.frame.y;
    const double dx = double(mouse.x - last_mouse_.x) * double(scale),
                 dy = double(mouse.y - last_mouse_.y) * double(scale);
    last_mouse_ = mouse;

    if (!io.WantCaptureMouse && input_.wheel != 0) state_.zoom(input_.wheel);
    input_.wheel = 0;

    if (drag_ != Drag::None) {
        const bool held = drag_ == Drag::Arcball ? ImGui::IsMouseDown(ImGuiMouseButton_Right)
                                                 : ImGui::IsMouseDown(ImGuiMouseButton_Left) ||
                                                       ImGui::IsMouseDown(ImGuiMouseButton_Middle);
        if (!held) {
            if (drag_ == Drag::Arcball) state_.end_arcball();
            drag_ = Drag::None;
            return;
        }
        if (drag_ == Drag::Orbit)
            state_.orbit(dx, dy, drag_viewport_.width, drag_viewport_.height);
        else if (drag_ == Drag::Pan)
            state_.pan(dx, dy, drag_viewport_.width, drag_viewport_.height);
        else
            state_.update_arcball(fx, fy, io.KeyShift);
        return;
    }
    if (io.WantCaptureMouse) return;
    Method method = Method::Slerp;
    const auto viewport = viewport_at(fx, fy, &method);
    if (!viewport) return;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && io.KeyCtrl) {
        // Also on stdout, for scripts and tests (docs/viewer.md).
        if (const auto picked = state_.pick(object_vertices_, object_triangles_, fx, fy)) {
            const PipelinePoint& p = picked->point;
            char text[240];
            std::snprintf(text, sizeof text,
                          "picked vertex %zu in %s: object (%.4f, %.4f, %.4f) screen (%.1f, %.1f)",
                          picked->vertex, shown_label(picked->method, picked->curve).c_str(),
                          p.object.x, p.object.y, p.object.z, p.screen ? p.screen->x : 0.0,
                          p.screen ? p.screen->y : 0.0);
            say(text);
        } else {
            say("no vertex within reach of the mouse");
        }
        return;
    }
    drag_viewport_ = *viewport;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left))
        drag_ = io.KeyShift ? Drag::Pan : Drag::Orbit;
    else if (ImGui::IsMouseClicked(ImGuiMouseButton_Middle))
        drag_ = Drag::Pan;
    else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
        const auto basis = state_.view_basis_now();
        if (!basis) return;
        state_.select_method(method);
        state_.begin_arcball(
            state_.selected_key(),
            arcball_circle_for(viewport->x, viewport->y, viewport->width, viewport->height), *basis,
            fx, fy);
        drag_ = Drag::Arcball;
    }
}

// ---- panels -----------------------------------------------------------------------

void Viewer::key_ball(int index) {
    // The key's own view: a ball seen as the main observer sees it, the key's
    // axes projected on it (x red, y green, the nose z blue). Dragging in it
    // is Shoemake's arcball on that key.
    const float size = 150.0f * ui_scale_;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("ball", ImVec2(size, size), ImGuiButtonFlags_MouseButtonLeft);
    const float scale = pixels_per_point();
    const ArcballCircle ball{double(origin.x + size / 2) * double(scale),
                             double(origin.y + size / 2) * double(scale),
                             double(size / 2 - 4) * double(scale)};
    const auto basis = state_.view_basis_now();
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const double mx = double(mouse.x) * double(scale), my = double(mouse.y) * double(scale);
    if (basis && ImGui::IsItemActivated()) state_.begin_arcball(index, ball, *basis, mx, my);
    if (state_.arcball_active() && ImGui::IsItemActive())
        state_.update_arcball(mx, my, ImGui::GetIO().KeyShift);
    if (state_.arcball_active() && ImGui::IsItemDeactivated()) state_.end_arcball();

    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 centre(origin.x + size / 2, origin.y + size / 2);
    const float radius = size / 2 - 4;
    draw->AddCircleFilled(centre, radius, colour(0.16f, 0.18f, 0.22f), 48);
    draw->AddCircle(centre, radius, colour(0.6f, 0.6f, 0.65f), 48, 1.5f);
    if (!basis) return;
    const Mat3 world_to_ball = ball_to_world(*basis).transposed();
    const Mat3& key = state_.key(index).matrix();
    const ImU32 axis_colours[3] = {colour(1.0f, 0.35f, 0.35f), colour(0.35f, 0.9f, 0.35f),
                                   colour(0.45f, 0.6f, 1.0f)};
    for (int c = 0; c < 3; ++c) {
        const Vec3 a = world_to_ball * key.column(c);
        const ImVec2 tip(centre.x + float(a.x) * radius, centre.y - float(a.y) * radius);
        // Axes pointing away from the viewer are drawn faint.
        draw->AddLine(centre, tip, a.z >= 0 ? axis_colours[c] : (axis_colours[c] & 0x60FFFFFFu),
                      2.5f);
        draw->AddCircleFilled(tip, 3.0f,
                              a.z >= 0 ? axis_colours[c] : (axis_colours[c] & 0x60FFFFFFu));
    }
}

void Viewer::panel_keys() {
    if (ImGui::BeginTabBar("keys")) {
        // The open tab is the selected key: a click on a tab selects it, and
        // a key selected from the keyboard opens its tab.
        const int wanted = state_.selected_key();
        const bool force = wanted != shown_tab_;
        int open_tab = -1;
        for (int index = 0; index < state_.key_count(); ++index) {
            char time_text[32];
            std::snprintf(time_text, sizeof time_text, "%g", state_.key_time(index));
            const std::string tab = "K" + std::to_string(index) +
                                    (state_.is_sequence() ? std::string(" @ ") + time_text
                                                          : (index == 0 ? " (t = 0)" : " (t = 1)"));
            if (!ImGui::BeginTabItem(tab.c_str(), nullptr,
                                     force && index == wanted ? ImGuiTabItemFlags_SetSelected : 0))
                continue;
            open_tab = index;
            ImGui::PushID(index);
            const KeyForms f = state_.key_forms_of(index);
            ImGui::TextWrapped("authored: %s   spec: %s",
                               std::string(representation_name(f.authored)).c_str(),
                               f.spec.c_str());
            if (state_.is_sequence()) {
                // The time as text, read by the spec grammar on Enter (ImGui's
                // double field dropped the letter e).
                std::string time = shortest(state_.key_time(index));
                fit_next_item("time", 120, button_width("delete this key"));
                if (ImGui::InputText("time", &time, ImGuiInputTextFlags_EnterReturnsTrue))
                    (void)state_.set_key_time_text(index, time);
                ImGui::SameLine();
                if (ImGui::Button("delete this key")) (void)state_.delete_key(index);
                // Under the field: beside it the hint ran off the column.
                hint_wrapped("the key's time: Enter applies it, or drag the key on the timeline");
            }
            Representation shown = state_.editor_representation(index);
            const bool with_order =
                shown == Representation::Fixed || shown == Representation::Euler;
            fit_next_item("edit as", 160, with_order ? labelled_item_width("order", 70) : 0);
            const bool combo_open = ImGui::BeginCombo("edit as", representation_label(shown));
            if (!combo_open)
                note_field("K" + std::to_string(index) +
                           ".edit-as");  // open, the last item is the popup's
            if (combo_open) {
                for (Representation r : kRepresentations) {
                    if (ImGui::Selectable(representation_label(r), r == shown))
                        state_.set_editor_representation(index, r);
                    note_field("K" + std::to_string(index) + ".edit-as." +
                               std::string(representation_name(r)));
                }
                ImGui::EndCombo();
            }
            shown = state_.editor_representation(index);
            AxisOrder order = state_.editor_order(index);
            if (shown == Representation::Fixed || shown == Representation::Euler) {
                ImGui::SameLine();
                fit_next_item("order", 70);
                if (order_combo("order", order)) state_.set_editor_order(index, order);
            }
            switch (shown) {
                case Representation::Fixed:
                case Representation::Euler: {
                    const bool fixed = shown == Representation::Fixed;
                    std::array<double, 3> deg = fixed ? f.fixed_deg : f.euler_deg;
                    fit_next_item("a, b, c (deg)");
                    if (ImGui::DragScalarN("a, b, c (deg)", ImGuiDataType_Double, deg.data(), 3,
                                           0.5f, nullptr, nullptr, "%.2f"))
                        (void)state_.set_key(
                            index, fixed ? key_from_fixed(order, deg) : key_from_euler(order, deg));
                    note_field("K" + std::to_string(index) + ".angles");
                    break;
                }
                case Representation::AxisAngle: {
                    Vec3 axis = f.axis;
                    double angle = f.angle_deg;
                    fit_next_item("axis");
                    if (drag_vec3("axis", axis))
                        (void)state_.set_key(index, key_from_axis_angle(axis, angle));
                    fit_next_item("angle (deg)");
                    if (ImGui::DragScalar("angle (deg)", ImGuiDataType_Double, &angle, 0.5f,
                                          nullptr, nullptr, "%.2f"))
                        (void)state_.set_key(index, key_from_axis_angle(f.axis, angle));
                    break;
                }
                case Representation::ExpMap: {
                    Vec3 v = f.exp_map;
                    fit_next_item("theta A (rad)");
                    if (drag_vec3("theta A (rad)", v))
                        (void)state_.set_key(index, key_from_exp_map(v));
                    break;
                }
                case Representation::Quaternion:
                case Representation::Matrix:
                case Representation::Look: {
                    // Edited as a whole: Tab keeps what was typed, Enter or
                    // apply sets the key from every field at once.
                    FormDraft& d = drafts_["K" + std::to_string(index) + " " +
                                           std::string(representation_name(shown))];
                    d.follow(key_form_values(f, shown));
                    const std::string field =
                        "K" + std::to_string(index) + "." + std::string(representation_name(shown));
                    bool apply = false;
                    if (shown == Representation::Quaternion)
                        apply =
                            draft_fields(d, field, {"w, x, y, z"}, 4, "normalised, its sign kept");
                    else if (shown == Representation::Matrix)
                        apply = draft_fields(
                            d, field, {"row 0", "row 1", "row 2"}, 3,
                            "a rotation within 1e-6: orthonormal rows, determinant +1");
                    else
                        apply = draft_fields(d, field, {"nose along", "up hint"}, 3,
                                             "neither zero nor parallel");
                    const auto set_key = [&](const std::vector<double>& values) {
                        return state_.set_key(index, key_from_form(shown, values));
                    };
                    if (apply)
                        apply_draft(d, "key " + std::to_string(index) + ": ",
                                    form_field_names(shown), set_key);
                    // A matrix refused for rounding (typed with a few digits):
                    // its nearest rotation, one click away.
                    if (shown == Representation::Matrix && !d.refusal.empty())
                        if (const auto typed = d.read(form_field_names(shown)))
                            if (const auto nearest = nearest_rotation_offer(*typed)) {
                                if (ImGui::Button("use the nearest rotation")) {
                                    d.values = *nearest;
                                    d.typed.assign(d.values.size(), false);
                                    applied(d, set_key(d.values));
                                }
                                note_field(field + ".nearest");
                            }
                    break;
                }
            }
            std::string spec = f.spec;
            fit_next_item("spec");
            if (ImGui::InputText("spec", &spec, ImGuiInputTextFlags_EnterReturnsTrue))
                (void)state_.set_key(index, key_from_spec(spec));
            note_field("K" + std::to_string(index) + ".spec");
            ImGui::TextDisabled("every form, read from the authored one:");
            // One form a line: two to a line ran past a 240-point column.
            ImGui::Text("fixed %s %.2f %.2f %.2f", order.name().c_str(), tidy(f.fixed_deg[0], 2),
                        tidy(f.fixed_deg[1], 2), tidy(f.fixed_deg[2], 2));
            ImGui::Text("euler %.2f %.2f %.2f", tidy(f.euler_deg[0], 2), tidy(f.euler_deg[1], 2),
                        tidy(f.euler_deg[2], 2));
            ImGui::Text("axis %.3f %.3f %.3f  angle %.2f", tidy(f.axis.x, 3), tidy(f.axis.y, 3),
                        tidy(f.axis.z, 3), tidy(f.angle_deg, 2));
            ImGui::Text("exp %.3f %.3f %.3f", tidy(f.exp_map.x, 3), tidy(f.exp_map.y, 3),
                        tidy(f.exp_map.z, 3));
            ImGui::Text("quat %.4f %.4f %.4f %.4f", tidy(f.quat.w, 4), tidy(f.quat.x, 4),
                        tidy(f.quat.y, 4), tidy(f.quat.z, 4));
            key_ball(index);
            ImGui::SameLine();
            ImGui::BeginGroup();
            ImGui::TextWrapped(
                "Drag in the ball to turn K%d (Shift: 15-degree steps), or right-drag in a "
                "viewport.",
                index);
            const std::string copy = "copy " + method_label(state_.selected_method()) +
                                     " at t into K" + std::to_string(index);
            const float room =
                ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().FramePadding.x;
            if (ImGui::Button(wrapped_label(copy, room).c_str()))
                (void)state_.copy_interpolated_to_key(state_.selected_method(), index);
            if (ImGui::Button(state_.is_sequence() ? "reverse keys" : "swap keys"))
                state_.swap_keys();
            same_line_if_fits("add key at t");
            if (ImGui::Button("add key at t")) (void)state_.add_key_at_t();
            same_line_if_fits("reset all");
            if (ImGui::Button("reset all")) state_.reset();
            ImGui::EndGroup();
            ImGui::PopID();
            ImGui::EndTabItem();
        }
        ImGui::EndTabBar();
        if (open_tab >= 0 && (!force || open_tab == wanted)) {
            if (open_tab != wanted) state_.select_key(open_tab);
            shown_tab_ = open_tab;
        }
    }
}

void Viewer::panel_time() {
    Playback& p = state_.playback();
    double t = p.t();
    const double zero = 0, one = 1;
    fit_next_item("t", 260);
    if (ImGui::SliderScalar("t", ImGuiDataType_Double, &t, &zero, &one, "%.3f")) p.set_t(t);
    note_field("time.t");
    timeline();
    if (ImGui::Button(p.playing() ? "pause" : "play ")) p.toggle_play();
    ImGui::SameLine();
    if (ImGui::ArrowButton("back", ImGuiDir_Left)) p.step_frame(-1);
    ImGui::SameLine();
    if (ImGui::ArrowButton("forward", ImGuiDir_Right)) p.step_frame(+1);
    ImGui::SameLine();
    for (LoopMode mode : {LoopMode::Once, LoopMode::Loop, LoopMode::PingPong}) {
        const std::string name(loop_mode_name(mode));
        same_line_if_room(checkbox_width(name.c_str()));  // a radio button is as wide as a checkbox
        if (ImGui::RadioButton(name.c_str(), p.loop_mode() == mode)) p.set_loop_mode(mode);
    }
    double speed = p.speed();
    const double lo = Playback::kMinSpeed, hi = Playback::kMaxSpeed;
    fit_next_item("speed", 150, labelled_item_width("steps/s", 80));
    if (ImGui::SliderScalar("speed", ImGuiDataType_Double, &speed, &lo, &hi, "%.2fx",
                            ImGuiSliderFlags_Logarithmic))
        p.set_speed(speed);
    ImGui::SameLine();
    int fps = p.frames_per_second();
    fit_next_item("steps/s", 80);
    if (ImGui::InputInt("steps/s", &fps)) p.set_frames_per_second(fps);
}

void Viewer::timeline() {
    // The keys' time from the first key to the last: each key a diamond
    // (click selects it, drag moves it in time between its neighbours), t as
    // a yellow line (click or drag on the strip scrubs). Two keys sit at 0
    // and 1 and do not move.
    const float width = ImGui::GetContentRegionAvail().x, height = 34 * ui_scale_;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("timeline", ImVec2(std::max(width, 40.0f), height));
    const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
    const float pad = 10 * ui_scale_, x0 = origin.x + pad,
                x1 = origin.x + std::max(width, 40.0f) - pad;
    const float mid = origin.y + height * 0.45f;
    const double start = state_.key_time(0), end = state_.key_time(state_.key_count() - 1);
    const auto x_of = [&](double time) {
        return x0 + float((time - start) / (end - start)) * (x1 - x0);
    };
    const auto time_of = [&](float x) {
        return start + double(std::clamp((x - x0) / (x1 - x0), 0.0f, 1.0f)) * (end - start);
    };
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    // Which key the press landed on, kept while the button is held.
    if (ImGui::IsItemActivated()) {
        timeline_key_ = -1;
        for (int k = 0; k < state_.key_count(); ++k)
            if (std::fabs(mouse.x - x_of(state_.key_time(k))) <= 7 * ui_scale_) timeline_key_ = k;
        if (timeline_key_ >= 0) state_.select_key(timeline_key_);
    }
    if (active) {
        if (timeline_key_ < 0) {
            state_.playback().set_t((time_of(mouse.x) - start) / (end - start));
        } else if (state_.is_sequence() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) {
            // Refused moves (past a neighbour) leave the key where it is.
            const double wanted = time_of(mouse.x);
            if (wanted != state_.key_time(timeline_key_))
                (void)state_.set_key_time(timeline_key_, wanted);
        }
    }
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + height),
                        colour(0.12f, 0.13f, 0.16f), 3.0f);
    draw->AddLine(ImVec2(x0, mid), ImVec2(x1, mid), colour(0.5f, 0.5f, 0.55f), 1.5f);
    for (int k = 0; k < state_.key_count(); ++k) {
        const float x = x_of(state_.key_time(k)), r = 6 * ui_scale_;
        const bool selected = k == state_.selected_key();
        const ImU32 fill = selected ? colour(0.35f, 0.9f, 1.0f) : colour(0.25f, 0.6f, 0.7f);
        draw->AddQuadFilled(ImVec2(x, mid - r), ImVec2(x + r, mid), ImVec2(x, mid + r),
                            ImVec2(x - r, mid), fill);
        char text[32];
        std::snprintf(text, sizeof text, "K%d %g", k, state_.key_time(k));
        const ImVec2 size = ImGui::CalcTextSize(text);
        const float tx = std::clamp(x - size.x / 2, origin.x, origin.x + width - size.x);
        draw->AddText(ImVec2(tx, mid + r + 1),
                      selected ? colour(0.9f, 0.95f, 1.0f) : colour(0.6f, 0.65f, 0.7f), text);
    }
    const float xt = x0 + float(state_.t()) * (x1 - x0);
    draw->AddLine(ImVec2(xt, origin.y + 2), ImVec2(xt, origin.y + height - 2),
                  colour(1.0f, 0.8f, 0.2f), 2.0f);
    if (hovered && !active) {
        char tip[96];
        std::snprintf(tip, sizeof tip, "time %.3f  (t = %.3f)", time_of(mouse.x),
                      (time_of(mouse.x) - start) / (end - start));
        ImGui::SetTooltip("%s", tip);
    }
    char now[96];
    std::snprintf(now, sizeof now, "time %.3f of %g..%g", state_.current_time(), start, end);
    // Wrapped: in a 240-point column the hint is longer than a line.
    hint_wrapped(std::string(now) +
                 (state_.is_sequence()
                      ? "   drag a key to move it; click the strip to scrub"
                      : "   (\"add key at t\" in the Keys panel makes a sequence)"));
}

void Viewer::panel_methods() {
    // Checkboxes flow: as many to a line as the column holds.
    bool first = true;
    for (Method m : kAllMethods) {
        const std::string label = method_label(m);
        if (!first) same_line_if_room(checkbox_width(label.c_str()));
        first = false;
        bool on = state_.method_enabled(m);
        if (ImGui::Checkbox(label.c_str(), &on)) (void)state_.set_method_enabled(m, on);
    }
    ImGui::TextDisabled("curves through the keys (docs/curves/):");
    first = true;
    for (Curve c : kCurves) {
        if (c == Curve::GltfCubicSpline && state_.scenario().keys.tangents.empty())
            continue;  // needs a file's tangents
        const std::string label = shown_label(Method::Slerp, c);
        if (!first) same_line_if_room(checkbox_width(label.c_str()));
        first = false;
        bool on = state_.curve_enabled(c);
        if (ImGui::Checkbox(label.c_str(), &on)) state_.set_curve_enabled(c, on);
    }
    AxisOrder order = state_.scenario().order;
    fit_next_item("fixed/euler order", 70);
    if (order_combo("fixed/euler order", order)) state_.set_order(order);
    same_line_if_room(checkbox_width("slerp the long way"));
    bool long_way = state_.scenario().long_way;
    if (ImGui::Checkbox("slerp the long way", &long_way)) state_.set_long_way(long_way);
    fit_next_item("selected method", 120);
    if (ImGui::BeginCombo("selected method", method_label(state_.selected_method()).c_str())) {
        for (Method m : kAllMethods)
            if (ImGui::Selectable(method_label(m).c_str(), m == state_.selected_method()))
                state_.select_method(m);
        ImGui::EndCombo();
    }
    hint_wrapped("the method 'copy ... into K' and the pipeline panel use");
    ImGui::Separator();
    Scenario::Overlays& o = state_.overlays();
    const std::pair<const char*, bool*> overlays[] = {{"labels", &o.labels},
                                                      {"world axes", &o.world_axes},
                                                      {"ground grid", &o.ground_grid},
                                                      {"local axes", &o.local_axes},
                                                      {"key ghosts", &o.key_ghosts},
                                                      {"nose-tip path", &o.nose_path},
                                                      {"rotation axis", &o.rotation_axis}};
    first = true;
    for (const auto& [label, flag] : overlays) {
        if (!first) same_line_if_room(checkbox_width(label));
        first = false;
        ImGui::Checkbox(label, flag);
    }
    same_line_if_room(checkbox_width("gimbal rings (fixed)"));
    bool rings = state_.gimbal_rings_shown();
    if (ImGui::Checkbox("gimbal rings (fixed)", &rings)) state_.show_gimbal_rings(rings);
}

void Viewer::panel_readouts() {
    const auto readouts = state_.readouts();
    // Each method's line in words where the column is wide enough, else in
    // short ("err", "°") with a legend, so that no number is cut off.
    const auto line = [&](const MethodReadout& r, bool wide) {
        const std::string id = shown_label(r.method, r.curve);
        char text[160];
        if (state_.is_sequence())
            if (wide)
                std::snprintf(text, sizeof text,
                              "%-17s K%zu-K%zu  %.1f deg/s  %.1f deg from slerp  det %.3f",
                              id.c_str(), r.segment, r.segment + 1, tidy(r.angular_speed_deg, 1),
                              tidy(r.degrees_from_slerp, 1), tidy(r.determinant, 3));
            else  // the segment and determinant move into the opened line
                std::snprintf(text, sizeof text, "%s %.1f°/s %.1f°", id.c_str(),
                              tidy(r.angular_speed_deg, 1), tidy(r.degrees_from_slerp, 1));
        else
            std::snprintf(text, sizeof text,
                          wide ? "%-12s det %.3f  |MtM-I| %.3f  %.1f deg from slerp"
                               : "%-11s det %.3f err %.3f %.1f°",
                          id.c_str(), tidy(r.determinant, 3), tidy(r.orthonormality_error, 3),
                          tidy(r.degrees_from_slerp, 1));
        return std::string(text);
    };
    // The tree node's arrow and indent come before the text.
    const float room = ImGui::GetContentRegionAvail().x - ImGui::GetTreeNodeToLabelSpacing();
    bool wide = true;
    for (const MethodReadout& r : readouts)
        wide = wide && ImGui::CalcTextSize(line(r, true).c_str()).x <= room;
    if (!wide)
        hint_wrapped(state_.is_sequence()
                         ? "deg/s, degrees from slerp (open a line for its segment and determinant)"
                         : "det, err = |MtM-I|, degrees from slerp");
    for (const MethodReadout& r : readouts) {
        const std::string id = shown_label(r.method, r.curve);
        ImGui::PushID(id.c_str());
        const bool selected = !r.curve && r.method == state_.selected_method();
        const bool open = ImGui::TreeNodeEx("r", selected ? ImGuiTreeNodeFlags_DefaultOpen : 0,
                                            "%s", line(r, wide).c_str());
        if (open) {
            if (!wide && state_.is_sequence())
                ImGui::Text("K%zu-K%zu  det %.3f", r.segment, r.segment + 1,
                            tidy(r.determinant, 3));
            show_matrix("m", r.matrix);
            ImGui::Text("quat%s  %.4f %.4f %.4f %.4f",
                        r.is_nearest_rotation ? " (nearest rotation)" : "", tidy(r.quat.w, 4),
                        tidy(r.quat.x, 4), tidy(r.quat.y, 4), tidy(r.quat.z, 4));
            if (r.is_nearest_rotation && !r.nearest_rotation_unique)
                ImGui::TextColored(ImVec4(1, 0.6f, 0.3f, 1), "the nearest rotation is not unique");
            ImGui::Text("fixed %s  %.2f %.2f %.2f", r.order.name().c_str(), tidy(r.fixed_deg[0], 2),
                        tidy(r.fixed_deg[1], 2), tidy(r.fixed_deg[2], 2));
            ImGui::Text("axis %.3f %.3f %.3f angle %.2f", tidy(r.axis.x, 3), tidy(r.axis.y, 3),
                        tidy(r.axis.z, 3), tidy(r.angle_deg, 2));
            ImGui::Text("exp map %.4f %.4f %.4f", tidy(r.exp_map.x, 4), tidy(r.exp_map.y, 4),
                        tidy(r.exp_map.z, 4));
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
}

// A plot's curve colour: the Okabe-Ito palette (told apart with any colour
// vision), one colour per shown method or curve, in the order shown.
ImU32 series_colour(std::size_t i) {
    static const float palette[8][3] = {
        {0.90f, 0.62f, 0.00f}, {0.34f, 0.71f, 0.91f}, {0.00f, 0.62f, 0.45f}, {0.94f, 0.89f, 0.26f},
        {0.00f, 0.45f, 0.70f}, {0.84f, 0.37f, 0.00f}, {0.80f, 0.47f, 0.65f}, {0.70f, 0.70f, 0.70f}};
    const float* c = palette[i % 8];
    return colour(c[0], c[1], c[2]);
}

void Viewer::panel_plots() {
    const auto plots = state_.plots(101);
    const bool sequence = state_.is_sequence();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float line_h = ImGui::GetTextLineHeight();
    // The legend: one swatch and name per curve, wrapped to the column.
    {
        const float right = ImGui::GetCursorScreenPos().x + ImGui::GetContentRegionAvail().x;
        for (std::size_t i = 0; i < plots.size(); ++i) {
            const std::string name = shown_label(plots[i].method, plots[i].curve);
            const float w = line_h * 1.4f + ImGui::CalcTextSize(name.c_str()).x;
            // On the line while it fits (a SameLine undone by NewLine would
            // count the gap past the edge as content).
            if (i > 0 && ImGui::GetItemRectMax().x + line_h + w <= right)
                ImGui::SameLine(0, line_h);
            const ImVec2 at = ImGui::GetCursorScreenPos();
            draw->AddRectFilled(ImVec2(at.x, at.y + line_h * 0.35f),
                                ImVec2(at.x + line_h, at.y + line_h * 0.65f), series_colour(i));
            ImGui::Dummy(ImVec2(line_h * 1.2f, line_h));
            ImGui::SameLine(0, line_h * 0.2f);
            ImGui::TextUnformatted(name.c_str());
        }
    }
    // The numbers of every plot's y axis first: their widest sets where all
    // three plots start, so that their t axes line up.
    char tick_text[3][3][24];
    float label_w = 0;
    for (PlotQuantity q : kPlotQuantities) {
        const PlotAxis axis = plot_axis(q, plots);
        for (int k = 0; k < 3; ++k) {
            char* text = tick_text[static_cast<int>(q)][k];
            std::snprintf(text, sizeof tick_text[0][0], "%g",
                          tidy(axis.ticks[static_cast<std::size_t>(k)], 3));
            label_w = std::max(label_w, ImGui::CalcTextSize(text).x);
        }
    }
    for (PlotQuantity q : kPlotQuantities) {
        const PlotAxis axis = plot_axis(q, plots);
        ImGui::TextWrapped("%s", plot_title(q, sequence).c_str());
        ImGui::PushID(static_cast<int>(q));
        const auto& ticks = tick_text[static_cast<int>(q)];
        ImGui::Dummy(ImVec2(1, line_h * 0.5f));  // room for the top number's upper half
        const ImVec2 origin = ImGui::GetCursorScreenPos();
        const float width = ImGui::GetContentRegionAvail().x, height = 80 * ui_scale_;
        ImGui::InvisibleButton("plot", ImVec2(width, height + line_h));
        note_field("plots." + std::to_string(static_cast<int>(q)));
        const bool hovered = ImGui::IsItemHovered();
        const ImVec2 a(origin.x + label_w + line_h * 0.4f, origin.y),
            b(origin.x + width - line_h * 0.4f, origin.y + height);
        const auto x_of = [&](double t) { return a.x + float(t) * (b.x - a.x); };
        const auto y_of = [&](double v) {
            return b.y - float((std::clamp(v, axis.lo, axis.hi) - axis.lo) / (axis.hi - axis.lo)) *
                             (b.y - a.y);
        };
        draw->AddRectFilled(a, b, colour(0.10f, 0.11f, 0.13f));
        // The y range: a line and a number at the bottom, middle and top.
        for (int k = 0; k < 3; ++k) {
            const float y = y_of(axis.ticks[static_cast<std::size_t>(k)]);
            draw->AddLine(ImVec2(a.x, y), ImVec2(b.x, y),
                          colour(0.35f, 0.37f, 0.42f, k == 1 ? 0.5f : 1.0f));
            draw->AddText(ImVec2(origin.x, y - line_h * 0.5f), colour(0.7f, 0.72f, 0.76f),
                          ticks[k]);
        }
        // The t axis: 0, 0.5 and 1 under the plot; the keys as faint ticks,
        // the current t as a bright line.
        for (double t : {0.0, 0.5, 1.0}) {
            const char* text = t == 0 ? "0" : t == 1 ? "t = 1" : "0.5";
            const float tw = ImGui::CalcTextSize(text).x;
            const float x = std::clamp(x_of(t) - tw * 0.5f, a.x, b.x - tw);
            draw->AddText(ImVec2(x, b.y), colour(0.7f, 0.72f, 0.76f), text);
        }
        if (!plots.empty())
            for (double k : plots.front().key_t)
                draw->AddLine(ImVec2(x_of(k), a.y), ImVec2(x_of(k), b.y),
                              colour(0.35f, 0.9f, 1.0f, 0.35f));
        draw->PushClipRect(a, b, true);
        for (std::size_t i = 0; i < plots.size(); ++i) {
            const std::vector<double>& ts = plot_times(plots[i], q);
            const std::vector<double>& vs = plot_values(plots[i], q);
            std::vector<ImVec2> points;
            for (std::size_t j = 0; j < ts.size() && j < vs.size(); ++j)
                if (std::isfinite(vs[j])) points.emplace_back(x_of(ts[j]), y_of(vs[j]));
            if (points.size() >= 2)
                draw->AddPolyline(points.data(), static_cast<int>(points.size()), series_colour(i),
                                  0, 1.5f * ui_scale_);
        }
        draw->PopClipRect();
        // White: no curve has it (the palette's yellow is a method's).
        const float cursor = x_of(state_.t());
        draw->AddLine(ImVec2(cursor, a.y), ImVec2(cursor, b.y), colour(0.95f, 0.95f, 0.95f, 0.9f),
                      1.5f * ui_scale_);
        // Hovering: t under the pointer and every curve's value there.
        if (hovered && b.x > a.x) {
            const double t =
                std::clamp(double((ImGui::GetIO().MousePos.x - a.x) / (b.x - a.x)), 0.0, 1.0);
            draw->AddLine(ImVec2(x_of(t), a.y), ImVec2(x_of(t), b.y),
                          colour(0.6f, 0.6f, 0.6f, 0.6f));
            ImGui::BeginTooltip();
            ImGui::Text("t = %.3f", t);
            for (std::size_t i = 0; i < plots.size(); ++i) {
                const ImVec2 at = ImGui::GetCursorScreenPos();
                ImGui::GetWindowDrawList()->AddRectFilled(
                    ImVec2(at.x, at.y + line_h * 0.35f),
                    ImVec2(at.x + line_h, at.y + line_h * 0.65f), series_colour(i));
                ImGui::Dummy(ImVec2(line_h * 1.2f, line_h));
                ImGui::SameLine();
                ImGui::Text("%-16s %10.4g", shown_label(plots[i].method, plots[i].curve).c_str(),
                            tidy(plot_value_at(plots[i], q, t), 4));
            }
            ImGui::EndTooltip();
        }
        ImGui::PopID();
    }
    hint_wrapped(sequence ? "cyan ticks: the keys; white: t; hover for values"
                          : "white: t; hover for values");
}

void Viewer::panel_pipeline() {
    const Scenario s = state_.exported_scenario();
    const Method m = state_.selected_method();
    Rect rect{0, 0, s.image.width, s.image.height};
    for (const auto& cell : state_.viewport_cells())
        if (!cell.curve && cell.method == m) rect = cell.rect;
    const Interpolated r = state_.sequence().value({Curve::Piecewise, m}, state_.current_time());
    const StageMatrices st = state_.stages_for(rect, r.matrix);
    ImGui::Text("for %s's viewport (%dx%d)", method_label(m).c_str(), rect.width, rect.height);
    ImGui::TextDisabled("object to world");
    show_matrix("o2w", st.object_to_world);
    ImGui::TextDisabled("world to eye");
    show_matrix("w2e", st.world_to_eye);
    ImGui::TextDisabled("eye to clip (perspective)");
    show_matrix("e2c", st.eye_to_clip);
    if (const auto basis = state_.view_basis_now()) {
        show_vec("u", basis->u);
        show_vec("v", basis->v);
        show_vec("w", basis->w);
        if (basis->degenerate_up)
            ImGui::TextColored(ImVec4(1, 0.6f, 0.3f, 1), "UP is parallel to the view: u fell back");
    }
    ImGui::Separator();
    const auto& pick = state_.picked();
    if (!pick) {
        hint_wrapped("Ctrl+click near a vertex to follow it through the pipeline");
        return;
    }
    ImGui::Text("vertex %zu in %s's viewport (%.1f px from the mouse)", pick->vertex,
                shown_label(pick->method, pick->curve).c_str(), pick->distance_px);
    const PipelinePoint& p = pick->point;
    show_vec("object", p.object);
    show_vec("world", p.world);
    show_vec("eye", p.eye);
    ImGui::Text("%-7s %9.4f %9.4f %9.4f %9.4f", "clip", p.clip.x, p.clip.y, p.clip.z, p.clip.w);
    if (p.ndc) show_vec("NDC", *p.ndc);
    if (p.screen) show_vec("screen", *p.screen);
    ImGui::Text("%s", p.inside ? "inside the view volume" : "outside the view volume");
    if (ImGui::Button("clear pick")) state_.clear_pick();
}

void Viewer::panel_observer() {
    const auto& o = state_.scenario().observer;
    FormDraft& d = drafts_["observer"];
    d.follow({o.eye.x, o.eye.y, o.eye.z, o.coi.x, o.coi.y, o.coi.z, o.up.x, o.up.y, o.up.z});
    if (draft_fields(d, "observer", {"EYE", "COI", "UP"}, 3, "EYE apart from COI, UP not zero")) {
        apply_draft(d, "observer: ", observer_field_names(), [&](const std::vector<double>& v) {
            return state_.set_observer({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]});
        });
    }
    // observer.framing: the whole model in every viewport at any zoom, or
    // the scenario's angle of view.
    bool fit = o.framing == Scenario::ObserverSettings::Framing::Fit;
    if (ImGui::Checkbox("fit the model to each viewport", &fit))
        state_.set_framing(fit ? Scenario::ObserverSettings::Framing::Fit
                               : Scenario::ObserverSettings::Framing::Fixed);
    note_field("observer.framing");
    hint_wrapped(fit ? "Left drag orbits, middle or Shift+left pans; the wheel and panning fix the "
                       "angle fitted now (tick to fit again)."
                     : "Left drag orbits, middle or Shift+left pans, wheel zooms.");
    if (ImGui::Button("reset view (R)")) state_.reset_view();
}

void Viewer::panel_model_and_export() {
    ImGui::TextWrapped("model: %s", state_.scenario().model.path.c_str());
    // Each path field leaves room for its button on the line.
    fit_next_item("##model", 0, button_width("open model"));
    const bool entered =
        ImGui::InputText("##model", &model_path_text_, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if (ImGui::Button("open model") || entered) input_.drops.push_back(model_path_text_);
    hint_wrapped("or drop a .gltf / .glb file on the window");
    fit_next_item("##export", 0, button_width("export scenario"));
    ImGui::InputText("##export", &export_path_text_);
    ImGui::SameLine();
    if (ImGui::Button("export scenario")) export_scenario(export_path_text_);
    if (ImGui::Button("screenshot (F12)")) screenshot_ = true, screenshot_with_panels_ = false;
    same_line_if_fits("with panels (Shift+F12)");
    if (ImGui::Button("with panels (Shift+F12)"))
        screenshot_ = true, screenshot_with_panels_ = true;
}

void Viewer::open_preset(const PresetGuide& g) {
    auto opened = state_.open_preset(g.name, options_.data_folder + "/scenarios");
    if (!opened) return;
    if (auto loaded = load_model(state_.scenario().model.path, true); !loaded)
        say(loaded.error().message);
    else
        say("preset " + g.name);
}

namespace {

// What a preset shows, as a tooltip over its menu item or button.
void preset_tooltip(const PresetGuide& g) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(g.what_to_look_for.c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
}

}  // namespace

void Viewer::card_start_here() {
    ImGui::TextColored(ImVec4(0.6f, 0.85f, 1, 1), "Start here");
    note_field("start-card");
    ImGui::TextWrapped(
        "Five ways to turn the aircraft from key K0 to key K1, side by side, each at the same t. "
        "Drag t or press "
        "Space to move between the keys; drag in the ball, or right-drag a viewport, to turn a key "
        "and watch the "
        "methods part ways.");
    ImGui::TextWrapped(
        "Then open a preset: each is one of the chapter's figures, with what to look for.");
    for (const PresetGuide& g : preset_guides()) {
        // Wrapped into lines where a narrow column would cut the title off.
        const float room = ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().FramePadding.x;
        if (ImGui::SmallButton(wrapped_label(g.title, room).c_str())) open_preset(g);
        note_field("start-card." + g.name);
        if (ImGui::IsItemHovered()) preset_tooltip(g);
    }
    ImGui::TextDisabled("F1: every key and mouse binding.");
    same_line_if_fits("hide this card");
    if (ImGui::SmallButton("hide this card")) start_card_ = false;
    ImGui::Separator();
}

void Viewer::menu_presets() {
    if (!ImGui::BeginMenu("Presets")) return;
    for (const PresetGuide& g : preset_guides()) {
        if (ImGui::MenuItem(g.title.c_str(), nullptr, g.name == state_.preset_name())) {
            open_preset(g);
        }
        if (ImGui::IsItemHovered()) preset_tooltip(g);
    }
    ImGui::EndMenu();
}

void Viewer::window_help() {
    if (!state_.help_shown()) return;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                            ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowBgAlpha(0.94f);
    bool open = true;
    if (ImGui::Begin("Help (F1)", &open,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
        if (ImGui::BeginTable("help", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
            const auto row = [](std::string_view keys, std::string_view what) {
                ImGui::TableNextRow();
                ImGui::TableSetColumnIndex(0);
                ImGui::TextUnformatted(keys.data(), keys.data() + keys.size());
                ImGui::TableSetColumnIndex(1);
                ImGui::TextUnformatted(what.data(), what.data() + what.size());
            };
            for (const Shortcut& s : shortcuts())
                row(s.keys, s.description);
            for (const MenuOnlyCommand& m : menu_only_commands())
                row("(no key)", m.where);
            for (const MouseBinding& b : kMouseBindings)
                row(b.action, b.description);
            ImGui::EndTable();
        }
        ImGui::TextDisabled(
            "Keys go to the viewer unless a text field has focus (F1 and F12 always do).");
    }
    ImGui::End();
    if (!open) state_.show_help(false);
}

void Viewer::window_status() {
    // Docked in the strip under the frame, between the columns.
    dock_next_window(dock_.status, false);
    // No title, no resizing; a vertical scrollbar only when the messages
    // need more than their two lines (a long one in a narrow frame).
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
                                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                   ImGuiWindowFlags_NoMove;
    if (ImGui::Begin("status", nullptr, flags)) {
        note_panel("status");
        const auto& info = device_->info();
        // The line's parts, most wanted first; what does not fit the strip
        // (a 1280-wide window's is about 60 characters) is left off, the
        // whole line being the tooltip. The renderer without its details
        // ("llvmpipe", not "llvmpipe (LLVM 15.0.6, 256 bits)").
        char timing[64], where[64], samples[48] = "";
        std::snprintf(timing, sizeof timing, "frame %.1f ms (%.0f fps)", frame_ms_,
                      frame_ms_ > 0 ? 1000.0 / frame_ms_ : 0.0);
        std::snprintf(where, sizeof where, "t = %.3f %s", state_.t(),
                      state_.playback().playing() ? "playing" : "paused");
        if (moving_samples_shown_ > 0)
            std::snprintf(samples, sizeof samples, "%d sample%s per pixel", moving_samples_shown_,
                          moving_samples_shown_ == 1 ? "" : "s");
        const std::string device =
            info.api + " on " + info.renderer.substr(0, info.renderer.find(" ("));
        const std::string parts[] = {timing, where, samples, device, "F1: help"};
        const float room = ImGui::GetContentRegionAvail().x;
        std::string line, whole;
        for (const std::string& part : parts) {
            if (part.empty()) continue;
            whole += (whole.empty() ? "" : "  ") + part;
            const std::string longer = line + (line.empty() ? "" : "  ") + part;
            if (ImGui::CalcTextSize(longer.c_str()).x <= room) line = longer;
        }
        ImGui::TextUnformatted(line.c_str());
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s\n%s on %s (%s)%s", whole.c_str(), info.api.c_str(),
                              info.renderer.c_str(), info.context.c_str(),
                              moving_samples_shown_ > 0
                                  ? "\nmoving frames have fewer samples (--moving-samples); a "
                                    "still frame has the scenario's"
                                  : "");
        ImGui::PlotLines("##frame-ms", frame_ms_history_.data(),
                         static_cast<int>(frame_ms_history_.size()), 0, nullptr, 0.0f,
                         std::numeric_limits<float>::max(),
                         ImVec2(ImGui::GetContentRegionAvail().x, 12 * ui_scale_));
        // Messages wrap inside the strip (two lines show; more scroll).
        const Message& m = state_.message();
        const auto wrapped = [](const ImVec4& colour, const std::string& text) {
            ImGui::PushStyleColor(ImGuiCol_Text, colour);
            ImGui::TextWrapped("%s", text.c_str());
            ImGui::PopStyleColor();
        };
        if (m.level == Message::Level::Error)
            wrapped(ImVec4(1, 0.45f, 0.4f, 1), m.text);
        else if (m.level == Message::Level::Info)
            wrapped(ImVec4(0.6f, 0.85f, 1, 1), m.text);
        if (!status_.empty() && status_ != m.text) ImGui::TextWrapped("%s", status_.c_str());
    }
    ImGui::End();
}

void Viewer::window_roundoff() {
    // A section of the right column (docked: nothing over the frame).
    if (!state_.roundoff_active() || !roundoff_) return;
    if (ImGui::CollapsingHeader("Moon round-off (section 2.1.8)", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::TextWrapped(
            "The moon orbits %ld frames, %d per orbit. Drift from the exact orbit, log10, per "
            "series "
            "(float and double; matrix update with and without orthonormalisation):",
            roundoff_->setup.frames, roundoff_->setup.frames_per_orbit);
        const float width = ImGui::GetContentRegionAvail().x;
        for (const RoundoffSeries& s : roundoff_->series) {
            std::vector<float> drift;
            for (const OrbitSample& sample : s.samples)
                drift.push_back(float(std::log10(std::max(sample.drift, 1e-18))));
            // The series' name and end value above its plot, wrapped: as the
            // plot's overlay it was cut off at the plot's edge in a column
            // ("orthonormalised: 0.014 at th").
            ImGui::TextWrapped("%s: %.2g at the end", s.label.c_str(),
                               s.samples.empty() ? 0.0 : s.samples.back().drift);
            ImGui::PlotLines(("##" + s.label).c_str(), drift.data(), static_cast<int>(drift.size()),
                             0, nullptr, -17.0f, 1.0f, ImVec2(width, 38 * ui_scale_));
        }
    }
}

void Viewer::dock_next_window(const Rect& rect, bool resizable_width) {
    const float ppp = std::max(pixels_per_point(), 1e-3f);
    ImGui::SetNextWindowPos(ImVec2(float(rect.x) / ppp, float(rect.y) / ppp), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(float(rect.width) / ppp, float(rect.height) / ppp),
                             ImGuiCond_Always);
    if (resizable_width)
        // Never wider than the layout made it (a small window at a large
        // scale may have less room than kMinColumn): the frame is beside it.
        ImGui::SetNextWindowSizeConstraints(
            ImVec2(std::min(float(kMinColumn) * ui_scale_, float(rect.width) / ppp),
                   float(rect.height) / ppp),
            ImVec2(float(dock_.column_share) * ImGui::GetIO().DisplaySize.x,
                   float(rect.height) / ppp));
    ImGui::SetNextWindowBgAlpha(1.0f);
}

// The right column's panels ("Why"), in their column or, with one column,
// under the left column's.
std::span<const Viewer::PanelEntry> Viewer::panel_table() {
    static constexpr PanelEntry kPanels[] = {
        {"time", "Time", Column::Left, true, &Viewer::panel_time},
        {"keys", "Keys", Column::Left, true, &Viewer::panel_keys},
        {"methods", "Methods and overlays", Column::Left, false, &Viewer::panel_methods},
        {"observer", "Observer", Column::Left, false, &Viewer::panel_observer},
        {"model", "Model, screenshot, export", Column::Left, false,
         &Viewer::panel_model_and_export},
        {"readouts", "Readouts at t", Column::Why, true, &Viewer::panel_readouts},
        {"plots", "Plots over t", Column::Why, false, &Viewer::panel_plots},
        {"pipeline", "Pipeline", Column::Why, false, &Viewer::panel_pipeline},
    };
    return kPanels;
}

// The panels of one column, each under its collapsing header (opened on the
// first frame when --open named it).
void Viewer::panels_of(Column column) {
    for (const PanelEntry& panel : panel_table()) {
        if (panel.column != column) continue;
        open_if_asked(panel.id);
        if (ImGui::CollapsingHeader(panel.title,
                                    panel.open_at_start ? ImGuiTreeNodeFlags_DefaultOpen : 0))
            (this->*panel.body)();
    }
}

void Viewer::panels_why() {
    window_roundoff();  // the moon's plots, while its experiment is open
    panels_of(Column::Why);
}

void Viewer::build_panels() {
    const ImGuiWindowFlags docked =
        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;
    // The columns' widths as the user leaves them (NaN: not shown this frame).
    double left_width = std::numeric_limits<double>::quiet_NaN(), right_width = left_width;
    if (state_.left_column_shown()) {
        dock_next_window(dock_.left, true);
        if (ImGui::Begin("attitude", nullptr, docked | ImGuiWindowFlags_MenuBar)) {
            note_panel("attitude");
            left_width = double(ImGui::GetWindowWidth()) / double(ui_scale_);
            if (ImGui::BeginMenuBar()) {
                if (ImGui::BeginMenu("File")) {
                    if (ImGui::MenuItem("Screenshot", "F12"))
                        screenshot_ = true, screenshot_with_panels_ = false;
                    if (ImGui::MenuItem("Screenshot with panels", "Shift+F12"))
                        screenshot_ = true, screenshot_with_panels_ = true;
                    if (ImGui::MenuItem("Export scenario")) export_scenario(export_path_text_);
                    if (ImGui::MenuItem("Quit", "Esc"))
                        glfwSetWindowShouldClose(window_.handle(), GLFW_TRUE);
                    ImGui::EndMenu();
                }
                menu_presets();
                if (ImGui::BeginMenu("Help")) {
                    if (ImGui::MenuItem("Shortcuts", "F1", state_.help_shown()))
                        state_.show_help(!state_.help_shown());
                    ImGui::EndMenu();
                }
                ImGui::EndMenuBar();
            }
            if (start_card_ && !state_.preset_name().empty()) start_card_ = false;
            if (start_card_) card_start_here();
            if (const PresetGuide* g = find_preset_guide(state_.preset_name())) {
                ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.6f, 0.85f, 1, 1));
                ImGui::TextWrapped("%s", g->title.c_str());
                ImGui::PopStyleColor();
                ImGui::TextWrapped("%s", g->what_to_look_for.c_str());
                if (g->is_roundoff)
                    hint_wrapped(dock_.one_column
                                     ? "The plots are below the panels (F3 shows them)."
                                     : "The plots are in the right column (F3 shows it).");
            }
            panels_of(Column::Left);
            // One column (a UI scale too large for two): the Why panels follow.
            if (dock_.one_column) {
                ImGui::Separator();
                panels_why();
                ImGui::TextDisabled("F2 hides this column, F3 the Why panels");
            } else {
                ImGui::TextDisabled("F2 hides this column, F3 the right one");
            }
            note_overflow("attitude");
        }
        ImGui::End();
    }

    if (state_.right_column_shown() && !dock_.one_column) {
        dock_next_window(dock_.right, true);
        if (ImGui::Begin("Why", nullptr, docked)) {
            note_panel("Why");
            right_width = double(ImGui::GetWindowWidth()) / double(ui_scale_);
            panels_why();
            note_overflow("Why");
        }
        ImGui::End();
    }
    // The user's drag of a column's inner edge, for the next frame's layout.
    state_.set_column_widths(left_width, right_width);
    window_status();
    window_help();
}

Result<bool> Viewer::apply_ui_scale(float scale) {
    ui_scale_ = std::clamp(scale, 0.75f, 2.5f);
    ImGuiStyle style;
    ImGui::StyleColorsDark(&style);
    style.ScaleAllSizes(ui_scale_);
    style.WindowRounding = 0;  // docked columns meet the frame square
    ImGui::GetStyle() = style;
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Clear();
    // Rasterised at the framebuffer's resolution, one sample across and
    // snapped to whole pixels: crisp, an 8 never read as a 0.
    ImFontConfig font;
    font.FontDataOwnedByAtlas = false;  // the embedded bytes live as long as the program
    font.OversampleH = 1;
    font.OversampleV = 1;
    font.PixelSnapH = true;
    // Latin-1, Greek, the phonetic superscripts (the T of M^T), punctuation,
    // super- and subscripts, arrows, mathematical operators (minus, norms):
    // every glyph the panels print.
    // And U+FFFD, which ImGui draws for any character the atlas lacks (a
    // '?' otherwise, which reads as text; --print-text reports it).
    static const ImWchar kRanges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x1D00, 0x1DBF,
                                      0x2000, 0x206F, 0x2070, 0x209F, 0x2190, 0x21FF,
                                      0x2200, 0x22FF, 0xFFFD, 0xFFFD, 0};
    const auto ttf = render::font_face_ttf();
    ImFont* added = io.Fonts->AddFontFromMemoryTTF(
        const_cast<unsigned char*>(ttf.data()), static_cast<int>(ttf.size()),
        std::round(14.0f * ui_scale_ * fb_scale_), &font, kRanges);
    if (!added)
        return error(std::string(render::font_face_name()) +
                     ": ImGui could not read the embedded face");
    io.FontGlobalScale = 1.0f / fb_scale_;
    if (font_texture_) device_->destroy_texture(*font_texture_);
    font_texture_.reset();
    auto atlas = upload_font_atlas(*device_);
    if (!atlas) return atlas.error();
    font_texture_ = *atlas;
    return true;
}

void Viewer::export_scenario(const std::string& path) {
    if (path.empty()) return say("export: give a file name");
    auto written = write_file_atomically(path, state_.exported_json());
    say(written ? "exported the setup to " + path + " (attitude shot " + path +
                      " -o OUT.png renders this frame)"
                : "export: " + written.error().message);
}

// ---- the run loop --------------------------------------------------------------

// The window's callbacks, the device, the scenario or preset and its model:
// 0, or the exit status with the message written (2 for what the command
// line gave, 1 for the machine).
int Viewer::start() {
    start_card_ = options_.start_card;
    glfwSetWindowUserPointer(window_.handle(), &input_);
    // Ours only: ImGui's backend is started without its callbacks, and
    // feed_input() gives it each frame's share of the queue.
    glfwSetKeyCallback(window_.handle(), on_key);
    glfwSetCharCallback(window_.handle(), on_char);
    glfwSetScrollCallback(window_.handle(), on_scroll);
    glfwSetCursorPosCallback(window_.handle(), on_cursor);
    glfwSetMouseButtonCallback(window_.handle(), on_button);
    glfwSetWindowFocusCallback(window_.handle(), on_focus);
    glfwSetCursorEnterCallback(window_.handle(), on_cursor_enter);
    glfwSetFramebufferSizeCallback(window_.handle(), on_size);
    glfwSetDropCallback(window_.handle(), on_drop);
    glfwGetCursorPos(window_.handle(), &fed_cursor_x_, &fed_cursor_y_);

    auto device = render::create_window_device(options_.backend, window_.handle(),
                                               {options_.vulkan_options, options_.vsync});
    if (!device) return err_ << "attitude: error: " << device.error().message << "\n", 1;
    device_ = std::move(device).value();
    painter_.emplace(*device_);

    // A preset as such (its guide shown, the menu marking it), unless --set
    // changed it: then the scenario the command line made.
    if (!options_.preset.empty() && !options_.overridden) {
        auto opened = state_.open_preset(options_.preset, options_.data_folder + "/scenarios");
        if (!opened)
            return err_ << "attitude: error: --preset " << options_.preset << ": "
                        << opened.error().message << "\n",
                   2;
    } else {
        auto state = ViewerState::from_scenario(options_.scenario);
        if (!state) return err_ << "attitude: error: " << state.error().message << "\n", 2;
        state_ = std::move(state).value();
    }
    // After the scenario is in: opening one pauses (ViewerState::adopt).
    if (options_.play) state_.playback().play();
    if (auto loaded = load_model(state_.scenario().model.path, true); !loaded)
        return err_ << "attitude: error: " << loaded.error().message << "\n", 2;
    return 0;
}

// ImGui's context, its GLFW backend and the panels' font at the start scale.
Result<bool> Viewer::start_panels() {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini left in whatever folder the viewer was started from
    ImGui::StyleColorsDark();
    // High DPI: ImGui lays out in screen coordinates; the monitor's content
    // scale over the framebuffer's scale is how much bigger a point should be.
    float content_x = 1, content_y = 1;
    glfwGetWindowContentScale(window_.handle(), &content_x, &content_y);
    int fb_w = 0, fb_h = 0, win_w = 0, win_h = 0;
    window_.framebuffer_size(fb_w, fb_h);
    window_.window_size(win_w, win_h);
    const float fb_scale = win_w > 0 ? float(fb_w) / float(win_w) : 1.0f;
    fb_scale_ = std::max(fb_scale, 1.0f);
    const float start_scale = options_.ui_scale > 0
                                  ? float(options_.ui_scale)
                                  : std::max(1.0f, content_x / std::max(fb_scale, 1.0f));
    if (!imgui_glfw_init(options_.backend)(window_.handle(), false))
        return error("ImGui's GLFW backend did not start");
    if (auto applied = apply_ui_scale(start_scale); !applied)
        return error("the panels' font: " + applied.error().message);
    return true;
}

int Viewer::run() {
    if (const int failed = start(); failed != 0) return failed;
    int status = 0;
    if (auto panels = start_panels(); !panels) {
        err_ << "attitude: error: " << panels.error().message << "\n";
        status = 1;
    }
    double last_time = glfwGetTime();
    int quiet_frames = 0;
    while (status == 0 && !window_.should_close()) {
        // Idle when nothing moves: wait for input instead of redrawing the
        // same frame (software rendering shares the CPU with everything).
        // No timeout: a paused frame changes only with an event (a key, the
        // mouse, a resize, a drop); waking four times a second to redraw it
        // cost a third of a core on llvmpipe at 1600x900.
        if (state_.playback().playing() || drag_ != Drag::None || quiet_frames < 4 ||
            options_.exit_after_frames > 0 || wanted_ui_scale_ > 0)
            glfwPollEvents();
        else
            glfwWaitEvents();
        quiet_frames = input_.activity ? 0 : quiet_frames + 1;
        input_.activity = false;

        // dt moves t; the readout is the work of a frame (panels, drawing,
        // presenting), not the time spent waiting for input.
        const double now = glfwGetTime();
        const double dt = now - last_time;
        last_time = now;
        const auto end = frame(dt, now);
        if (!end) {
            err_ << "attitude: error: " << end.error().message << "\n";
            status = 1;
        } else if (*end == FrameEnd::Minimised) {
            last_time = glfwGetTime();
        } else if (*end == FrameEnd::Quit) {
            break;
        }
    }
    return finish(status);
}

// The frame's shot made from the state as it now is; a round-off experiment
// that fails is closed (its message in the status line) and the keys' frame
// shown instead.
Result<bool> Viewer::prepare_frame_shot() {
    auto ready = prepare_shot();
    if (ready || !state_.roundoff_active()) return ready;
    say("round-off: " + ready.error().message);
    state_.close_roundoff();
    return prepare_shot();
}

// One pass of the loop: the panels built from this frame's input, the
// frame's plan drawn between them, a screenshot when asked, and the probes
// the tests read. `started`: when the frame's work began (glfwGetTime).
Result<Viewer::FrameEnd> Viewer::frame(double dt, double started) {
    // Minimised: GLFW on X11 keeps reporting the window's size, so ask
    // for the state itself; draw and present nothing, wait for events
    // (a restore is one) instead of spinning.
    if (glfwGetWindowAttrib(window_.handle(), GLFW_ICONIFIED)) {
        glfwWaitEventsTimeout(0.25);
        return FrameEnd::Minimised;
    }
    int fb_w = 0, fb_h = 0;
    window_.framebuffer_size(fb_w, fb_h);
    if (fb_w <= 0 || fb_h <= 0) return FrameEnd::Skipped;  // minimised where the size says so
    if (wanted_ui_scale_ > 0) {
        const float wanted = wanted_ui_scale_;
        wanted_ui_scale_ = 0;
        if (auto applied = apply_ui_scale(wanted); !applied)
            return error("the panels' font: " + applied.error().message);
        char text[64];
        std::snprintf(text, sizeof text, "panels at %.2fx (Ctrl+= larger, Ctrl+- smaller)",
                      double(ui_scale_));
        say(text);
    }
    // The frame is what the docked columns and the status strip leave.
    {
        int ww = 0, wh = 0;
        window_.window_size(ww, wh);
        const double ppp = ww > 0 ? double(fb_w) / ww : 1.0;
        dock_ = dock_layout(state_.dock_request(fb_w, fb_h, double(ui_scale_) * ppp));
    }
    state_.set_frame_size(dock_.frame.width, dock_.frame.height);
    // Before the panels, so that a round-off experiment's plots show in
    // its first frame; again after them, for what they changed.
    if (auto ready = prepare_frame_shot(); !ready) return ready.error();

    ImGui_ImplGlfw_NewFrame();
    feed_input();
    ImGui::NewFrame();
    handle_keys();
    handle_drops();
    handle_mouse();
    state_.playback().advance(dt);
    build_panels();
    ImGui::Render();
    const render::UiDrawList ui = to_ui_draw_list(*ImGui::GetDrawData());

    if (auto ready = prepare_frame_shot(); !ready) return ready.error();
    // A round-off scenario's last frame count (the only one of the
    // bundled preset); the row has one image.
    // The frame's own plan (what attitude shot of the export draws), and
    // the same placed between the panels of the window.
    scene::Plan frame_plan =
        shot_->plan(shot_->image_count() - 1, dock_.frame.width, dock_.frame.height);
    scene::Plan plan = scene::placed_in(frame_plan, dock_.frame.x, dock_.frame.y, fb_w, fb_h);
    // Moving: the picture changes next frame anyway. A drag of a panel's
    // number or slider counts (t, an angle); typing does not.
    const bool moving = state_.playback().playing() || drag_ != Drag::None ||
                        (ImGui::IsAnyItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left));
    if (screenshot_) {
        screenshot_ = false;
        if (auto saved = save_screenshot(frame_plan, plan, ui); !saved) return saved.error();
        if (screenshot_with_panels_) {
            ++frames_drawn_;
            return FrameEnd::Drawn;
        }
    }
    // The screenshots above have the scenario's samples; a moving frame
    // shown in the window may have fewer (ViewerOptions::moving_samples).
    // A still frame is drawn again at full samples: the loop keeps
    // drawing for a few quiet frames after the last input.
    moving_samples_shown_ =
        moving && options_.moving_samples < plan.samples ? options_.moving_samples : 0;
    if (moving_samples_shown_ > 0) plan.samples = moving_samples_shown_;
    if (auto shown = painter_->draw(plan, &ui); !shown) return shown.error();
    print_keys_shown();
    note_frame_time((glfwGetTime() - started) * 1000.0, plan.samples);
    print_layout(fb_w, fb_h);
    if (options_.exit_after_frames > 0 && frames_drawn_ >= options_.exit_after_frames)
        return FrameEnd::Quit;
    if (options_.slow_frames_ms > 0) {
        // A slow machine, for the input tests: the events keep arriving
        // (and queue) while this frame is still "drawing".
        const double left = options_.slow_frames_ms / 1000.0 - (glfwGetTime() - started);
        if (left > 0) std::this_thread::sleep_for(std::chrono::duration<double>(left));
    }
    return FrameEnd::Drawn;
}

// F12 (the frame alone: exactly what `attitude shot` of the exported
// scenario draws, and carrying that scenario) or Shift+F12 (with the
// panels), to the next free attitude-view-NNNN.png.
Result<bool> Viewer::save_screenshot(const scene::Plan& frame_plan, const scene::Plan& plan,
                                     const render::UiDrawList& ui) {
    const std::string path = next_screenshot_path(options_.screenshot_dir);
    auto image = screenshot_with_panels_ ? painter_->draw_image(plan, &ui)
                                         : painter_->draw_image(frame_plan, nullptr);
    if (!image) return image.error();
    // Without panels it carries the setup, as attitude shot's PNGs
    // do: `attitude shot --scenario-from` renders it again.
    render::PngInfo png_info;
    png_info.srgb = true;
    png_info.software = std::string("attitude ") + ATTITUDE_VERSION_TEXT + " view";
    if (!screenshot_with_panels_) png_info.scenario = state_.exported_json();
    // The words of this frame first: a test that sees the
    // screenshot's line has them.
    if (options_.print_text) print_screen_text(out_, *ImGui::GetDrawData(), frame_plan);
    if (auto written = render::write_png(*image, path, 1, png_info); !written)
        say("screenshot: " + written.error().message);
    else
        say("screenshot " + path);
    return true;
}

// --print-input-times: the frame that took these presses is on screen
// (presented): CLOCK_MONOTONIC, the clock a benchmark's sender reads too.
void Viewer::print_keys_shown() {
    if (keys_to_show_.empty()) return;
    const double at =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    for (int key : keys_to_show_) {
        char line[96];
        std::snprintf(line, sizeof line, "attitude view: key %d shown at %.6f\n", key, at);
        out_ << line;
    }
    out_ << std::flush;
    keys_to_show_.clear();
}

// The status line's figure: the median of the last 15 frames, the first two
// left out (shader compiles), so that it is what a frame costs now, not what
// the start-up cost; --print-frame-times keeps every one.
void Viewer::note_frame_time(double work_ms, int samples) {
    if (frames_drawn_ < 2) {
        frame_ms_ = work_ms;
        return;
    }
    if (options_.print_frame_times && frame_times_ms_.size() < 1000000) {
        frame_times_ms_.push_back(work_ms);
        frame_samples_.push_back(samples);
    }
    frame_ms_history_.erase(frame_ms_history_.begin());
    frame_ms_history_.push_back(float(work_ms));
    std::vector<float> recent(frame_ms_history_.end() - 15, frame_ms_history_.end());
    std::erase(recent, 0.0f);
    if (!recent.empty()) {
        std::nth_element(recent.begin(), recent.begin() + std::ptrdiff_t(recent.size() / 2),
                         recent.end());
        frame_ms_ = double(recent[recent.size() / 2]);
    }
}

// Where the viewports are (between the docked columns): scripts and tests aim
// the mouse by it. The frame line after the first frame and, with
// --print-fields, whenever a resize or a column moves it; each viewport when
// they change; after the first frame, the --drop files.
void Viewer::print_layout(int fb_w, int fb_h) {
    const auto print_frame_line = [&] {
        printed_frame_ = dock_.frame;
        out_ << "attitude view: frame " << dock_.frame.width << "x" << dock_.frame.height << " at "
             << dock_.frame.x << "," << dock_.frame.y << " of the window\n"
             << std::flush;
    };
    if (frames_drawn_ > 0 && options_.print_fields && !(dock_.frame == printed_frame_))
        print_frame_line();
    if (options_.print_fields) {
        std::string lines;
        for (const auto& cell : state_.viewport_cells())
            lines += "attitude view: viewport " + shown_label(cell.method, cell.curve) + " at " +
                     std::to_string(dock_.frame.x + cell.rect.x) + "," +
                     std::to_string(dock_.frame.y + cell.rect.y) + " " +
                     std::to_string(cell.rect.width) + "x" + std::to_string(cell.rect.height) +
                     "\n";
        if (lines != printed_viewports_) out_ << lines << std::flush, printed_viewports_ = lines;
    }
    if (++frames_drawn_ == 1) {
        // Tests wait for this line before they send keys.
        const auto& info = device_->info();
        out_ << "attitude view: first frame " << fb_w << "x" << fb_h << " (" << info.api << " on "
             << info.renderer << ", " << info.context << ")\n";
        print_frame_line();
        // --drop: after the first frame, as if each file had been dropped
        // on the window (XDND, which test tools cannot send).
        std::vector<const char*> paths;
        for (const std::string& p : options_.drop_after_first_frame)
            paths.push_back(p.c_str());
        if (!paths.empty()) on_drop(window_.handle(), static_cast<int>(paths.size()), paths.data());
    }
}

// After the loop: the frame-time summary, the export on exit, the panels and
// the device closed, and what they leave to report; the exit status.
int Viewer::finish(int status) {
    if (options_.print_frame_times && !frame_times_ms_.empty()) {
        std::vector<double> t = frame_times_ms_;
        std::sort(t.begin(), t.end());
        const auto at = [&](double q) {
            return t[std::min(t.size() - 1, static_cast<std::size_t>(q * double(t.size())))];
        };
        char line[160];
        std::snprintf(line, sizeof line,
                      "attitude view: frame times over %zu frames: median %.1f ms, p95 %.1f ms\n",
                      t.size(), at(0.5), at(0.95));
        out_ << line;
        // How many samples the timed frames had (fewer while moving).
        std::map<int, int> by_samples;
        for (int n : frame_samples_)
            ++by_samples[n];
        out_ << "attitude view: samples per pixel of those frames:";
        for (const auto& [n, count] : by_samples)
            out_ << " " << n << " in " << count;
        out_ << "\n";
        // Which device drew them, and how the window showed them.
        const auto& info = device_->info();
        out_ << "attitude view: drawn by " << info.api << " on " << info.renderer << " ("
             << info.context << ")\n"
             << std::flush;
    }
    if (!options_.export_on_exit.empty()) {
        auto written = write_file_atomically(options_.export_on_exit, state_.exported_json());
        if (!written)
            err_ << "attitude: error: --export-on-exit: " << written.error().message << "\n",
                status = 1;
        else
            out_ << "attitude view: exported the setup to " << options_.export_on_exit << "\n";
    }
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    const auto messages = render::vulkan_validation_messages(*device_);
    for (const auto& m : messages)
        err_ << "attitude: vulkan validation: " << m << "\n";
    if (options_.print_device_objects) {
        // What the last frame needed: the model's mesh and textures, the
        // overlay buffers, the panels' font; nothing of a model replaced.
        const render::LiveObjects live = device_->live_objects();
        out_ << "attitude view: device objects at exit: " << live.meshes << " meshes, "
             << live.textures << " textures, " << live.geometries << " geometries\n";
    }
    painter_.reset();
    device_.reset();
    return status;
}

}  // namespace

const std::vector<std::string>& panel_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const Viewer::PanelEntry& panel : Viewer::panel_table())
            out.emplace_back(panel.id);
        return out;
    }();
    return names;
}

int run_viewer(render::Window& window, const ViewerOptions& options, std::ostream& out,
               std::ostream& err) {
    Viewer viewer(window, options, out, err);
    return viewer.run();
}

}  // namespace attitude::viewer
