// Scenario import and export, and opening a model.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/orientation_spec.hpp"
#include "model/gltf_loader.hpp"
#include "scene/frame.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
    const fs::path d =
        fs::temp_directory_path() / ("attitude-viewer-state-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

// A state someone has played with: every exported field off its default.
ViewerState edited_state() {
    ViewerState state;
    EXPECT_TRUE(state.set_key(0, key_from_spec("look:3,-4,5")));
    EXPECT_TRUE(state.set_key(1, key_from_spec("euler:zxz:10,20,30")));
    EXPECT_TRUE(state.set_method_enabled(Method::Nlerp, true));
    EXPECT_TRUE(state.set_method_enabled(Method::ExpMapLerp, false));
    state.set_order(*AxisOrder::parse("yzx"));
    state.set_long_way(true);
    state.playback().set_t(0.3125);
    state.orbit(40, 25, 800, 600);
    state.pan(-7, 3, 800, 600);
    state.zoom(1.5);
    state.overlays().ground_grid = true;
    state.overlays().labels = false;
    state.set_frame_size(1100, 620);
    return state;
}

TEST(Export, RoundTripsThroughJson) {
    const ViewerState state = edited_state();
    const Scenario exported = state.exported_scenario();
    const auto parsed = parse_scenario(state.exported_json(), "exported.json", "");
    ASSERT_TRUE(parsed) << parsed.error().message;
    EXPECT_EQ(*parsed, exported);
}

TEST(Export, DescribesTheFrameOnScreen) {
    const ViewerState state = edited_state();
    const Scenario s = state.exported_scenario();
    EXPECT_EQ(s.t, std::vector<double>{0.3125});
    EXPECT_FALSE(s.frames);
    EXPECT_FALSE(s.observer_arc);
    // The observer on screen; its angle of view spans each cell's smaller
    // side (cell_fov_axis), which the auto layout's cells decide.
    Scenario::ObserverSettings on_screen = state.scenario().observer;
    on_screen.fov_axis = scene::smaller_side(state.viewport_cells().front().rect);
    EXPECT_EQ(s.observer, on_screen);
    EXPECT_NE(s.observer.eye, Scenario{}.observer.eye);
    EXPECT_EQ(s.methods, state.scenario().methods);
    EXPECT_TRUE(std::find(s.methods.begin(), s.methods.end(), Method::Nlerp) != s.methods.end());
    EXPECT_EQ(s.order, *AxisOrder::parse("yzx"));
    EXPECT_TRUE(s.long_way);
    EXPECT_TRUE(s.overlays.ground_grid);
    EXPECT_FALSE(s.overlays.labels);
    EXPECT_EQ(s.image.width, 1100);
    EXPECT_EQ(s.image.height, 620);
    EXPECT_EQ(to_spec(*s.keys.from), "look:3,-4,5:0,1,0");
    EXPECT_EQ(s.layout, Layout::Auto);  // rows and columns for the frame's shape
}

TEST(Import, AFileBecomesTheStateAndExportsBackTheSame) {
    const fs::path file = temp_dir() / "lesson.json";
    write(file, R"({"name": "lesson", "keys": {"from": "fixed:zyx:5,10,15", "to": "quat:0,0,1,0"},
                    "methods": ["slerp"], "layout": "single", "t": [0.75], "long_way": true,
                    "observer": {"eye": [1, 2, 6], "fov_deg": 30}, "image": {"width": 640, "height": 480}})");
    ViewerState state;
    ASSERT_TRUE(state.open_scenario_file(file.string())) << state.message().text;
    EXPECT_EQ(state.t(), 0.75);
    EXPECT_EQ(state.scenario().methods, std::vector<Method>{Method::Slerp});
    const auto original = load_scenario_file(file.string());
    ASSERT_TRUE(original);
    EXPECT_EQ(state.exported_scenario(), *original);  // nothing to change: single, one t, no arc
    EXPECT_EQ(state.preset_name(), "");
}

TEST(Import, ABadFileChangesNothing) {
    const fs::path file = temp_dir() / "bad.json";
    write(file, R"({"keys": {"from": "fixed:xyz:0,0,0", "to": "axis:0,0,0:10"}})");
    ViewerState state = edited_state();
    const Scenario before = state.scenario();
    const double t = state.t();
    const auto r = state.open_scenario_file(file.string());
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("bad.json"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("$.keys.to"), std::string::npos) << r.error().message;
    EXPECT_EQ(state.scenario(), before);
    EXPECT_EQ(state.t(), t);
    EXPECT_EQ(state.message().level, Message::Level::Error);
    EXPECT_FALSE(state.open_scenario_file((temp_dir() / "missing.json").string()));
}

TEST(Import, AScenarioWithoutKeysIsRefused) {
    EXPECT_FALSE(ViewerState::from_scenario(Scenario{}));
}

TEST(Model, APathIsCheckedBeforeItIsPending) {
    const fs::path dir = temp_dir();
    write(dir / "notes.txt", "hello");
    ViewerState state;
    EXPECT_FALSE(state.request_model((dir / "missing.glb").string()));
    EXPECT_NE(state.message().text.find("no such file"), std::string::npos);
    EXPECT_FALSE(state.request_model((dir / "notes.txt").string()));
    EXPECT_NE(state.message().text.find(".gltf or .glb"), std::string::npos);
    EXPECT_FALSE(state.request_model(dir.string()));
    EXPECT_FALSE(state.pending_model());
    EXPECT_EQ(state.scenario().model.path, std::string(kBuiltinAircraft));
}

TEST(Model, AGoodModelReplacesTheOldOne) {
    const std::string path = std::string(ATTITUDE_DATA_DIR) + "/aircraft.glb";
    ViewerState state;
    ASSERT_TRUE(state.request_model(path));
    ASSERT_TRUE(state.pending_model());
    EXPECT_TRUE(fs::path(*state.pending_model()).is_absolute());
    ASSERT_TRUE(model::load_gltf(*state.pending_model(), {}));
    state.accept_pending_model();
    EXPECT_FALSE(state.pending_model());
    EXPECT_TRUE(fs::equivalent(state.scenario().model.path, path));
    // and the exported scenario names it
    const auto parsed = parse_scenario(state.exported_json(), "x.json", "");
    ASSERT_TRUE(parsed);
    EXPECT_EQ(parsed->model.path, state.scenario().model.path);
}

TEST(Model, ABadModelKeepsThePreviousOne) {
    const fs::path bad = temp_dir() / "broken.GLB";  // the extension in any case
    write(bad, "glTF but not really");
    ViewerState state;
    ASSERT_TRUE(state.request_model(bad.string()));
    const auto loaded = model::load_gltf(*state.pending_model(), {});
    ASSERT_FALSE(loaded);
    state.reject_pending_model(loaded.error().message);
    EXPECT_FALSE(state.pending_model());
    EXPECT_EQ(state.scenario().model.path, std::string(kBuiltinAircraft));
    EXPECT_EQ(state.message().level, Message::Level::Error);
    EXPECT_NE(state.message().text.find("keeping the previous model"), std::string::npos);
    EXPECT_NE(state.message().text.find("broken.GLB"), std::string::npos) << state.message().text;
}

TEST(Export, AnEditedPresetIsNoLongerNamedAfterIt) {
    ViewerState state;
    ASSERT_TRUE(state.open_preset("gimbal-lock", std::string(ATTITUDE_DATA_DIR) + "/scenarios"));
    state.orbit(30, 0, 800, 600);  // the view is not what a preset is about
    EXPECT_EQ(state.exported_scenario().name, "gimbal-lock");
    const std::string description = state.exported_scenario().description;
    ASSERT_TRUE(state.set_key(1, key_from_spec("axis:0,0,1:30")));
    const Scenario s = state.exported_scenario();
    EXPECT_EQ(s.name, "gimbal-lock-edited");
    EXPECT_NE(s.description, description);
    EXPECT_NE(s.description.find("Edited in attitude view from gimbal-lock"), std::string::npos)
        << s.description;
    // Back as it was: the preset's own name again.
    state.reset();
    EXPECT_EQ(state.exported_scenario().name, "gimbal-lock");
    // A method turned on is an edit too.
    ASSERT_TRUE(state.set_method_enabled(Method::Nlerp, true));
    EXPECT_EQ(state.exported_scenario().name, "gimbal-lock-edited");
}

TEST(Export, ResetOnTheRoundOffExperimentSaysWhy) {
    ViewerState state;
    ASSERT_TRUE(state.open_preset("round-off", std::string(ATTITUDE_DATA_DIR) + "/scenarios"));
    ASSERT_TRUE(state.run(Command::Reset));
    EXPECT_EQ(state.message().level, Message::Level::Info);
    EXPECT_NE(state.message().text.find("nothing to reset"), std::string::npos);
}

}  // namespace
}  // namespace attitude::viewer
