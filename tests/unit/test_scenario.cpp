// Scenario files (SPEC section 7, docs/scenarios.md): defaults, every field,
// the presets, the round trip through to_json, the exact error messages, and
// --set overrides.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/orientation_spec.hpp"
#include "core/scenario.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

namespace fs = std::filesystem;

const std::string kPresets =
    (fs::path(__FILE__).parent_path() / "../../assets/scenarios").lexically_normal().string();

constexpr const char* kKeys = R"("keys": {"from": "fixed:xyz:0,90,0", "to": "fixed:xyz:90,45,90"})";

// A scenario file with the keys and `more` (fields separated by commas).
std::string with_keys(const std::string& more = "") {
    return std::string("{") + kKeys + (more.empty() ? "" : ", " + more) + "}";
}

Scenario parses(const std::string& text, const std::string& base = "/base") {
    auto r = parse_scenario(text, "s.json", base);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? *r : Scenario{};
}

std::string fails(const std::string& text) {
    auto r = parse_scenario(text, "s.json", "/base");
    EXPECT_FALSE(r.ok()) << text;
    return r.ok() ? "" : r.error().message;
}

std::string override_fails(const std::string& key, const std::string& value, Scenario s = {}) {
    const Scenario before = s;
    auto r = apply_override(s, key, value);
    EXPECT_FALSE(r.ok()) << key << "=" << value;
    EXPECT_TRUE(s == before) << "a failed override changed the scenario";
    return r.ok() ? "" : r.error().message;
}

Scenario overridden(Scenario s, const std::string& key, const std::string& value) {
    auto r = apply_override(s, key, value);
    EXPECT_TRUE(r.ok()) << key << "=" << value << ": " << (r.ok() ? "" : r.error().message);
    return s;
}

const char* kFullScenario = R"({
  "name": "full",
  "description": "every field away from its default",
  "model": {"path": "models/plane.gltf", "placement": "as-authored", "scene": 2},
  "keys": {"from": "euler:zyx:10,20,30", "to": "quat:0.5,0.5,0.5,0.5"},
  "methods": ["nlerp", "slerp", "matrix-ortho"],
  "order": "zxz",
  "long_way": true,
  "frames": 7,
  "layout": "grid",
  "observer": {"eye": [1, 2, 3], "coi": [0.5, -1, 2], "tilt_deg": -15, "fov_deg": 45.5,
               "fov_axis": "vertical", "near": 0.5, "far": 250},
  "observer_arc": {"from_deg": -30, "to_deg": 210, "radius": 4.5, "plane": "xy"},
  "image": {"width": 640, "height": 480, "samples": 8, "background": [0.1, 0.2, 0.3, 0.5],
            "transparent": true},
  "overlays": {"labels": false, "world_axes": false, "ground_grid": true, "local_axes": false,
               "key_ghosts": false, "nose_path": false, "rotation_axis": false, "label_size": 21.5,
               "label_color": "#ff8000", "line_width": 3.5},
  "lighting": {"direction": [0, 0, -2], "ambient": 0.6},
  "golden": {"per_pixel_threshold": 3, "max_differing_fraction": 0.25, "min_ssim": 0.5}
})";

// ---- defaults -------------------------------------------------------------------

TEST(Scenario, DefaultsAreAFiveMethodRowOfTheBundledAircraft) {
    const Scenario s;
    EXPECT_EQ(s.name, "");
    EXPECT_EQ(s.model.path, "builtin:aircraft");
    EXPECT_EQ(s.model.placement, ModelPlacement::Fit);
    EXPECT_FALSE(s.model.scene);
    EXPECT_FALSE(s.keys.from);
    EXPECT_FALSE(s.keys.to);
    EXPECT_EQ(s.methods, std::vector<Method>(kFiveMethods.begin(), kFiveMethods.end()));
    EXPECT_EQ(s.order, AxisOrder::xyz());
    EXPECT_FALSE(s.long_way);
    EXPECT_EQ(s.t, std::vector<double>{0.5});
    EXPECT_FALSE(s.frames);
    EXPECT_EQ(s.layout, Layout::Row);
    // In front (+z), to the left (+x, the port side) and above (+y) the aircraft.
    EXPECT_GT(s.observer.eye.x, 0);
    EXPECT_GT(s.observer.eye.y, 0);
    EXPECT_GT(s.observer.eye.z, 0);
    EXPECT_EQ(s.observer.coi, (Vec3{0, 0, 0}));
    EXPECT_EQ(s.observer.up, (Vec3{0, 1, 0}));
    EXPECT_FALSE(s.observer.tilt_deg);
    EXPECT_EQ(s.observer.fov_axis, FovAxis::Horizontal);
    EXPECT_LT(s.observer.near, s.observer.far);
    EXPECT_FALSE(s.observer_arc);
    EXPECT_EQ(s.image.width, 1280);
    EXPECT_EQ(s.image.height, 720);
    EXPECT_EQ(s.image.samples, 4);
    EXPECT_FALSE(s.image.transparent);
    EXPECT_TRUE(s.overlays.labels && s.overlays.world_axes && s.overlays.local_axes &&
                s.overlays.key_ghosts && s.overlays.nose_path && s.overlays.rotation_axis);
    EXPECT_FALSE(s.overlays.ground_grid);
    EXPECT_EQ(s.lighting.ambient, 0.25);
    EXPECT_EQ(s.golden.per_pixel_threshold, 2);
    EXPECT_EQ(s.golden.max_differing_fraction, 0.0002);
    EXPECT_EQ(s.golden.min_ssim, 0.999);
}

TEST(Scenario, AFileWithOnlyTheKeysGetsEveryDefault) {
    Scenario expected;
    expected.keys.from = *parse_orientation_spec("fixed:xyz:0,90,0");
    expected.keys.to = *parse_orientation_spec("fixed:xyz:90,45,90");
    EXPECT_TRUE(parses(with_keys()) == expected);
}

TEST(Scenario, ADefaultScenarioIsIncompleteUntilBothKeysAreSet) {
    Scenario s;
    EXPECT_EQ(check_complete(s).error().message,
              "keys.from is not set (give it in the scenario file or with --set keys.from=SPEC)");
    s = overridden(s, "keys.from", "quat:1,0,0,0");
    EXPECT_EQ(check_complete(s).error().message,
              "keys.to is not set (give it in the scenario file or with --set keys.to=SPEC)");
    s = overridden(s, "keys.to", "axis:0,1,0:90");
    EXPECT_TRUE(check_complete(s).ok());
}

// ---- every field ----------------------------------------------------------------

TEST(Scenario, EveryFieldIsRead) {
    const Scenario s = parses(kFullScenario);
    EXPECT_EQ(s.name, "full");
    EXPECT_EQ(s.description, "every field away from its default");
    EXPECT_EQ(s.model.path, "/base/models/plane.gltf");
    EXPECT_EQ(s.model.placement, ModelPlacement::AsAuthored);
    EXPECT_EQ(s.model.scene, 2);
    ASSERT_TRUE(s.keys.from && s.keys.to);
    EXPECT_EQ(s.keys.from->representation(), Representation::Euler);
    EXPECT_TRUE(test::MatNear(s.keys.from->matrix(),
                              parse_orientation_spec("euler:zyx:10,20,30")->matrix(), 0));
    EXPECT_EQ(s.keys.to->representation(), Representation::Quaternion);
    EXPECT_EQ(s.methods,
              (std::vector<Method>{Method::Nlerp, Method::Slerp, Method::MatrixLerpOrtho}));
    EXPECT_EQ(s.order.name(), "zxz");
    EXPECT_TRUE(s.long_way);
    EXPECT_EQ(s.frames, 7);
    EXPECT_TRUE(s.t.empty());
    EXPECT_EQ(s.layout, Layout::Grid);
    EXPECT_EQ(s.observer.eye, (Vec3{1, 2, 3}));
    EXPECT_EQ(s.observer.coi, (Vec3{0.5, -1, 2}));
    EXPECT_EQ(s.observer.tilt_deg, -15);
    EXPECT_EQ(s.observer.fov_deg, 45.5);
    EXPECT_EQ(s.observer.fov_axis, FovAxis::Vertical);
    EXPECT_EQ(s.observer.near, 0.5);
    EXPECT_EQ(s.observer.far, 250);
    ASSERT_TRUE(s.observer_arc);
    EXPECT_EQ(s.observer_arc->from_deg, -30);
    EXPECT_EQ(s.observer_arc->to_deg, 210);
    EXPECT_EQ(s.observer_arc->radius, 4.5);
    EXPECT_EQ(s.observer_arc->plane, ArcPlane::XY);
    EXPECT_EQ(s.image.width, 640);
    EXPECT_EQ(s.image.height, 480);
    EXPECT_EQ(s.image.samples, 8);
    EXPECT_EQ(s.image.background, (Rgba{0.1, 0.2, 0.3, 0.5}));
    EXPECT_TRUE(s.image.transparent);
    EXPECT_FALSE(s.overlays.labels || s.overlays.world_axes || s.overlays.local_axes ||
                 s.overlays.key_ghosts || s.overlays.nose_path || s.overlays.rotation_axis);
    EXPECT_TRUE(s.overlays.ground_grid);
    EXPECT_EQ(s.overlays.label_size, 21.5);
    EXPECT_EQ(s.overlays.label_color, (Rgba{1, 128 / 255.0, 0, 1}));
    EXPECT_EQ(s.overlays.line_width, 3.5);
    EXPECT_EQ(s.lighting.direction, (Vec3{0, 0, -2}));
    EXPECT_EQ(s.lighting.ambient, 0.6);
    EXPECT_EQ(s.golden.per_pixel_threshold, 3);
    EXPECT_EQ(s.golden.max_differing_fraction, 0.25);
    EXPECT_EQ(s.golden.min_ssim, 0.5);
}

TEST(Scenario, UpHintTAllMethodsAndHexColours) {
    const Scenario s = parses(with_keys(R"("methods": "all", "t": [0, 0.25, 1],
        "observer": {"up": [0, 0, 1]}, "image": {"background": "#FF8000"}, "model": {"scene": null})"));
    EXPECT_EQ(s.methods, std::vector<Method>(kAllMethods.begin(), kAllMethods.end()));
    EXPECT_EQ(s.t, (std::vector<double>{0, 0.25, 1}));
    EXPECT_FALSE(s.frames);
    EXPECT_EQ(s.observer.up, (Vec3{0, 0, 1}));
    EXPECT_FALSE(s.observer.tilt_deg);
    EXPECT_EQ(s.image.background, (Rgba{1, 128 / 255.0, 0, 1}));
    EXPECT_FALSE(s.model.scene);
    EXPECT_EQ(parses(with_keys(R"("image": {"background": "#10203040"})")).image.background,
              (Rgba{16 / 255.0, 32 / 255.0, 48 / 255.0, 64 / 255.0}));
    // Integers may be written as integral floats.
    EXPECT_EQ(parses(with_keys(R"("image": {"width": 6.4e2})")).image.width, 640);
}

TEST(Scenario, ModelPathsResolveAgainstTheBaseFolder) {
    const auto path = [](const char* p, const std::string& base) {
        return parses(with_keys(std::string(R"("model": {"path": ")") + p + "\"}"), base)
            .model.path;
    };
    EXPECT_EQ(path("plane.glb", "/data/scenes"), "/data/scenes/plane.glb");
    EXPECT_EQ(path("../models/plane.glb", "/data/scenes"), "/data/models/plane.glb");
    EXPECT_EQ(path("/abs/plane.glb", "/data/scenes"), "/abs/plane.glb");
    EXPECT_EQ(path("builtin:aircraft", "/data/scenes"), "builtin:aircraft");
    EXPECT_EQ(path("plane.glb", ""), "plane.glb");
}

// ---- presets -----------------------------------------------------------------------

TEST(ScenarioPresets, EveryPresetLoadsAndIsTheOnlyFileOfItsName) {
    std::set<std::string> files;
    for (const auto& entry : fs::directory_iterator(kPresets))
        files.insert(entry.path().stem().string());
    const auto names = preset_names();
    EXPECT_EQ(files, std::set<std::string>(names.begin(), names.end()));
    for (const std::string& name : names) {
        auto s = load_preset(name, kPresets);
        ASSERT_TRUE(s.ok()) << name << ": " << s.error().message;
        EXPECT_EQ(s->name, name);
        EXPECT_GT(s->description.size(), 100u) << name;
        EXPECT_TRUE(check_complete(*s).ok()) << name;
    }
}

TEST(ScenarioPresets, EachShowsWhatTheChapterShows) {
    const Scenario gimbal = *load_preset("gimbal-lock", kPresets);
    EXPECT_EQ(to_spec(*gimbal.keys.from), "fixed:xyz:0,90,0");
    EXPECT_EQ(to_spec(*gimbal.keys.to), "fixed:xyz:90,45,90");
    EXPECT_EQ(gimbal.layout, Layout::Grid);
    EXPECT_EQ(gimbal.t, (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
    EXPECT_EQ(gimbal.methods, std::vector<Method>(kFiveMethods.begin(), kFiveMethods.end()));

    const Scenario nonsense = *load_preset("matrix-nonsense", kPresets);
    EXPECT_TRUE(
        test::MatNear(nonsense.keys.from->matrix(), rotation_about(Axis::Y, Degrees(90)), 1e-15));
    EXPECT_TRUE(
        test::MatNear(nonsense.keys.to->matrix(), rotation_about(Axis::Y, Degrees(-90)), 1e-15));
    EXPECT_EQ(nonsense.t, std::vector<double>{0.5});
    EXPECT_EQ(nonsense.layout, Layout::Row);

    const Scenario placement = *load_preset("aircraft-placement", kPresets);
    EXPECT_TRUE(test::MatNear(placement.keys.from->matrix(), Mat3::identity(), 0));
    EXPECT_EQ(to_spec(*placement.keys.to), "look:3,-4,5:0,1,0");
    EXPECT_EQ(placement.t, std::vector<double>{0.5});

    const Scenario flip = *load_preset("up-vector-flip", kPresets);
    EXPECT_EQ(flip.layout, Layout::Single);
    EXPECT_EQ(flip.methods, std::vector<Method>{Method::Slerp});
    EXPECT_EQ(flip.frames, 9);
    ASSERT_TRUE(flip.observer_arc);
    // The observer passes over the COI between two frames, and is never straight over it.
    bool before = false, after = false;
    for (size_t i = 0; i < 9; ++i) {
        const Observer o = observer_for_frame(flip, i);
        const Vec3 w = o.coi - o.eye;
        EXPECT_GT(length(cross(w, Vec3{0, 1, 0})), 1e-3 * length(w)) << "frame " << i;
        (w.z < 0 ? before : after) = true;
    }
    EXPECT_TRUE(before && after);
}

TEST(ScenarioPresets, AnUnknownPresetListsTheKnownOnes) {
    EXPECT_EQ(load_preset("moon", kPresets).error().message,
              "unknown preset 'moon' (valid: gimbal-lock, matrix-nonsense, aircraft-placement, "
              "up-vector-flip, sequence-loop, euler-wobble, hemisphere-flip, round-off)");
}

TEST(ScenarioPresets, TheExampleInTheDocsParses) {
    std::ifstream in(fs::path(kPresets) / "../../docs/scenarios.md");
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t start = doc.find("```json\n");
    ASSERT_NE(start, std::string::npos);
    const size_t end = doc.find("```", start + 8);
    auto s = parse_scenario(doc.substr(start + 8, end - start - 8), "docs/scenarios.md", "");
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->layout, Layout::Grid);
    EXPECT_TRUE(s->overlays.ground_grid);
}

// ---- round trip -----------------------------------------------------------------------

TEST(Scenario, WritingAndReadingBackGivesTheSameScenario) {
    std::vector<Scenario> cases = {
        parses(with_keys()), parses(kFullScenario),
        parses(with_keys(R"("methods": "all", "observer": {"up": [1e-300, 1, 3e11]},
                                       "image": {"background": [0.123456789, 0, 1, 1]}, "t": [0.1, 0.7])"))};
    for (const std::string& name : preset_names())
        cases.push_back(*load_preset(name, kPresets));
    cases.push_back(
        parses(R"({"roundoff": {"frames": 1234567, "frames_per_orbit": 17, "precision": "double",
        "orthonormalize": true, "approaches": ["rebuild-from-angle"], "magnify": 2.5}, "frames": 4})"));
    // Random keys, computed in radians as the viewer's dragged ones are.
    test::Random rnd(77);
    for (int k = 0; k < 500; ++k) {
        Scenario s = cases[0];
        s.keys.from = rnd.key();
        s.keys.to = rnd.key();
        auto once = parse_scenario(to_json(s), "exported.json", "");
        ASSERT_TRUE(once.ok()) << once.error().message;
        ASSERT_EQ(once->keys.from->representation(), s.keys.from->representation());
        ASSERT_TRUE(test::MatNear(once->keys.from->matrix(), s.keys.from->matrix(), 1e-14));
        ASSERT_TRUE(test::MatNear(once->keys.to->matrix(), s.keys.to->matrix(), 1e-14));
        cases.push_back(*once);
    }
    for (const Scenario& s : cases) {
        const std::string text = to_json(s);
        auto back = parse_scenario(text, "exported.json", "/elsewhere");
        ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
        EXPECT_TRUE(*back == s) << text << "\n---\n" << to_json(*back);
    }
}

TEST(Scenario, ObserverFramingIsFitByDefaultAndFixedWhereAnAngleOfViewIsGiven) {
    using Framing = Scenario::ObserverSettings::Framing;
    EXPECT_EQ(parses(with_keys()).observer.framing, Framing::Fit);
    EXPECT_EQ(Scenario{}.observer.framing, Framing::Fit);
    // An angle of view given is the angle used...
    EXPECT_EQ(parses(with_keys(R"("observer": {"fov_deg": 30})")).observer.framing, Framing::Fixed);
    EXPECT_EQ(parses(with_keys(R"("observer": {"fov_axis": "vertical"})")).observer.framing,
              Framing::Fixed);
    // ...unless framing is given too, before or after it in the file.
    for (const char* observer :
         {R"("observer": {"framing": "fit", "fov_deg": 30})",
          R"("observer": {"fov_deg": 30, "framing": "fit"})",
          R"("observer": {"framing": "fit", "fov_axis": "vertical", "fov_deg": 30})"}) {
        const Scenario s = parses(with_keys(observer));
        EXPECT_EQ(s.observer.framing, Framing::Fit) << observer;
        EXPECT_EQ(s.observer.fov_deg, 30) << observer;
    }
    EXPECT_EQ(parses(with_keys(R"("observer": {"framing": "fixed"})")).observer.framing,
              Framing::Fixed);
    // Written always (exports write fov_deg, which alone would read as fixed), and read back the
    // same.
    for (const char* observer :
         {R"("observer": {"framing": "fit"})", R"("observer": {"framing": "fixed"})",
          R"("observer": {"fov_deg": 30})"}) {
        const Scenario s = parses(with_keys(observer));
        const std::string json = to_json(s);
        EXPECT_NE(json.find(s.observer.framing == Framing::Fit ? R"("framing": "fit")"
                                                               : R"("framing": "fixed")"),
                  std::string::npos)
            << json;
        auto back = parse_scenario(json, "exported.json", "");
        ASSERT_TRUE(back.ok()) << back.error().message;
        EXPECT_TRUE(*back == s) << observer;
    }
    EXPECT_EQ(fails(with_keys(R"("observer": {"framing": "tight"})")),
              "s.json: $.observer.framing: unknown framing 'tight' (valid: fixed, fit)");
    // Overrides in the order typed: the last word holds.
    Scenario s;
    ASSERT_TRUE(apply_override(s, "observer.fov_deg", "30").ok());
    EXPECT_EQ(s.observer.framing, Framing::Fixed);
    ASSERT_TRUE(apply_override(s, "observer.framing", "fit").ok());
    EXPECT_EQ(s.observer.framing, Framing::Fit);
}

TEST(ScenarioOverrides, ABatchChecksTheRulesBetweenFieldsOnceEveryOverrideIsIn) {
    // One at a time, layout=single before methods=slerp is refused (five methods then).
    Scenario one;
    EXPECT_FALSE(apply_override(one, "layout", "single").ok());
    // As one batch, in either order, and with a shorthand's name.
    for (const std::vector<Override>& batch :
         {std::vector<Override>{{"layout", "single", "--layout single"}, {"methods", "slerp", ""}},
          std::vector<Override>{{"methods", "slerp", ""}, {"layout", "single", ""}}}) {
        Scenario s;
        ASSERT_TRUE(apply_overrides(s, batch).ok());
        EXPECT_EQ(s.layout, Layout::Single);
        EXPECT_EQ(s.methods, std::vector<Method>{Method::Slerp});
    }
    // Still disagreeing at the end: named by the override that began it,
    // saying what disagrees at the end; the scenario unchanged.
    Scenario s;
    const Scenario before = s;
    auto r = apply_overrides(
        s, {{"layout", "single", "--layout single"}, {"methods", "slerp,fixed", ""}});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "--layout single: single shows one method, but methods lists 2");
    EXPECT_TRUE(s == before);
    // A stretch that agreed again starts over: near=200 alone, after far=500.
    r = apply_overrides(
        s,
        {{"observer.near", "200", ""}, {"observer.far", "500", ""}, {"observer.far", "150", ""}});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "--set observer.far: far (150) must be greater than near (200)");
    // A bad value is refused at once, named as typed.
    r = apply_overrides(s, {{"size", "100000x100000", "--size 100000x100000"}});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message,
              "--size 100000x100000: width: 100000 is out of range (must be in [16, 8192])");
    EXPECT_FALSE(parse_override("badkey").ok());
    auto o = parse_override("observer.fov_deg=30");
    ASSERT_TRUE(o.ok());
    EXPECT_EQ(o->key, "observer.fov_deg");
    EXPECT_EQ(o->value, "30");
}

TEST(Scenario, KeysAreEqualWhenTheirAuthoredNumbersAgree) {
    const auto keys = [](const char* from) {
        Scenario::Keys k;
        k.from = *parse_orientation_spec(from);
        k.to = *parse_orientation_spec("quat:1,0,0,0");
        return k;
    };
    EXPECT_TRUE(keys("fixed:xyz:0,90,0") == keys("fixed:xyz:0,90.000000000000014,0"));
    EXPECT_FALSE(keys("fixed:xyz:0,90,0") == keys("fixed:xyz:0,90.00000000001,0"));
    EXPECT_FALSE(keys("fixed:xyz:0,90,0") ==
                 keys("fixed:xyz:360,90,0"));  // the same rotation, another key
    EXPECT_FALSE(keys("fixed:xyz:0,90,0") == keys("fixed:xzy:0,90,0"));
    EXPECT_FALSE(keys("axis:0,1,0:90") == keys("fixed:xyz:0,90,0"));
    EXPECT_FALSE(keys("quat:1,0,0,0") == Scenario::Keys{});
}

TEST(Scenario, TheExportedFileIsReadable) {
    const std::string text = to_json(*load_preset("gimbal-lock", kPresets));
    EXPECT_NE(text.find("\n  \"keys\": {\n    \"from\": \"fixed:xyz:0,90,0\",\n    \"to\": "
                        "\"fixed:xyz:90,45,90\"\n  },"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("\"t\": [0.0, 0.25, 0.5, 0.75, 1.0],"), std::string::npos) << text;
    EXPECT_NE(text.find("\"background\": \"#20242a\","), std::string::npos) << text;
    EXPECT_NE(text.find("\"observer_arc\": null,"), std::string::npos) << text;
}

// ---- errors, with their exact messages --------------------------------------------------

TEST(ScenarioErrors, UnknownFieldsNameThePathAndTheValidFields) {
    EXPECT_EQ(
        fails(with_keys(R"("colour": 1)")),
        "s.json: $.colour: unknown field (valid: name, description, model, keys, methods, curves, "
        "order, long_way, t, "
        "frames, layout, observer, observer_arc, image, overlays, lighting, golden, roundoff)");
    EXPECT_EQ(fails(with_keys(R"("observer": {"fov": 30})")),
              "s.json: $.observer.fov: unknown field (valid: eye, coi, up, tilt_deg, fov_deg, "
              "fov_axis, framing, near, far)");
    EXPECT_EQ(fails(with_keys(R"("image": {"size": [1, 2]})")),
              "s.json: $.image.size: unknown field (valid: width, height, samples, background, "
              "transparent, dpi)");
    EXPECT_EQ(
        fails(R"({"keys": {"from": "quat:1,0,0,0", "to": "quat:1,0,0,0", "via": "quat:1,0,0,0"}})"),
        "s.json: $.keys.via: unknown field (valid: from, to, animation)");
    EXPECT_EQ(fails(with_keys(R"("golden": {"max diff": 1})")),
              "s.json: $.golden[\"max diff\"]: unknown field (valid: per_pixel_threshold, "
              "max_differing_fraction, "
              "min_ssim)");
}

TEST(ScenarioErrors, WrongTypes) {
    EXPECT_EQ(fails("[1, 2]"), "s.json: $: expected an object, got an array");
    EXPECT_EQ(fails(with_keys(R"("observer": {"fov_deg": "30"})")),
              "s.json: $.observer.fov_deg: expected a number, got a string");
    EXPECT_EQ(fails(with_keys(R"("observer": {"eye": [1, 2]})")),
              "s.json: $.observer.eye: expected an array of 3 numbers, got 2 elements");
    EXPECT_EQ(fails(with_keys(R"("observer": {"eye": [1, true, 3]})")),
              "s.json: $.observer.eye[1]: expected a number, got a boolean");
    EXPECT_EQ(fails(with_keys(R"("image": {"width": 640.5})")),
              "s.json: $.image.width: expected an integer, got 640.5");
    EXPECT_EQ(fails(with_keys(R"("model": {"scene": "1"})")),
              "s.json: $.model.scene: expected an integer or null, got a string");
    EXPECT_EQ(fails(with_keys(R"("long_way": 1)")),
              "s.json: $.long_way: expected true or false, got a number");
    EXPECT_EQ(fails(with_keys(R"("overlays": true)")),
              "s.json: $.overlays: expected an object, got a boolean");
    EXPECT_EQ(fails(with_keys(R"("methods": [1])")),
              "s.json: $.methods[0]: expected a method id, got a number");
    EXPECT_EQ(fails(with_keys(R"("methods": "slerp")")),
              "s.json: $.methods: expected a list of method ids, or \"all\"; got 'slerp' (write "
              "one method as a "
              "list of one)");
    EXPECT_EQ(fails(with_keys(R"("t": 0.5)")),
              "s.json: $.t: expected an array of numbers, got a number");
    EXPECT_EQ(fails(with_keys(R"("name": null)")), "s.json: $.name: expected a string, got null");
}

TEST(ScenarioErrors, OutOfRange) {
    EXPECT_EQ(fails(with_keys(R"("observer": {"fov_deg": 180})")),
              "s.json: $.observer.fov_deg: 180 is out of range (must be in (0, 180))");
    EXPECT_EQ(fails(with_keys(R"("observer": {"near": 0})")),
              "s.json: $.observer.near: 0 is out of range (must be in (0, 1e+12])");
    EXPECT_EQ(fails(with_keys(R"("observer": {"near": 5, "far": 5})")),
              "s.json: $.observer: far (5) must be greater than near (5)");
    EXPECT_EQ(fails(with_keys(R"("image": {"width": 8193})")),
              "s.json: $.image.width: 8193 is out of range (must be in [16, 8192])");
    EXPECT_EQ(fails(with_keys(R"("image": {"height": 15})")),
              "s.json: $.image.height: 15 is out of range (must be in [16, 8192])");
    EXPECT_EQ(fails(with_keys(R"("image": {"samples": 3})")),
              "s.json: $.image.samples: 3 is not a sample count (valid: 1, 2, 4, 8)");
    EXPECT_EQ(fails(with_keys(R"("t": [0, 1.5])")),
              "s.json: $.t[1]: 1.5 is out of range (must be in [0, 1])");
    EXPECT_EQ(fails(with_keys(R"("t": [])")), "s.json: $.t: needs at least one value");
    EXPECT_EQ(fails(with_keys(R"("golden": {"per_pixel_threshold": 256})")),
              "s.json: $.golden.per_pixel_threshold: 256 is out of range (must be in [0, 255])");
    EXPECT_EQ(fails(with_keys(R"("golden": {"min_ssim": -0.1})")),
              "s.json: $.golden.min_ssim: -0.1 is out of range (must be in [0, 1])");
    EXPECT_EQ(fails(with_keys(R"("lighting": {"ambient": 2})")),
              "s.json: $.lighting.ambient: 2 is out of range (must be in [0, 1])");
    EXPECT_EQ(fails(with_keys(R"("lighting": {"direction": [0, 0, 0]})")),
              "s.json: $.lighting.direction: the zero vector has no direction");
    EXPECT_EQ(fails(with_keys(R"("observer": {"up": [0, 0, 0]})")),
              "s.json: $.observer.up: the zero vector has no direction");
    EXPECT_EQ(fails(with_keys(R"("observer": {"eye": [0, 2e12, 0]})")),
              "s.json: $.observer.eye[1]: 2e+12 is out of range (at most 1e+12 in magnitude)");
    EXPECT_EQ(fails(with_keys(R"("observer": {"tilt_deg": 400})")),
              "s.json: $.observer.tilt_deg: 400 is out of range (must be in [-360, 360])");
    EXPECT_EQ(fails(with_keys(R"("model": {"scene": -1})")),
              "s.json: $.model.scene: -1 is out of range (must be in [0, 2147483647])");
    EXPECT_EQ(fails(with_keys(R"("frames": 10001)")),
              "s.json: $.frames: 10001 is out of range (must be in [2, 10000])");
    EXPECT_EQ(fails(with_keys(R"("image": {"background": [0, 0, 1.5, 1]})")),
              "s.json: $.image.background[2]: 1.5 is out of range (must be in [0, 1])");
}

TEST(ScenarioErrors, BadOrientationSpecsCarryTheSpecParsersMessage) {
    EXPECT_EQ(fails(R"({"keys": {"from": "fixed:xxy:1,2,3", "to": "quat:1,0,0,0"}})"),
              "s.json: $.keys.from: fixed: unknown order 'xxy' (valid: xyz xzy yxz yzx zxy zyx xyx "
              "xzx yxy yzy zxz "
              "zyz)");
    EXPECT_EQ(fails(R"({"keys": {"from": "quat:1,0,0,0", "to": "quat:0,0,0,0"}})"),
              "s.json: $.keys.to: quat: the zero quaternion is not a rotation");
    EXPECT_EQ(fails(R"({"keys": {"from": "quat:1,0,0,0", "to": 5}})"),
              "s.json: $.keys.to: expected a string, got a number");
}

TEST(ScenarioErrors, MissingKeys) {
    EXPECT_EQ(fails("{}"),
              "s.json: $.keys: required ({\"from\": SPEC, \"to\": SPEC}, or [{\"time\": T, "
              "\"spec\": SPEC}, ...])");
    EXPECT_EQ(fails(R"({"keys": {"from": "quat:1,0,0,0"}})"),
              "s.json: $.keys.to: required (an orientation spec)");
    EXPECT_EQ(fails(R"({"keys": {"to": "quat:1,0,0,0"}})"),
              "s.json: $.keys.from: required (an orientation spec)");
}

TEST(ScenarioErrors, TAndFramesTogether) {
    EXPECT_EQ(fails(with_keys(R"("t": [0.5], "frames": 3)")),
              "s.json: $: give t or frames, not both");
}

TEST(ScenarioErrors, OneFrameIsNotAnAnimation) {
    EXPECT_EQ(fails(with_keys(R"("frames": 1)")),
              "s.json: $.frames: 1 is out of range (must be in [2, 10000])");
}

TEST(ScenarioErrors, EyeAtTheCentreOfInterest) {
    EXPECT_EQ(fails(with_keys(R"("observer": {"eye": [1, 2, 3], "coi": [1, 2, 3]})")),
              "s.json: $.observer: eye and coi are the same point, so there is no view direction");
}

TEST(ScenarioErrors, UpAndTiltTogether) {
    EXPECT_EQ(fails(with_keys(R"("observer": {"up": [0, 1, 0], "tilt_deg": 10})")),
              "s.json: $.observer: give up or tilt_deg, not both");
}

TEST(ScenarioErrors, BadBackgroundString) {
    EXPECT_EQ(fails(with_keys(R"("image": {"background": "#12345"})")),
              "s.json: $.image.background: '#12345' is not a colour (expected #rrggbb, #rrggbbaa, "
              "or four numbers r, "
              "g, b, a in [0, 1])");
    EXPECT_EQ(fails(with_keys(R"("image": {"background": "#12345g"})")),
              "s.json: $.image.background: '#12345g' is not a colour (expected #rrggbb, #rrggbbaa, "
              "or four numbers "
              "r, g, b, a in [0, 1])");
    EXPECT_EQ(fails(with_keys(R"("image": {"background": "red"})")),
              "s.json: $.image.background: 'red' is not a colour (expected #rrggbb, #rrggbbaa, or "
              "four numbers r, g, "
              "b, a in [0, 1])");
    EXPECT_EQ(fails(with_keys(R"("image": {"background": [0, 0, 0]})")),
              "s.json: $.image.background: expected #rrggbb, #rrggbbaa, or four numbers r, g, b, a "
              "in [0, 1], got 3 "
              "numbers");
}

TEST(ScenarioErrors, UnknownNamesListTheValidOnes) {
    EXPECT_EQ(fails(with_keys(R"("layout": "column")")),
              "s.json: $.layout: unknown layout 'column' (valid: single, row, grid, auto)");
    EXPECT_EQ(fails(with_keys(R"("model": {"placement": "centre"})")),
              "s.json: $.model.placement: unknown placement 'centre' (valid: fit, as-authored)");
    EXPECT_EQ(
        fails(with_keys(R"("observer": {"fov_axis": "diagonal"})")),
        "s.json: $.observer.fov_axis: unknown fov_axis 'diagonal' (valid: vertical, horizontal)");
    EXPECT_EQ(fails(with_keys(R"("order": "xxy")")),
              "s.json: $.order: unknown order 'xxy' (valid: xyz, xzy, yxz, yzx, zxy, zyx, xyx, "
              "xzx, yxy, yzy, zxz, "
              "zyz)");
    EXPECT_EQ(fails(with_keys(R"("methods": ["slerp", "squad"])")),
              "s.json: $.methods[1]: unknown method 'squad' (valid: matrix, fixed, axis-angle, "
              "slerp, expmap, "
              "matrix-ortho, euler, nlerp)");
    EXPECT_EQ(fails(with_keys(R"("methods": ["slerp", "fixed", "slerp"])")),
              "s.json: $.methods[2]: 'slerp' is listed twice");
    EXPECT_EQ(fails(with_keys(R"("methods": [])")),
              "s.json: $.methods: needs at least one method (or a curve in curves)");
    EXPECT_EQ(fails(with_keys(R"("methods": ["all"])")),
              "s.json: $.methods[0]: \"all\" stands alone, not in a list with other ids");
    EXPECT_EQ(
        fails(with_keys(R"("model": {"path": "builtin:teapot"})")),
        "s.json: $.model.path: unknown built-in model 'builtin:teapot' (valid: builtin:aircraft)");
    EXPECT_EQ(fails(with_keys(R"("observer_arc": {"plane": "xz"}, "frames": 3)")),
              "s.json: $.observer_arc.plane: unknown plane 'xz' (valid: xy, yz)");
}

TEST(ScenarioErrors, ValuesInMessagesAreEscapedAndCutShort) {
    EXPECT_EQ(fails(with_keys(R"("layout": "a\u0001b")")),
              "s.json: $.layout: unknown layout 'a\\x01b' (valid: single, row, grid, auto)");
    EXPECT_EQ(fails(with_keys("\"layout\": \"" + std::string(100, 'w') + "\"")),
              "s.json: $.layout: unknown layout '" + std::string(64, 'w') +
                  "...' (valid: single, row, grid, auto)");
}

TEST(ScenarioErrors, RulesBetweenFields) {
    EXPECT_EQ(fails(with_keys(R"("observer_arc": {"radius": 5})")),
              "s.json: $.observer_arc: needs frames, not t (the observer moves across the frames)");
    EXPECT_EQ(fails(with_keys(R"("layout": "single")")),
              "s.json: $.layout: single shows one method, but methods lists 5");
    EXPECT_EQ(fails(with_keys(R"("observer_arc": {"radius": 0}, "frames": 3)")),
              "s.json: $.observer_arc.radius: 0 is out of range (must be in (0, 1e+12])");
    // With an arc the eye is not used, so it may sit at the COI.
    EXPECT_TRUE(parse_scenario(
                    with_keys(R"("observer": {"eye": [0, 0, 0]}, "observer_arc": {}, "frames": 3)"),
                    "s", "")
                    .ok());
}

TEST(ScenarioErrors, TheJsonItself) {
    EXPECT_EQ(
        fails(""),
        "s.json: invalid JSON: line 1, column 1: syntax error while parsing value - unexpected end "
        "of input; expected '[', '{', or a literal");
    EXPECT_EQ(fails("{\"keys\": {\n  \"from\": x}}"),
              "s.json: invalid JSON: line 2, column 11: syntax error while parsing value - invalid "
              "literal");
    EXPECT_EQ(fails(with_keys() + " {}"),
              "s.json: invalid JSON: line 1, column 68: syntax error while parsing value - "
              "unexpected '{'; expected "
              "end of input");
    EXPECT_EQ(fails("{\"keys\": {\"from\": \"abc\" \"to\": 1}}"),
              "s.json: invalid JSON: line 1, column 28: syntax error while parsing object - "
              "unexpected string "
              "literal; expected '}'");
    EXPECT_EQ(fails(with_keys(R"("observer": {"eye": [0, 1, 2], "eye": [0, 1, 3]})")),
              "s.json: $.observer.eye: given twice");
    EXPECT_EQ(fails(with_keys(R"("image": {"width": 1e999})")).substr(0, 22),
              "s.json: invalid JSON: ");
    std::string deep = "{\"name\": ";
    for (int i = 0; i < 100; ++i)
        deep += "[";
    EXPECT_EQ(
        fails(deep),
        "s.json: $.name[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]"
        "[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]"
        "[0][0][0][0][0][0][0][0][0]: nested deeper than 64 levels");
}

// ---- files -------------------------------------------------------------------------------

class ScenarioFiles : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("attitude_scenario_test_" + std::to_string(::getpid()));
        fs::create_directories(dir_ / "scenes");
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    fs::path dir_;
};

TEST_F(ScenarioFiles, ARelativeModelPathIsFoundBesideTheFile) {
    const std::string path =
        write("scenes/a.json", with_keys(R"("model": {"path": "../plane.glb"})"));
    auto s = load_scenario_file(path);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->model.path, (dir_ / "plane.glb").string());
}

TEST_F(ScenarioFiles, MessagesStartWithThePath) {
    const std::string path = write("bad.json", with_keys(R"("layout": "column")"));
    EXPECT_EQ(load_scenario_file(path).error().message,
              path + ": $.layout: unknown layout 'column' (valid: single, row, grid, auto)");
}

TEST_F(ScenarioFiles, MissingFilesFoldersAndHugeFilesAreRefused) {
    const std::string missing = (dir_ / "none.json").string();
    EXPECT_EQ(load_scenario_file(missing).error().message,
              missing + ": cannot open (No such file or directory)");
    EXPECT_EQ(load_scenario_file((dir_ / "scenes").string()).error().message,
              (dir_ / "scenes").string() + ": is not a regular file");
    const std::string big =
        write("big.json", with_keys("\"name\": \"" + std::string(1 << 20, 'x') + "\""));
    EXPECT_EQ(load_scenario_file(big).error().message,
              big + ": is " + std::to_string(fs::file_size(big)) +
                  " bytes, over the limit of 1 MiB for a scenario file");
}

// ---- overrides -------------------------------------------------------------------------------

TEST(ScenarioOverrides, EachKindOfValue) {
    Scenario s;
    s = overridden(s, "observer.eye", "0,1,-5");
    EXPECT_EQ(s.observer.eye, (Vec3{0, 1, -5}));
    s = overridden(s, "keys.from", "fixed:xyz:0,90,0");
    EXPECT_EQ(to_spec(*s.keys.from), "fixed:xyz:0,90,0");
    s = overridden(s, "t", "0,0.5,1");
    EXPECT_EQ(s.t, (std::vector<double>{0, 0.5, 1}));
    s = overridden(s, "image.width", "640");
    EXPECT_EQ(s.image.width, 640);
    s = overridden(s, "methods", "slerp, fixed");
    EXPECT_EQ(s.methods, (std::vector<Method>{Method::Slerp, Method::FixedLerp}));
    s = overridden(s, "methods", "all");
    EXPECT_EQ(s.methods.size(), 8u);
    s = overridden(s, "layout", "grid");
    EXPECT_EQ(s.layout, Layout::Grid);
    s = overridden(s, "background", "#202020");
    EXPECT_EQ(s.image.background, (Rgba{32 / 255.0, 32 / 255.0, 32 / 255.0, 1}));
    s = overridden(s, "image.background", "0.5,0.25,0,1");
    EXPECT_EQ(s.image.background, (Rgba{0.5, 0.25, 0, 1}));
    s = overridden(s, "size", "800x600");
    EXPECT_EQ(s.image.width, 800);
    EXPECT_EQ(s.image.height, 600);
    s = overridden(s, "long_way", "true");
    EXPECT_TRUE(s.long_way);
    s = overridden(s, "overlays.ground_grid", "true");
    EXPECT_TRUE(s.overlays.ground_grid);
    s = overridden(s, "model.scene", "3");
    EXPECT_EQ(s.model.scene, 3);
    s = overridden(s, "model.scene", "null");
    EXPECT_FALSE(s.model.scene);
    s = overridden(s, "model.path", "planes/x.glb");  // relative to where the command runs
    EXPECT_EQ(s.model.path, "planes/x.glb");
    s = overridden(s, "order", "zyx");
    EXPECT_EQ(s.order.name(), "zyx");
    s = overridden(s, "golden.min_ssim", "0.9");
    EXPECT_EQ(s.golden.min_ssim, 0.9);
    s = overridden(s, "name", "mine");
    EXPECT_EQ(s.name, "mine");
}

TEST(ScenarioOverrides, AlternativesReplaceEachOther) {
    Scenario s = overridden(Scenario{}, "frames", "5");
    EXPECT_EQ(s.frames, 5);
    EXPECT_TRUE(s.t.empty());
    EXPECT_EQ(t_values(s), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
    s = overridden(s, "t", "0.3");
    EXPECT_FALSE(s.frames);
    EXPECT_EQ(t_values(s), std::vector<double>{0.3});

    s = overridden(s, "observer.tilt_deg", "20");
    EXPECT_EQ(s.observer.tilt_deg, 20);
    s = overridden(s, "observer.up", "1,0,0");
    EXPECT_FALSE(s.observer.tilt_deg);
    EXPECT_EQ(s.observer.up, (Vec3{1, 0, 0}));

    s = overridden(s, "frames", "4");
    s = overridden(s, "observer_arc.radius", "3");
    ASSERT_TRUE(s.observer_arc);
    EXPECT_EQ(s.observer_arc->radius, 3);
    EXPECT_EQ(s.observer_arc->plane, ArcPlane::YZ);  // the rest are the defaults
    s = overridden(s, "observer_arc", "none");
    EXPECT_FALSE(s.observer_arc);
}

TEST(ScenarioOverrides, TheKeyValueForm) {
    Scenario s;
    ASSERT_TRUE(apply_override(s, "observer.fov_deg=30").ok());
    EXPECT_EQ(s.observer.fov_deg, 30);
    ASSERT_TRUE(apply_override(s, "keys.to=look:1,0,0:0,1,0").ok());  // only the first '=' splits
    EXPECT_EQ(s.keys.to->representation(), Representation::Look);
    EXPECT_EQ(apply_override(s, "observer.fov_deg").error().message,
              "--set 'observer.fov_deg': expected KEY=VALUE, e.g. --set observer.fov_deg=30");
}

TEST(ScenarioOverrides, LabelSizeAndColourTakeAutoAndRefuseNonsense) {
    Scenario s = parses(with_keys());
    EXPECT_FALSE(s.overlays.label_size);
    EXPECT_FALSE(s.overlays.label_color);
    ASSERT_TRUE(apply_override(s, "overlays.label_size=30.5"));
    EXPECT_EQ(s.overlays.label_size, 30.5);
    ASSERT_TRUE(apply_override(s, "overlays.label_size=auto"));
    EXPECT_FALSE(s.overlays.label_size);
    ASSERT_TRUE(apply_override(s, "overlays.label_color=#00ff00"));
    EXPECT_EQ(s.overlays.label_color, (Rgba{0, 1, 0, 1}));
    ASSERT_TRUE(apply_override(s, "overlays.label_color=auto"));
    EXPECT_FALSE(s.overlays.label_color);
    EXPECT_EQ(override_fails("overlays.label_size", "3"),
              "--set overlays.label_size: 3 is out of range (must be in [4, 400])");
    EXPECT_EQ(override_fails("overlays.label_size", "big"),
              "--set overlays.label_size: 'big' is not a size: expected pixels (\"12\" or "
              "\"12px\") or points (\"9pt\")");
    EXPECT_NE(override_fails("overlays.label_color", "red").find("or \"auto\""), std::string::npos);
    EXPECT_EQ(override_fails("overlays.line_width", "0.1"),
              "--set overlays.line_width: 0.1 is out of range (must be in [0.5, 64])");
    ASSERT_TRUE(apply_override(s, "overlays.line_width=2.5"));
    EXPECT_EQ(s.overlays.line_width, 2.5);
    ASSERT_TRUE(apply_override(s, "overlays.line_width=auto"));
    EXPECT_FALSE(s.overlays.line_width);
    // In a file: null is auto, and what is written reads back.
    Scenario t = parses(with_keys(R"("overlays": {"label_size": null, "label_color": "auto"})"));
    EXPECT_FALSE(t.overlays.label_size);
    t.overlays.label_size = 17;
    t.overlays.label_color = Rgba{0.2, 0.4, 0.6, 1};
    EXPECT_EQ(parses(to_json(t)).overlays, t.overlays);
    EXPECT_EQ(fails(with_keys(R"("overlays": {"label_size": "16"})")),
              "s.json: $.overlays.label_size: expected pixels (a number), a size in points "
              "(\"9pt\") or null, got '16'");
}

TEST(ScenarioOverrides, SizesInPointsAreDrawnAtTheImagesDpi) {
    // In a file: "9pt" with image.dpi; written back as typed.
    Scenario s = parses(with_keys(
        R"("image": {"dpi": 300}, "overlays": {"label_size": "9pt", "line_width": "0.75 pt"})"));
    EXPECT_EQ(s.image.dpi, 300.0);
    EXPECT_EQ(s.overlays.label_size, 9.0);
    EXPECT_EQ(s.overlays.label_size_unit, SizeUnit::Points);
    EXPECT_EQ(s.overlays.line_width_unit, SizeUnit::Points);
    EXPECT_TRUE(check_complete(s));
    const Scenario::Overlays px = overlays_in_pixels(s);
    EXPECT_DOUBLE_EQ(*px.label_size, 37.5);   // 9 / 72 inch at 300 dpi
    EXPECT_DOUBLE_EQ(*px.line_width, 3.125);  // 0.75 / 72 inch at 300 dpi
    EXPECT_EQ(px.label_size_unit, SizeUnit::Pixels);
    const std::string json = to_json(s);
    EXPECT_NE(json.find(R"("label_size": "9pt")"), std::string::npos) << json;
    EXPECT_NE(json.find(R"("dpi": 300)"), std::string::npos) << json;
    EXPECT_EQ(parses(json), s);
    // "12px" and "12" are pixels; on the command line too.
    ASSERT_TRUE(apply_override(s, "overlays.label_size=12px"));
    EXPECT_EQ(s.overlays.label_size_unit, SizeUnit::Pixels);
    EXPECT_EQ(s.overlays.label_size, 12.0);
    ASSERT_TRUE(apply_override(s, "overlays.label_size=10pt"));
    EXPECT_EQ(s.overlays.label_size_unit, SizeUnit::Points);
    ASSERT_TRUE(apply_override(s, "overlays.label_size=auto"));
    EXPECT_FALSE(s.overlays.label_size);
    EXPECT_EQ(s.overlays.label_size_unit, SizeUnit::Pixels);
    // Points need a dpi, and must come to a size the pixels allow.
    EXPECT_EQ(fails(with_keys(R"("overlays": {"label_size": "9pt"})")),
              "s.json: $.overlays.label_size: 9pt is in points, which needs image.dpi (the print "
              "resolution, e.g. 300; attitude shot --dpi sets it)");
    EXPECT_EQ(fails(with_keys(R"("image": {"dpi": 72}, "overlays": {"line_width": "0.25pt"})")),
              "s.json: $.overlays.line_width: 0.25pt at 72 dpi is 0.25 pixels, out of range (must "
              "be in [0.5, 64])");
    // On the command line the check waits for every override (the dpi may come after).
    Scenario later = s;
    ASSERT_TRUE(apply_override(later, "image.dpi=null"));
    ASSERT_TRUE(apply_override(later, "overlays.label_size=9pt"));
    EXPECT_EQ(check_complete(later).error().message,
              "overlays.label_size: 9pt is in points, which needs image.dpi (the print resolution, "
              "e.g. 300; attitude shot --dpi sets it)");
    ASSERT_TRUE(apply_override(later, "image.dpi=150"));
    EXPECT_TRUE(check_complete(later));
    EXPECT_EQ(override_fails("overlays.label_size", "0pt"),
              "--set overlays.label_size: 0 is out of range (must be in (0, 1000]) (points)");
    EXPECT_EQ(override_fails("overlays.label_size", "9em"),
              "--set overlays.label_size: '9em' is not a size: expected pixels (\"12\" or "
              "\"12px\") or points (\"9pt\")");
    EXPECT_EQ(override_fails("image.dpi", "0"),
              "--set image.dpi: 0 is out of range (must be in (0, 100000])");
}

TEST(ScenarioOverrides, BadValuesUseTheFilesRulesAndNameTheKey) {
    EXPECT_EQ(override_fails("observer.fov_deg", "200"),
              "--set observer.fov_deg: 200 is out of range (must be in (0, 180))");
    EXPECT_EQ(override_fails("observer.fov_deg", "wide"),
              "--set observer.fov_deg: 'wide' is not a number");
    EXPECT_EQ(override_fails("observer.eye", "0,1"),
              "--set observer.eye: expected 3 comma-separated numbers, got 2");
    EXPECT_EQ(override_fails("observer.eye", "0,0,0"),
              "--set observer.eye: eye and coi are the same point, so there is no view direction");
    EXPECT_EQ(override_fails("observer.near", "500"),
              "--set observer.near: far (100) must be greater than near (500)");
    EXPECT_EQ(override_fails("keys.from", "fixed:xxy:1,2,3"),
              "--set keys.from: fixed: unknown order 'xxy' (valid: xyz xzy yxz yzx zxy zyx xyx xzx "
              "yxy yzy zxz zyz)");
    EXPECT_EQ(override_fails("t", "0,1.5"), "--set t: 1.5 is out of range (must be in [0, 1])");
    EXPECT_EQ(override_fails("frames", "1"),
              "--set frames: 1 is out of range (must be in [2, 10000])");
    EXPECT_EQ(override_fails("frames", "2.5"), "--set frames: expected an integer, got 2.5");
    EXPECT_EQ(override_fails("image.width", "10"),
              "--set image.width: 10 is out of range (must be in [16, 8192])");
    EXPECT_EQ(override_fails("methods", "slerp,squad"),
              "--set methods: unknown method 'squad' (valid: matrix, fixed, axis-angle, slerp, "
              "expmap, matrix-ortho, "
              "euler, nlerp)");
    EXPECT_EQ(override_fails("layout", "column"),
              "--set layout: unknown layout 'column' (valid: single, row, grid, auto)");
    EXPECT_EQ(override_fails("layout", "single"),
              "--set layout: single shows one method, but methods lists 5");
    EXPECT_EQ(override_fails("background", "#2020"),
              "--set image.background: '#2020' is not a colour (expected #rrggbb, #rrggbbaa, or "
              "four numbers r, g, b, "
              "a in [0, 1])");
    EXPECT_EQ(override_fails("image.background", "1,1,1"),
              "--set image.background: expected #rrggbb, #rrggbbaa, or four numbers r, g, b, a in "
              "[0, 1], got 3 "
              "numbers");
    EXPECT_EQ(override_fails("long_way", "yes"),
              "--set long_way: expected true or false, got 'yes'");
    EXPECT_EQ(
        override_fails("observer_arc.radius", "2"),
        "--set observer_arc.radius: needs frames, not t (the observer moves across the frames)");
    EXPECT_EQ(override_fails("observer_arc", "on"),
              "--set observer_arc: expected none (to remove the arc); set the arc with "
              "observer_arc.from_deg, "
              "observer_arc.to_deg, observer_arc.radius, observer_arc.plane");
    Scenario arc = *load_preset("up-vector-flip", kPresets);
    arc = overridden(arc, "observer.eye", "0,0,0");  // ignored while the arc is set
    EXPECT_EQ(override_fails("observer_arc", "none", arc),
              "--set observer_arc: eye and coi are the same point, so there is no view direction");
    EXPECT_EQ(override_fails("size", "800"), "--set size: expected WxH, got '800'");
    EXPECT_EQ(override_fails("size", "800x9000"),
              "--set size: height: 9000 is out of range (must be in [16, 8192])");
}

// Found by fuzz_scenario (tests/fuzz/found/scenario/): a description with a
// byte that is not UTF-8 was taken, and the scenario then did not read back
// from its own JSON (the byte was written as U+FFFD). A scenario file is
// UTF-8 JSON, so an override must be UTF-8 too; well-formed text of any
// script is taken as it is.
TEST(ScenarioOverrides, TextMustBeUtf8) {
    EXPECT_EQ(override_fails("description",
                             "sel\xf6"
                             "aient"),
              "--set description: not UTF-8 text (byte 4 of the value cannot start or continue a "
              "character there)");
    EXPECT_EQ(override_fails("name", "\xc0\xaf"),  // an overlong '/'
              "--set name: not UTF-8 text (byte 1 of the value cannot start or continue a "
              "character there)");
    EXPECT_EQ(override_fails("model.path", "a\xed\xa0\x80.glb"),  // a UTF-16 surrogate
              "--set model.path: not UTF-8 text (byte 2 of the value cannot start or continue a "
              "character there)");
    EXPECT_EQ(override_fails("layout", "row\xe2\x82"),  // cut short
              "--set layout: not UTF-8 text (byte 4 of the value cannot start or continue a "
              "character there)");
    const Scenario s = overridden(bundled_comparison(), "description",
                                  "Gimbal lock \xe2\x80\x94 Kardanische Sperre, "
                                  "\xe4\xb8\x87\xe5\x90\x91\xe9\x94\x81 \xf0\x9f\x9b\xa9");
    auto back = parse_scenario(to_json(s), "written.json", "");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->description, s.description);
    EXPECT_TRUE(*back == s);
}

TEST(ScenarioOverrides, UnknownKeysListTheValidOnes) {
    EXPECT_EQ(
        override_fails("observer.fov", "30"),
        "--set observer.fov: unknown key (valid: observer.eye, observer.coi, observer.up, "
        "observer.tilt_deg, "
        "observer.fov_deg, observer.fov_axis, observer.framing, observer.near, observer.far)");
    EXPECT_EQ(
        override_fails("colour", "red"),
        "--set colour: unknown key (valid: name, description, model.*, keys.*, methods, curves, "
        "order, long_way, t, "
        "frames, layout, observer.*, observer_arc.*, image.*, overlays.*, lighting.*, "
        "golden.*, roundoff.*, background, "
        "size)");
    EXPECT_EQ(
        override_fails("image", "640"),
        "--set image: is a group of settings; set one of image.width, image.height, image.samples, "
        "image.background, image.transparent, image.dpi");
}

TEST(ScenarioOverrides, OverridesApplyInOrder) {
    Scenario s;
    s = overridden(s, "observer.far", "500");
    s = overridden(s, "observer.near", "200");
    EXPECT_EQ(s.observer.near, 200);
    s = overridden(s, "methods", "slerp");
    s = overridden(s, "layout", "single");
    EXPECT_EQ(s.layout, Layout::Single);
}

TEST(ScenarioOverrides, EveryListedKeyIsAccepted) {
    for (const std::string& key : override_keys()) {
        Scenario s;
        auto r = apply_override(s, key, "?");  // a bad value for most, never an unknown key
        if (!r.ok()) {
            EXPECT_EQ(r.error().message.find("unknown key"), std::string::npos)
                << r.error().message;
            EXPECT_EQ(r.error().message.find("group"), std::string::npos) << r.error().message;
        }
    }
}

// ---- the round-off experiment (section 2.1.8)
// ----------------------------------------------------

TEST(ScenarioRoundoff, AnEmptySectionGetsEveryDefaultAndNeedsNoKeys) {
    const Scenario plain = parses(with_keys());
    EXPECT_FALSE(plain.roundoff);
    const Scenario s = parses(R"({"roundoff": {}})");
    ASSERT_TRUE(s.roundoff);
    EXPECT_EQ(s.roundoff->frames, 100000);
    EXPECT_EQ(s.roundoff->frames_per_orbit, 360);
    EXPECT_EQ(s.roundoff->precision, RoundoffPrecision::Float);
    EXPECT_FALSE(s.roundoff->orthonormalize);
    EXPECT_EQ(
        s.roundoff->approaches,
        (std::vector<OrbitApproach>{OrbitApproach::TransformPoints, OrbitApproach::UpdateMatrix,
                                    OrbitApproach::RebuildFromAngle}));
    EXPECT_EQ(s.roundoff->magnify, 100);
    // The identity stands in for the keys, so every renderer's frame is defined.
    ASSERT_TRUE(s.keys.from && s.keys.to);
    EXPECT_EQ(to_spec(*s.keys.from), "quat:1,0,0,0");
    EXPECT_TRUE(check_complete(s).ok());
    // Keys given are kept; half a pair is still an error.
    EXPECT_EQ(to_spec(*parses(with_keys(R"("roundoff": {})")).keys.from), "fixed:xyz:0,90,0");
    EXPECT_EQ(fails(R"({"roundoff": {}, "keys": {"from": "quat:1,0,0,0"}})"),
              "s.json: $.keys.to: required (an orientation spec)");
    EXPECT_FALSE(
        parses(R"({"roundoff": null, "keys": {"from": "quat:1,0,0,0", "to": "quat:1,0,0,0"}})")
            .roundoff);
}

TEST(ScenarioRoundoff, EveryFieldIsRead) {
    const Scenario s =
        parses(R"({"roundoff": {"frames": 2e6, "frames_per_orbit": 1000, "precision": "double",
        "orthonormalize": true, "approaches": ["rebuild-from-angle", "update-matrix"], "magnify": 1}})");
    ASSERT_TRUE(s.roundoff);
    EXPECT_EQ(s.roundoff->frames, 2000000);
    EXPECT_EQ(s.roundoff->frames_per_orbit, 1000);
    EXPECT_EQ(s.roundoff->precision, RoundoffPrecision::Double);
    EXPECT_TRUE(s.roundoff->orthonormalize);
    EXPECT_EQ(s.roundoff->approaches, (std::vector<OrbitApproach>{OrbitApproach::RebuildFromAngle,
                                                                  OrbitApproach::UpdateMatrix}));
    EXPECT_EQ(s.roundoff->magnify, 1);
    EXPECT_EQ(approach_id(OrbitApproach::TransformPoints), "transform-points");
    EXPECT_EQ(precision_id(RoundoffPrecision::Double), "double");
}

TEST(ScenarioRoundoff, BadValuesNameTheirPath) {
    EXPECT_EQ(
        fails(R"({"roundoff": {"frame": 10}})"),
        "s.json: $.roundoff.frame: unknown field (valid: frames, frames_per_orbit, precision, "
        "orthonormalize, approaches, magnify)");
    EXPECT_EQ(fails(R"({"roundoff": {"frames": 0}})"),
              "s.json: $.roundoff.frames: 0 is out of range (must be in [1, 1e+07])");
    EXPECT_EQ(fails(R"({"roundoff": {"frames": 20000000}})"),
              "s.json: $.roundoff.frames: 2e+07 is out of range (must be in [1, 1e+07])");
    EXPECT_EQ(fails(R"({"roundoff": {"frames": 10.5}})"),
              "s.json: $.roundoff.frames: expected an integer, got 10.5");
    EXPECT_EQ(fails(R"({"roundoff": {"frames_per_orbit": 2}})"),
              "s.json: $.roundoff.frames_per_orbit: 2 is out of range (must be in [3, 1e+06])");
    EXPECT_EQ(fails(R"({"roundoff": {"precision": "half"}})"),
              "s.json: $.roundoff.precision: unknown precision 'half' (valid: float, double)");
    EXPECT_EQ(fails(R"({"roundoff": {"approaches": []}})"),
              "s.json: $.roundoff.approaches: needs at least one approach");
    EXPECT_EQ(fails(R"({"roundoff": {"approaches": "update-matrix"}})"),
              "s.json: $.roundoff.approaches: expected an array of names, got a string");
    EXPECT_EQ(fails(R"({"roundoff": {"approaches": ["update-matrix", 3]}})"),
              "s.json: $.roundoff.approaches[1]: expected a name, got a number");
    EXPECT_EQ(fails(R"({"roundoff": {"approaches": ["update-matrix", "spin"]}})"),
              "s.json: $.roundoff.approaches[1]: unknown approach 'spin' (valid: transform-points, "
              "update-matrix, rebuild-from-angle)");
    EXPECT_EQ(fails(R"({"roundoff": {"approaches": ["update-matrix", "update-matrix"]}})"),
              "s.json: $.roundoff.approaches[1]: 'update-matrix' is listed twice");
    EXPECT_EQ(fails(R"({"roundoff": {"magnify": 0.5}})"),
              "s.json: $.roundoff.magnify: 0.5 is out of range (must be in [1, 1e+12])");
    EXPECT_EQ(fails(R"({"roundoff": {"orthonormalize": 1}})"),
              "s.json: $.roundoff.orthonormalize: expected true or false, got a number");
    EXPECT_EQ(fails(R"({"roundoff": [1]})"),
              "s.json: $.roundoff: expected an object, got an array");
}

TEST(ScenarioRoundoff, OverridesCreateChangeAndRemoveTheSection) {
    Scenario s = overridden(Scenario{}, "roundoff.frames", "5000");
    ASSERT_TRUE(s.roundoff);
    EXPECT_EQ(s.roundoff->frames, 5000);
    EXPECT_EQ(s.roundoff->precision, RoundoffPrecision::Float);  // the others at their defaults
    EXPECT_TRUE(check_complete(s).ok()) << "a round-off scenario needs no keys";
    s = overridden(s, "roundoff.approaches", "update-matrix, rebuild-from-angle");
    EXPECT_EQ(
        s.roundoff->approaches,
        (std::vector<OrbitApproach>{OrbitApproach::UpdateMatrix, OrbitApproach::RebuildFromAngle}));
    s = overridden(s, "roundoff.precision", "double");
    s = overridden(s, "roundoff.orthonormalize", "true");
    s = overridden(s, "roundoff.magnify", "1e6");
    s = overridden(s, "roundoff.frames_per_orbit", "90");
    EXPECT_EQ(s.roundoff->precision, RoundoffPrecision::Double);
    EXPECT_TRUE(s.roundoff->orthonormalize);
    EXPECT_EQ(s.roundoff->magnify, 1e6);
    EXPECT_EQ(s.roundoff->frames_per_orbit, 90);
    EXPECT_EQ(override_fails("roundoff.approaches", "update-matrix,spin", s),
              "--set roundoff.approaches: unknown approach 'spin' (valid: transform-points, "
              "update-matrix, "
              "rebuild-from-angle)");
    EXPECT_EQ(override_fails("roundoff.frames", "1e8", s),
              "--set roundoff.frames: 1e+08 is out of range (must be in [1, 1e+07])");
    EXPECT_EQ(override_fails("roundoff", "off", s),
              "--set roundoff: expected none (to remove the round-off experiment); set it with "
              "roundoff.frames, "
              "roundoff.frames_per_orbit, roundoff.precision, roundoff.orthonormalize, "
              "roundoff.approaches, "
              "roundoff.magnify");
    EXPECT_EQ(
        override_fails("roundoff.speed", "2", s),
        "--set roundoff.speed: unknown key (valid: roundoff.frames, roundoff.frames_per_orbit, "
        "roundoff.precision, roundoff.orthonormalize, roundoff.approaches, roundoff.magnify)");
    s = overridden(s, "roundoff", "none");
    EXPECT_FALSE(s.roundoff);
    EXPECT_FALSE(check_complete(s).ok()) << "without the experiment the keys are needed again";
}

TEST(ScenarioRoundoff, EachImageIsASimulatedFrameCount) {
    Scenario s = parses(R"({"roundoff": {"frames": 1000}})");
    EXPECT_EQ(roundoff_frames(s), std::vector<long>{1000});
    s = overridden(s, "frames", "5");
    EXPECT_EQ(roundoff_frames(s), (std::vector<long>{0, 250, 500, 750, 1000}));
    s = overridden(s, "roundoff.frames", "7");
    EXPECT_EQ(roundoff_frames(s),
              (std::vector<long>{0, 2, 4, 5, 7}));  // rounded, half away from zero
    EXPECT_TRUE(roundoff_frames(parses(with_keys())).empty());
}

TEST(ScenarioRoundoff, ThePresetIsTheChaptersExperiment) {
    const Scenario r = *load_preset("round-off", kPresets);
    ASSERT_TRUE(r.roundoff);
    EXPECT_EQ(r.roundoff->frames, 100000);
    EXPECT_EQ(r.roundoff->frames_per_orbit, 360);
    EXPECT_EQ(r.roundoff->precision, RoundoffPrecision::Float);
    EXPECT_FALSE(r.roundoff->orthonormalize);
    EXPECT_EQ(r.roundoff->approaches, Scenario::Roundoff{}.approaches);
    EXPECT_FALSE(r.frames);
    const std::string text = to_json(r);
    EXPECT_NE(
        text.find(
            "\"approaches\": [\"transform-points\", \"update-matrix\", \"rebuild-from-angle\"]"),
        std::string::npos)
        << text;
    EXPECT_NE(to_json(Scenario{}).find("\"roundoff\": null"), std::string::npos);
}

// ---- helpers -----------------------------------------------------------------------------------

TEST(Scenario, TheArcPutsTheObserverOnACircleOverTheCoi) {
    Scenario s = parses(with_keys(R"("frames": 3, "observer": {"coi": [1, 2, 3]},
        "observer_arc": {"from_deg": 0, "to_deg": 180, "radius": 2, "plane": "yz"})"));
    const auto near = [](Vec3 a, Vec3 b) { return length(a - b) < 1e-12; };
    EXPECT_TRUE(near(observer_for_frame(s, 0).eye, Vec3{1, 2, 5}));
    EXPECT_TRUE(near(observer_for_frame(s, 1).eye, Vec3{1, 4, 3}));
    EXPECT_TRUE(near(observer_for_frame(s, 2).eye, Vec3{1, 2, 1}));
    s.observer_arc->plane = ArcPlane::XY;
    EXPECT_TRUE(near(observer_for_frame(s, 0).eye, Vec3{3, 2, 3}));
    EXPECT_TRUE(near(observer_for_frame(s, 2).eye, Vec3{-1, 2, 3}));
    EXPECT_EQ(observer_for_frame(s, 1).coi, (Vec3{1, 2, 3}));
}

TEST(Scenario, ObserverPerspectiveAndOptionsForTheRenderer) {
    const Scenario s = parses(kFullScenario);
    const Observer o = observer_for_frame(Scenario{}, 0);
    EXPECT_EQ(o.eye, Scenario{}.observer.eye);
    ASSERT_TRUE(std::holds_alternative<UpHint>(o.up));
    const Observer tilted = observer_for_frame(s, 0);
    ASSERT_TRUE(std::holds_alternative<HeadTilt>(tilted.up));
    EXPECT_DOUBLE_EQ(std::get<HeadTilt>(tilted.up).tilt.value, to_radians(-15));
    const Perspective p = perspective_for(s, 2.0);
    EXPECT_DOUBLE_EQ(p.angle_of_view.value, to_radians(45.5));
    EXPECT_EQ(p.axis, FovAxis::Vertical);
    EXPECT_EQ(p.aspect, 2.0);
    EXPECT_EQ(p.near, 0.5);
    EXPECT_EQ(p.far, 250);
    const InterpolationOptions options = interpolation_options(s);
    EXPECT_EQ(options.order.name(), "zxz");
    EXPECT_EQ(options.path, QuatPath::LongWay);
    EXPECT_EQ(t_values(s).size(), 7u);
    EXPECT_EQ(t_values(s).back(), 1.0);
}

}  // namespace
}  // namespace attitude
