// Scenario files with keyframe sequences (SPEC section 9, docs/scenarios.md):
// the array form of keys, curves, their exact error messages, --set keys= and
// the ends of a sequence, the round trip through to_json, and the helpers the
// renderers use (keyframes, sequence_time).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "core/scenario.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

constexpr const char* kThreeKeys = R"("keys": [
    {"time": 0, "spec": "fixed:xyz:0,0,0"},
    {"time": 1.5, "spec": "quat:0.5,0.5,0.5,0.5"},
    {"time": 4, "spec": "axis:0,1,0:90"}])";

std::string sequence(const std::string& more = "") {
    return std::string("{") + kThreeKeys + (more.empty() ? "" : ", " + more) + "}";
}

std::string with_keys_json(const std::string& keys_json, const std::string& more = "") {
    return "{\"keys\": " + keys_json + (more.empty() ? "" : ", " + more) + "}";
}

Scenario parses(const std::string& text) {
    auto r = parse_scenario(text, "s.json", "/base");
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? *r : Scenario{};
}

std::string fails(const std::string& text) {
    auto r = parse_scenario(text, "s.json", "/base");
    EXPECT_FALSE(r.ok()) << text;
    return r.ok() ? "" : r.error().message;
}

std::string override_fails(Scenario s, const std::string& key, const std::string& value) {
    const Scenario before = s;
    auto r = apply_override(s, key, value);
    EXPECT_FALSE(r.ok()) << key << "=" << value;
    EXPECT_TRUE(s == before) << "a failed override changed the scenario";
    return r.ok() ? "" : r.error().message;
}

TEST(ScenarioSequences, TheArrayFormGivesTheKeysWithTheirTimes) {
    const Scenario s =
        parses(sequence(R"("curves": ["squad", "rotation-spline"], "methods": ["slerp"])"));
    ASSERT_EQ(s.keys.sequence.size(), 3u);
    EXPECT_EQ(s.keys.sequence[0].time, 0.0);
    EXPECT_EQ(s.keys.sequence[1].time, 1.5);
    EXPECT_EQ(s.keys.sequence[2].time, 4.0);
    EXPECT_EQ(to_spec(s.keys.sequence[1].key),
              to_spec(*parse_orientation_spec("quat:0.5,0.5,0.5,0.5")));
    // from and to are the first and last keys.
    EXPECT_EQ(to_spec(*s.keys.from), to_spec(s.keys.sequence.front().key));
    EXPECT_EQ(to_spec(*s.keys.to), to_spec(s.keys.sequence.back().key));
    EXPECT_EQ(s.curves, (std::vector<Curve>{Curve::Squad, Curve::RotationSpline}));
    EXPECT_EQ(s.methods, (std::vector<Method>{Method::Slerp}));
    EXPECT_TRUE(check_complete(s).ok());
}

TEST(ScenarioSequences, TheTwoKeyFormHasNoSequence) {
    const Scenario s = parses(R"({"keys": {"from": "fixed:xyz:0,0,0", "to": "axis:0,1,0:90"}})");
    EXPECT_TRUE(s.keys.sequence.empty());
    EXPECT_TRUE(s.curves.empty());
    const auto k = keyframes(s);
    ASSERT_EQ(k.size(), 2u);
    EXPECT_EQ(k[0].time, 0.0);
    EXPECT_EQ(k[1].time, 1.0);
    // t is the time for two keys, bit for bit.
    for (double t : {0.0, 0.1, 0.37, 0.999, 1.0})
        EXPECT_EQ(sequence_time(s, t), t);
}

TEST(ScenarioSequences, TRunsOverTheWholeSequence) {
    const Scenario s = parses(sequence());
    EXPECT_EQ(sequence_time(s, 0.0), 0.0);
    EXPECT_EQ(sequence_time(s, 0.5), 2.0);
    EXPECT_EQ(sequence_time(s, 1.0), 4.0);
    // Keys that start later: t = 0 is the first key's time.
    const Scenario later = parses(with_keys_json(
        R"([{"time": 10, "spec": "quat:1,0,0,0"}, {"time": 12, "spec": "quat:0,1,0,0"}])"));
    EXPECT_EQ(sequence_time(later, 0.0), 10.0);
    EXPECT_EQ(sequence_time(later, 0.25), 10.5);
    EXPECT_EQ(sequence_time(later, 1.0), 12.0);
}

TEST(ScenarioSequences, BadSequencesNameTheKeyAndField) {
    EXPECT_EQ(fails(with_keys_json(R"([{"time": 0, "spec": "quat:1,0,0,0"}])")),
              "s.json: $.keys: a sequence needs at least two keys, got 1");
    EXPECT_EQ(fails(with_keys_json(R"([])")),
              "s.json: $.keys: a sequence needs at least two keys, got 0");
    EXPECT_EQ(fails(with_keys_json(
                  R"([{"time": 0, "spec": "quat:1,0,0,0"}, {"time": 0, "spec": "quat:0,1,0,0"}])")),
              "s.json: $.keys[1].time: 0 is not after key 0's 0 (times must increase strictly)");
    EXPECT_EQ(fails(with_keys_json(
                  R"([{"time": 2, "spec": "quat:1,0,0,0"}, {"time": 1, "spec": "quat:0,1,0,0"}])")),
              "s.json: $.keys[1].time: 1 is not after key 0's 2 (times must increase strictly)");
    EXPECT_EQ(
        fails(with_keys_json(R"([{"time": 0, "spec": "quat:1,0,0,0"}, {"spec": "quat:0,1,0,0"}])")),
        "s.json: $.keys[1].time: required (the key's time)");
    EXPECT_EQ(fails(with_keys_json(R"([{"time": 0, "spec": "quat:1,0,0,0"}, {"time": 1}])")),
              "s.json: $.keys[1].spec: required (an orientation spec)");
    EXPECT_EQ(
        fails(with_keys_json(
            R"([{"time": "0", "spec": "quat:1,0,0,0"}, {"time": 1, "spec": "quat:0,1,0,0"}])")),
        "s.json: $.keys[0].time: expected a finite number, got a string");
    EXPECT_EQ(fails(with_keys_json(
                  R"([{"time": 0, "spec": "quat:0,0,0,0"}, {"time": 1, "spec": "quat:0,1,0,0"}])")),
              "s.json: $.keys[0].spec: " + parse_orientation_spec("quat:0,0,0,0").error().message);
    EXPECT_EQ(
        fails(with_keys_json(
            R"([{"time": 0, "spec": "quat:1,0,0,0", "ease": 1}, {"time": 1, "spec": "quat:0,1,0,0"}])")),
        "s.json: $.keys[0].ease: unknown field (valid: time, spec)");
    EXPECT_EQ(fails(with_keys_json(R"([3, {"time": 1, "spec": "quat:0,1,0,0"}])")),
              "s.json: $.keys[0]: expected an object {\"time\": T, \"spec\": SPEC}, got a number");
    EXPECT_EQ(
        fails(with_keys_json(
            R"([{"time": 0, "spec": "quat:1,0,0,0"}, {"time": 1e10, "spec": "quat:0,1,0,0"}])")),
        "s.json: $.keys[1].time: 1e+10 is out of range (at most 1e+09 in magnitude)");
}

TEST(ScenarioSequences, BadCurvesAreNamed) {
    EXPECT_EQ(
        fails(sequence(R"("curves": ["spline"])")),
        "s.json: $.curves[0]: unknown curve 'spline' (valid: bezier-slerp, squad, rotation-spline, "
        "fixed-catmull-rom, gltf-step, gltf-linear, gltf-cubicspline)");
    EXPECT_EQ(
        fails(sequence(R"("curves": ["squad", "slerp"])")),
        "s.json: $.curves[1]: 'slerp' is a method: list it in methods (valid: bezier-slerp, squad, "
        "rotation-spline, fixed-catmull-rom, gltf-step, gltf-linear, gltf-cubicspline)");
    EXPECT_EQ(fails(sequence(R"("curves": ["gltf-cubicspline"])")),
              "s.json: $.curves: gltf-cubicspline needs the tangents a glTF file stores: give the "
              "keys as "
              "{\"animation\": \"N[:NODE]\"}, a rotation channel of the model's");
    EXPECT_EQ(fails(sequence(R"("curves": ["squad", "squad"])")),
              "s.json: $.curves[1]: 'squad' is listed twice");
    // Curves alone are something to show; nothing at all is not.
    EXPECT_TRUE(
        parse_scenario(sequence(R"("methods": [], "curves": ["squad"])"), "s.json", "").ok());
    EXPECT_EQ(fails(sequence(R"("methods": [], "curves": [])")),
              "s.json: $.methods: needs at least one method (or a curve in curves)");
    EXPECT_EQ(fails(sequence(R"("methods": ["slerp"], "curves": ["squad"], "layout": "single")")),
              "s.json: $.layout: single shows one method or curve, but methods and curves list 2");
    EXPECT_TRUE(
        parse_scenario(sequence(R"("methods": [], "curves": ["squad"], "layout": "single")"),
                       "s.json", "")
            .ok());
}

TEST(ScenarioSequences, RoundTripThroughJson) {
    const Scenario s =
        parses(sequence(R"("curves": ["bezier-slerp", "fixed-catmull-rom"], "long_way": true)"));
    const std::string text = to_json(s);
    EXPECT_NE(text.find("\"time\": 1.5"), std::string::npos) << text;
    auto back = parse_scenario(text, "written.json", "");
    ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
    EXPECT_TRUE(*back == s) << text;
    // A two-key file writes no curves field: it stays as it was.
    const Scenario two = parses(R"({"keys": {"from": "fixed:xyz:0,0,0", "to": "axis:0,1,0:90"}})");
    EXPECT_EQ(to_json(two).find("curves"), std::string::npos);
}

TEST(ScenarioSequences, EqualityComparesEveryKeyAndTime) {
    const Scenario s = parses(sequence());
    Scenario moved = s;
    moved.keys.sequence[1].time = 1.6;
    EXPECT_FALSE(moved == s);
    Scenario turned = s;
    turned.keys.sequence[1].key = *parse_orientation_spec("quat:0.5,0.5,0.5,-0.5");
    EXPECT_FALSE(turned == s);
}

TEST(ScenarioSequences, SetKeysReplacesTheKeys) {
    Scenario s = parses(R"({"keys": {"from": "fixed:xyz:0,0,0", "to": "axis:0,1,0:90"}})");
    ASSERT_TRUE(
        apply_override(s, "keys", "0:fixed:xyz:0,0,0; 2:fixed:xyz:0,90,0;3.5:axis:1,0,0:45").ok());
    ASSERT_EQ(s.keys.sequence.size(), 3u);
    EXPECT_EQ(s.keys.sequence[1].time, 2.0);
    EXPECT_EQ(to_spec(s.keys.sequence[1].key), "fixed:xyz:0,90,0");
    EXPECT_EQ(to_spec(*s.keys.to), to_spec(s.keys.sequence.back().key));
    ASSERT_TRUE(apply_override(s, "curves", "squad,rotation-spline").ok());
    EXPECT_EQ(s.curves.size(), 2u);

    EXPECT_EQ(override_fails(s, "keys", "0:fixed:xyz:0,0,0;0:quat:1,0,0,0"),
              "--set keys: key 1: its time is not after key 0's (times must increase strictly)");
    EXPECT_EQ(override_fails(s, "keys", "0:fixed:xyz:0,0,0"),
              "--set keys: a sequence needs at least two keys, not 1");
    EXPECT_EQ(override_fails(s, "keys", "0:fixed:xyz:0,0,0;fixed:xyz:1,2,3"),
              "--set keys: key 1: time 'fixed': " + parse_number("fixed").error().message);
    EXPECT_EQ(override_fails(s, "keys", "0:fixed:xyz:0,0,0;1"),
              "--set keys: key 1: expected TIME:SPEC, got '1' (keys are separated by ';')");
    EXPECT_EQ(override_fails(s, "keys", "0:fixed:xyz:0,0,0;1:nonsense:1"),
              "--set keys: key 1: " + parse_orientation_spec("nonsense:1").error().message);
    EXPECT_EQ(override_fails(s, "curves", "squad,matrix"),
              "--set curves: 'matrix' is a method: list it in methods (valid: bezier-slerp, squad, "
              "rotation-spline, "
              "fixed-catmull-rom, gltf-step, gltf-linear, gltf-cubicspline)");
}

TEST(ScenarioSequences, KeysFromAndToEditTheEndsOfASequence) {
    Scenario s = parses(sequence());
    ASSERT_TRUE(apply_override(s, "keys.to", "axis:0,0,1:30").ok());
    ASSERT_EQ(s.keys.sequence.size(), 3u);
    EXPECT_EQ(to_spec(s.keys.sequence.back().key), "axis:0,0,1:30");
    EXPECT_EQ(s.keys.sequence.back().time, 4.0);
    ASSERT_TRUE(apply_override(s, "keys.from", "axis:1,0,0:10").ok());
    EXPECT_EQ(to_spec(s.keys.sequence.front().key), "axis:1,0,0:10");
    EXPECT_EQ(to_spec(s.keys.sequence[1].key),
              to_spec(*parse_orientation_spec("quat:0.5,0.5,0.5,0.5")));
    // The file's two-key form after a sequence is a two-key scenario again.
    const Scenario two =
        parses(with_keys_json(R"({"from": "fixed:xyz:0,0,0", "to": "axis:0,1,0:90"})"));
    EXPECT_TRUE(two.keys.sequence.empty());
}

TEST(ScenarioSequences, EverySequencePresetParsesAndShowsItsCurves) {
    const std::string presets =
        (std::filesystem::path(__FILE__).parent_path() / "../../assets/scenarios")
            .lexically_normal()
            .string();
    for (const char* name : {"sequence-loop", "euler-wobble", "hemisphere-flip"}) {
        auto s = load_preset(name, presets);
        ASSERT_TRUE(s.ok()) << s.error().message;
        EXPECT_GE(s->keys.sequence.size(), 4u) << name;
        EXPECT_FALSE(s->curves.empty()) << name;
        EXPECT_TRUE(sequence_problem(s->keys.sequence).empty()) << name;
    }
}

TEST(ScenarioSequences, KeysFromAnAnimationAreNamedNotRead) {
    // The file names the channel; scene::read_animation_keys reads it from
    // the model (tests/scene/test_sequence_plan.cpp), and until then a
    // renderer's check says so.
    const Scenario s =
        parses(R"({"model": {"path": "plane.glb"}, "keys": {"animation": "2:Tail"}})");
    EXPECT_EQ(s.keys.animation, "2:Tail");
    EXPECT_TRUE(s.keys.sequence.empty());
    EXPECT_FALSE(s.keys.from);
    const auto complete = check_complete(s);
    ASSERT_FALSE(complete.ok());
    EXPECT_NE(complete.error().message.find("keys.animation '2:Tail': the keys are not read from"),
              std::string::npos);
    // Written out as the reference, and read back equal.
    const std::string text = to_json(s);
    EXPECT_NE(text.find("\"animation\": \"2:Tail\""), std::string::npos) << text;
    auto back = parse_scenario(text, "written.json", "");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(*back == s);
    // gltf-cubicspline is allowed here (the channel may have tangents).
    EXPECT_TRUE(parse_scenario(R"({"keys": {"animation": "0"}, "curves": ["gltf-cubicspline"]})",
                               "s.json", "")
                    .ok());
}

TEST(ScenarioSequences, BadAnimationReferencesAreRefused) {
    EXPECT_EQ(fails(R"({"keys": {"animation": "first"}})"),
              "s.json: $.keys.animation: 'first': expected N or N:NODE, N an animation index (0, "
              "1, ...)");
    EXPECT_EQ(
        fails(R"({"keys": {"animation": "-1"}})"),
        "s.json: $.keys.animation: '-1': expected N or N:NODE, N an animation index (0, 1, ...)");
    EXPECT_EQ(fails(R"({"keys": {"animation": "0:"}})"),
              "s.json: $.keys.animation: '0:': the node after ':' is empty (give its index or "
              "name, or leave out ':')");
    EXPECT_EQ(fails(R"({"keys": {"animation": 0}})"),
              "s.json: $.keys.animation: expected a string, got a number");
    EXPECT_EQ(fails(R"({"keys": {"animation": "0", "from": "quat:1,0,0,0"}})"),
              "s.json: $.keys: give animation or from, not both");
}

TEST(ScenarioSequences, EditingAKeyMakesTheKeysAuthored) {
    Scenario s;
    s.keys.animation = "0";
    s.keys.tangents.resize(3);
    s.curves = {Curve::Squad, Curve::GltfCubicSpline};
    set_sequence(s, {{0, Orientation{}}, {1, *parse_orientation_spec("axis:0,0,1:90")}});
    EXPECT_TRUE(s.keys.animation.empty());
    EXPECT_TRUE(s.keys.tangents.empty());
    EXPECT_EQ(s.curves, (std::vector<Curve>{Curve::Squad}));  // no tangents: no gltf-cubicspline
    // keys.from on a two-key scenario named by an animation reference: authored too.
    Scenario named;
    named.keys.animation = "1";
    ASSERT_TRUE(apply_override(named, "keys.from", "quat:1,0,0,0").ok());
    EXPECT_TRUE(named.keys.animation.empty());
}

TEST(ScenarioSequences, ARoundOffScenarioKeepsWhatKeysItHas) {
    // tests/fuzz/found/scenario/roundoff-with-one-key: an animation reference
    // empties the keys, one key is set again, and a round-off section is
    // added. The experiment draws no keys, but a file gives both or none, so
    // the scenario is not complete (and is never written to be read back).
    Scenario s = bundled_comparison();
    ASSERT_TRUE(apply_override(s, "keys.animation", "0:wing").ok());
    ASSERT_TRUE(apply_override(s, "keys.from", "fixed:zyx:30,40,50").ok());
    EXPECT_FALSE(check_complete(s).ok());  // an interpolation needs both keys
    ASSERT_TRUE(apply_override(s, "roundoff.magnify", "1").ok());
    const auto complete = check_complete(s);
    ASSERT_FALSE(complete.ok());
    EXPECT_EQ(complete.error().message,
              "keys.to is not set (give it in the scenario file or with --set keys.to=SPEC)");
    ASSERT_TRUE(apply_override(s, "keys.to", "quat:1,0,0,0").ok());
    ASSERT_TRUE(check_complete(s).ok());
    auto back = parse_scenario(to_json(s), "written.json", "");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(*back == s);
    // The kept input itself, replayed as the fuzz target reads it: every
    // accepted override leaves a complete scenario that reads back equal.
    const std::string found = (std::filesystem::path(__FILE__).parent_path() /
                               "../fuzz/found/scenario/roundoff-with-one-key")
                                  .lexically_normal()
                                  .string();
    std::ifstream in(found, std::ios::binary);
    ASSERT_TRUE(in) << found;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_EQ(text.rfind("--set\n", 0), 0u);
    Scenario replayed = bundled_comparison();
    std::size_t start = 6, accepted = 0;
    while (start < text.size()) {
        const std::size_t end_of_line = text.find('\n', start);
        const std::string line = text.substr(
            start, end_of_line == std::string::npos ? std::string::npos : end_of_line - start);
        start = end_of_line == std::string::npos ? text.size() : end_of_line + 1;
        if (!apply_override(replayed, line).ok()) continue;
        ++accepted;
        if (!check_complete(replayed).ok()) continue;
        auto again = parse_scenario(to_json(replayed), "written.json", "");
        ASSERT_TRUE(again.ok()) << line << ": " << again.error().message;
        EXPECT_TRUE(*again == replayed) << line;
    }
    EXPECT_GE(accepted, 8u);
}

}  // namespace
}  // namespace attitude
