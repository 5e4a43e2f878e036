// Commands: copy into a key, swap, reset, methods, options, arcball, shortcuts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "core/orientation_spec.hpp"
#include "unit/test_helpers.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

using test::MatNear;

TEST(Commands, CopyTheInterpolatedOrientationIntoAKey) {
    ViewerState state;
    state.playback().set_t(0.3);
    const Interpolated slerp =
        interpolate(Method::Slerp, state.key(0), state.key(1), 0.3, state.options());
    ASSERT_TRUE(state.copy_interpolated_to_key(Method::Slerp, 1));
    EXPECT_TRUE(MatNear(state.key(1).matrix(), slerp.matrix, 1e-12));
    EXPECT_EQ(state.key(1).representation(), Representation::Fixed);  // the key's form is kept
    EXPECT_EQ(state.message().level, Message::Level::Info);
}

TEST(Commands, CopyingMatrixLerpTakesItsNearestRotationAndSaysSo) {
    auto state = ViewerState::from_scenario([] {
        Scenario s;
        s.keys.from = *parse_orientation_spec("axis:0,1,0:90");
        s.keys.to = *parse_orientation_spec("axis:0,1,0:-90");
        return s;
    }());
    ASSERT_TRUE(state);
    state->playback().set_t(0.25);
    const Interpolated r = interpolate(Method::MatrixLerp, state->key(0), state->key(1), 0.25);
    ASSERT_TRUE(state->copy_interpolated_to_key(Method::MatrixLerp, 0));
    EXPECT_TRUE(is_rotation(state->key(0).matrix(), 1e-12));
    EXPECT_TRUE(MatNear(state->key(0).matrix(), to_matrix(r.quat), 1e-12));
    EXPECT_NE(state->message().text.find("nearest rotation"), std::string::npos)
        << state->message().text;
}

TEST(Commands, SwapKeys) {
    ViewerState state;
    const std::string a = to_spec(state.key(0)), b = to_spec(state.key(1));
    state.swap_keys();
    EXPECT_EQ(to_spec(state.key(0)), b);
    EXPECT_EQ(to_spec(state.key(1)), a);
}

TEST(Commands, ResetReturnsToTheOpenedScenario) {
    Scenario s;
    s.keys.from = *parse_orientation_spec("quat:1,0,0,0");
    s.keys.to = *parse_orientation_spec("exp:0,1,0");
    s.t = {0.2, 0.8};
    auto state = ViewerState::from_scenario(s);
    ASSERT_TRUE(state);
    EXPECT_EQ(state->t(), 0.2);
    ASSERT_TRUE(state->set_key(0, key_from_fixed(AxisOrder::xyz(), {1, 2, 3})));
    state->playback().set_t(0.9);
    state->zoom(3);
    ASSERT_TRUE(state->set_method_enabled(Method::Slerp, false));
    state->reset();
    EXPECT_EQ(to_spec(state->key(0)), "quat:1,0,0,0");
    EXPECT_EQ(state->t(), 0.2);
    EXPECT_EQ(state->scenario().observer, s.observer);
    EXPECT_TRUE(state->method_enabled(Method::Slerp));
}

TEST(Commands, MethodsStayInCanonicalOrderAndOneStaysOn) {
    ViewerState state;
    ASSERT_TRUE(state.set_method_enabled(Method::Nlerp, true));
    ASSERT_TRUE(state.set_method_enabled(Method::MatrixLerpOrtho, true));
    ASSERT_TRUE(state.set_method_enabled(Method::FixedLerp, false));
    const std::vector<Method> expected{Method::MatrixLerp, Method::AxisAngleLerp,   Method::Slerp,
                                       Method::ExpMapLerp, Method::MatrixLerpOrtho, Method::Nlerp};
    EXPECT_EQ(state.scenario().methods, expected);
    for (Method m : expected) {
        if (m == Method::Nlerp) break;
        ASSERT_TRUE(state.set_method_enabled(m, false));
    }
    EXPECT_FALSE(state.set_method_enabled(Method::Nlerp, false));
    EXPECT_EQ(state.scenario().methods, std::vector<Method>{Method::Nlerp});
    EXPECT_EQ(state.selected_method(), Method::Nlerp);
}

TEST(Commands, LongWayAndOrderReachTheMethods) {
    ViewerState state;
    const Interpolated short_way =
        interpolate(Method::Slerp, state.key(0), state.key(1), 0.5, state.options());
    ASSERT_TRUE(state.run(Command::ToggleLongWay));
    EXPECT_TRUE(state.scenario().long_way);
    const Interpolated long_way =
        interpolate(Method::Slerp, state.key(0), state.key(1), 0.5, state.options());
    EXPECT_GT(Degrees(rotation_angle_between(short_way.quat, long_way.quat)).value, 90);
    ASSERT_TRUE(state.run(Command::CycleOrder));
    EXPECT_EQ(state.options().order, AxisOrder::all()[1]);
}

TEST(Commands, ArcballDragTurnsTheKeyAndCancelRestoresIt) {
    ViewerState state;
    const Orientation start = state.key(1);
    const auto basis = view_basis({{0, 0, 5}, {0, 0, 0}});  // screen right +x, up +y
    ASSERT_TRUE(basis);
    const ArcballCircle ball{200, 200, 100};
    state.begin_arcball(1, ball, *basis, 200, 200);
    EXPECT_TRUE(state.arcball_active());
    const double arc = to_radians(20);
    state.update_arcball(200 + 100 * std::sin(arc), 200, false);  // a turn of 40 degrees about +y
    const Quat expected = then(start.quat(), to_quat(AxisAngle{{0, 1, 0}, Degrees(40)}));
    EXPECT_TRUE(MatNear(state.key(1).matrix(), to_matrix(expected), 1e-9));
    EXPECT_EQ(state.key(1).representation(), start.representation());
    state.cancel_arcball();
    EXPECT_FALSE(state.arcball_active());
    EXPECT_TRUE(MatNear(state.key(1).matrix(), start.matrix(), 0));
}

TEST(Commands, SnappedArcballTurnsByWholeFifteenDegreeSteps) {
    ViewerState state;
    const Orientation start = state.key(0);
    const auto basis = view_basis({{3, 2, 5}, {0, 0, 0}});
    ASSERT_TRUE(basis);
    const ArcballCircle ball{200, 200, 100};
    state.begin_arcball(0, ball, *basis, 190, 215);
    for (const auto& [x, y] :
         {std::pair{231.0, 170.0}, {160.0, 260.0}, {205.0, 199.0}, {290.0, 120.0}}) {
        state.update_arcball(x, y, true);
        const double turned =
            Degrees(rotation_angle_between(start.quat(), state.key(0).quat())).value;
        const double steps = turned / 15;
        EXPECT_NEAR(steps, std::round(steps), 1e-6) << turned;
    }
    state.end_arcball();
    EXPECT_FALSE(state.arcball_active());
}

// A shortcut as the window matches it: its modifiers as a set and its key,
// case-insensitive ("Shift+Ctrl+e" and "Ctrl+Shift+E" are the same press).
std::pair<std::set<std::string>, std::string> key_and_modifiers(std::string_view keys) {
    std::set<std::string> modifiers;
    std::string text(keys);
    for (auto& c : text)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::size_t plus;
    // A trailing "+" would be the key itself, not a separator.
    while ((plus = text.find('+')) != std::string::npos && plus + 1 < text.size()) {
        modifiers.insert(text.substr(0, plus));
        text.erase(0, plus + 1);
    }
    return {modifiers, text};
}

TEST(Commands, NoTwoShortcutsShareAKeyAndModifiers) {
    std::set<std::pair<std::set<std::string>, std::string>> presses;
    for (const Shortcut& s : shortcuts()) {
        EXPECT_TRUE(presses.insert(key_and_modifiers(s.keys)).second) << "taken twice: " << s.keys;
        EXPECT_FALSE(s.description.empty()) << s.keys;
        for (const auto& m : key_and_modifiers(s.keys).first)
            EXPECT_TRUE(m == "ctrl" || m == "shift" || m == "alt") << s.keys;
    }
}

TEST(Commands, SelectingAKeyIsReachableFromTheKeyboard) {
    ViewerState state;
    const auto it = std::find_if(shortcuts().begin(), shortcuts().end(),
                                 [](const Shortcut& s) { return s.command == Command::SwitchKey; });
    ASSERT_NE(it, shortcuts().end());
    EXPECT_EQ(state.selected_key(), 0);
    ASSERT_TRUE(state.run(Command::SwitchKey));
    EXPECT_EQ(state.selected_key(), 1);
    ASSERT_TRUE(state.run(Command::SwitchKey));
    EXPECT_EQ(state.selected_key(), 0);
}

TEST(Commands, EveryCommandHasOneShortcutOrIsMenuOnlyAndRuns) {
    std::map<int, int> count;
    for (const Shortcut& s : shortcuts())
        ++count[static_cast<int>(s.command)];
    for (const MenuOnlyCommand& m : menu_only_commands()) {
        ++count[static_cast<int>(m.command)];
        EXPECT_FALSE(m.where.empty());
    }
    for (int c = 0; c < kCommandCount; ++c) {
        EXPECT_EQ(count[c], 1) << "command " << c
                               << " needs exactly one shortcut or menu-only entry";
        ViewerState state;
        EXPECT_TRUE(state.run(static_cast<Command>(c))) << c;
    }
    EXPECT_EQ(count.size(), static_cast<std::size_t>(kCommandCount));
}

TEST(Commands, RequestsForTheWindowQueueInOrder) {
    ViewerState state;
    ASSERT_TRUE(state.run(Command::NextPreset));
    ASSERT_TRUE(state.run(Command::ScreenshotWithPanels));
    ASSERT_TRUE(state.run(Command::Quit));
    EXPECT_EQ(state.take_request(), Command::NextPreset);
    EXPECT_EQ(state.take_request(), Command::ScreenshotWithPanels);
    EXPECT_EQ(state.take_request(), Command::Quit);
    EXPECT_EQ(state.take_request(), std::nullopt);
}

TEST(Commands, PlaybackAndRequestsFromTheKeyboard) {
    ViewerState state;
    ASSERT_TRUE(state.run(Command::TogglePlay));
    EXPECT_TRUE(state.playback().playing());
    ASSERT_TRUE(state.run(Command::StepForward));
    EXPECT_FALSE(state.playback().playing());
    ASSERT_TRUE(state.run(Command::GoToEnd));
    EXPECT_EQ(state.t(), 1);
    const double speed = state.playback().speed();
    ASSERT_TRUE(state.run(Command::SpeedUp));
    EXPECT_EQ(state.playback().speed(), 2 * speed);
    ASSERT_TRUE(state.run(Command::Screenshot));
    EXPECT_EQ(state.take_request(), Command::Screenshot);
    EXPECT_EQ(state.take_request(), std::nullopt);
    ASSERT_TRUE(state.run(Command::ToggleHelp));
    EXPECT_TRUE(state.help_shown());
}

// docs/viewer.md's key table ("| key | what it does |") names exactly the
// keys of shortcuts(), the table F1's help is drawn from: a shortcut added
// or renamed without its line there (or a line left for one removed) fails
// here. A row may name several keys: "Right, Left", "1 .. 5".
TEST(Shortcuts, DocsViewerListsExactlyTheShortcutTable) {
    std::ifstream in(std::string(ATTITUDE_DATA_DIR) + "/../docs/viewer.md");
    ASSERT_TRUE(in) << "docs/viewer.md";
    std::ostringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    const std::size_t start = doc.find("| key | what it does |");
    ASSERT_NE(start, std::string::npos);
    std::set<std::string> documented;
    std::istringstream rows(doc.substr(start));
    std::string row;
    std::getline(rows, row);  // the header
    std::getline(rows, row);  // | --- | --- |
    while (std::getline(rows, row) && row.rfind("| ", 0) == 0) {
        const std::string keys = row.substr(2, row.find(" |", 2) - 2);
        if (const std::size_t dots = keys.find(" .. "); dots != std::string::npos) {
            for (int k = std::stoi(keys.substr(0, dots)); k <= std::stoi(keys.substr(dots + 4));
                 ++k)
                documented.insert(std::to_string(k));
            continue;
        }
        std::size_t from = 0;
        while (from <= keys.size()) {
            std::size_t comma = keys.find(", ", from);
            if (comma == std::string::npos) comma = keys.size();
            documented.insert(keys.substr(from, comma - from));
            from = comma + 2;
        }
    }
    std::set<std::string> table;
    for (const Shortcut& s : shortcuts())
        table.insert(std::string(s.keys));
    EXPECT_EQ(documented, table);
}

}  // namespace
}  // namespace attitude::viewer
