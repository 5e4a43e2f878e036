// The frame plan of a keyframe sequence (SPEC section 9): cells for the
// methods and then the curves, each viewport at the orientation the Sequence
// gives at its time, the nose path over the whole sequence through the key
// markers, the ghosts of the segment shown, and the labels. The two-key
// frame drawn through a sequence of two keys is the two-key frame exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "core/orientation_spec.hpp"
#include "scene/shot.hpp"

namespace attitude::scene {
namespace {

ModelRef empty_model() {
    return share_model(model::Model{});
}

Plan plan_of(const Scenario& s, std::size_t image = 0) {
    auto shot = Shot::create(s, empty_model());
    EXPECT_TRUE(shot) << shot.error().message;
    return shot->plan(image);
}

Scenario loop() {
    Scenario s;
    set_sequence(s, {{0, *parse_orientation_spec("fixed:xyz:0,0,0")},
                     {1, *parse_orientation_spec("fixed:xyz:0,90,0")},
                     {2, *parse_orientation_spec("fixed:xyz:-90,0,0")},
                     {3, *parse_orientation_spec("fixed:xyz:0,0,0")}});
    s.methods = {Method::Slerp};
    s.curves = {Curve::Squad, Curve::RotationSpline};
    s.t = {0.5};
    s.image.width = 900;
    s.image.height = 300;
    return s;
}

std::vector<const MeshDraw*> meshes(const ViewportPlan& vp) {
    std::vector<const MeshDraw*> out;
    for (const Draw& d : vp.draws)
        if (const auto* m = std::get_if<MeshDraw>(&d)) out.push_back(m);
    return out;
}

std::vector<LineVertex> lines(const ViewportPlan& vp) {
    std::vector<LineVertex> out;
    for (const Draw& d : vp.draws)
        if (const auto* g = std::get_if<GeometryDraw>(&d))
            out.insert(out.end(), g->vertices.begin(), g->vertices.end());
    return out;
}

Mat3 object_rotation(const ViewportPlan& vp) {
    return vp.stages.object_to_world.upper3x3();
}

double largest_difference(const Mat3& a, const Mat3& b) {
    double d = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::fabs(a(r, c) - b(r, c)));
    return d;
}

TEST(SequencePlan, CellsAreTheMethodsThenTheCurves) {
    const Plan plan = plan_of(loop());
    ASSERT_EQ(plan.viewports.size(), 3u);
    EXPECT_EQ(plan.viewports[0].method, Method::Slerp);
    EXPECT_FALSE(plan.viewports[0].curve);
    EXPECT_EQ(plan.viewports[1].curve, Curve::Squad);
    EXPECT_FALSE(plan.viewports[1].method);
    EXPECT_EQ(plan.viewports[2].curve, Curve::RotationSpline);
    // A row splits the width in three.
    EXPECT_EQ(plan.viewports[1].rect, (Rect{300, 0, 300, 300}));
}

TEST(SequencePlan, EachViewportShowsTheSequenceAtItsTime) {
    const Scenario s = loop();
    const Sequence seq(s.keys.sequence, interpolation_options(s));
    const Plan plan = plan_of(s);
    // t = 0.5 over keys at 0..3 is time 1.5.
    const SequenceMethod shown[] = {{Curve::Piecewise, Method::Slerp},
                                    {Curve::Squad, Method::Slerp},
                                    {Curve::RotationSpline, Method::Slerp}};
    for (std::size_t i = 0; i < 3; ++i) {
        const Mat3 expected = seq.value(shown[i], 1.5).matrix;
        EXPECT_LE(largest_difference(object_rotation(plan.viewports[i]), expected), 1e-15) << i;
    }
    // The curves are not piecewise slerp at 1.5 (squad rounds the corner).
    EXPECT_GT(
        rotation_angle_between(seq.value(shown[0], 1.5).quat, seq.value(shown[1], 1.5).quat).value,
        0.05);
}

TEST(SequencePlan, GhostsAreTheKeysOfTheSegmentShown) {
    const Scenario s = loop();
    const ViewportPlan vp = plan_of(s).viewports[0];
    const auto m = meshes(vp);
    ASSERT_EQ(m.size(), 3u);  // the aircraft and two ghosts
    // Time 1.5 is in segment 1: keys 1 and 2.
    for (std::size_t k = 0; k < 2; ++k) {
        const Mat4 expected = Mat4::affine(s.keys.sequence[1 + k].key.matrix());
        const auto& got = m[1 + k]->uniforms.object_to_world;
        const auto want = expected.to_column_major_float();
        for (std::size_t e = 0; e < 16; ++e)
            EXPECT_FLOAT_EQ(got[e], want[e]) << k;
        EXPECT_FLOAT_EQ(m[1 + k]->opacity, 0.22f);
    }
}

TEST(SequencePlan, TheNosePathRunsThroughEveryKeysMarker) {
    const Scenario s = loop();
    const std::vector<LineVertex> v = lines(plan_of(s).viewports[1]);  // squad
    const auto at = [](const LineVertex& a) {
        return Vec3{double(a.position[0]), double(a.position[1]), double(a.position[2])};
    };
    for (const Keyframe& k : s.keys.sequence) {
        const Vec3 nose = 1.3 * *unit_vector(k.key.matrix() * Vec3{0, 0, 1});
        // The path (amber) passes through the key's nose, and a cyan cross
        // of three arms 0.14 long is centred on it.
        bool on_path = false;
        int arms = 0;
        for (std::size_t i = 0; i + 1 < v.size(); i += 2) {
            const bool amber = v[i].color[0] == 1.0f && v[i].color[1] == 0.8f;
            const bool cyan = v[i].color[0] == 0.35f && v[i].color[2] == 1.0f;
            // Float vertices: within float rounding of the double point.
            if (amber && length(at(v[i]) - nose) < 1e-6) on_path = true;
            if (cyan && length(0.5 * (at(v[i]) + at(v[i + 1])) - nose) < 1e-6) ++arms;
        }
        EXPECT_TRUE(on_path) << k.time;
        // The first and last keys are the same orientation: two crosses there.
        EXPECT_EQ(arms, k.time == 0 || k.time == 3 ? 6 : 3) << k.time;
    }
    // 64 steps a segment, three segments: 192 line pieces of path.
    std::size_t amber = 0;
    for (std::size_t i = 0; i < v.size(); i += 2)
        amber += v[i].color[0] == 1.0f && v[i].color[1] == 0.8f;
    EXPECT_EQ(amber, 192u);
}

TEST(SequencePlan, LabelsGiveTimeSegmentAndSpeed) {
    const Plan plan = plan_of(loop());
    ASSERT_EQ(plan.labels.size(), 3u);
    // Piecewise slerp on segment 1 turns 120 degrees in one second.
    EXPECT_EQ(plan.labels[0].text, "slerp  time 1.50\nK1-K2  120.0 deg/s");
    EXPECT_EQ(plan.labels[1].text.substr(0, 17), "squad  time 1.50\n");
    EXPECT_EQ(plan.labels[1].text.substr(17, 7), "K1-K2  ");
}

TEST(SequencePlan, AKeyWrittenInAnotherOrderIsNamedOnTheAngleCurves) {
    Scenario s = loop();
    auto keys = s.keys.sequence;
    keys[2].key = *parse_orientation_spec("fixed:zyx:0,0,-90");
    set_sequence(s, keys);
    s.methods = {Method::FixedLerp};
    s.curves = {Curve::FixedCatmullRom, Curve::Squad};
    const Plan plan = plan_of(s);
    EXPECT_NE(plan.labels[0].text.find("\nK2 fixed zyx -> xyz"), std::string::npos)
        << plan.labels[0].text;
    EXPECT_NE(plan.labels[1].text.find("\nK2 fixed zyx -> xyz"), std::string::npos)
        << plan.labels[1].text;
    EXPECT_EQ(plan.labels[2].text.find("->"), std::string::npos)
        << plan.labels[2].text;  // squad reads no angles
}

TEST(SequencePlan, AGridIsAFilmstripOverTheSequence) {
    Scenario s = loop();
    s.layout = Layout::Grid;
    s.t = {0, 0.5, 1};
    const Plan plan = plan_of(s);
    ASSERT_EQ(plan.viewports.size(), 9u);  // three rows (slerp, squad, spline) by three times
    const Sequence seq(s.keys.sequence, interpolation_options(s));
    const double times[] = {0, 1.5, 3};
    for (std::size_t c = 0; c < 3; ++c) {
        const ViewportPlan& vp = plan.viewports[3 + c];  // the squad row
        EXPECT_EQ(vp.curve, Curve::Squad);
        const Mat3 expected = seq.value({Curve::Squad, Method::Slerp}, times[c]).matrix;
        EXPECT_LE(largest_difference(object_rotation(vp), expected), 1e-15) << c;
    }
}

TEST(SequencePlan, TwoKeysThroughASequenceAreTheTwoKeyFrameExactly) {
    Scenario s;
    s.keys.from = *parse_orientation_spec("fixed:xyz:0,90,0");
    s.keys.to = *parse_orientation_spec("fixed:xyz:90,45,90");
    s.long_way = true;
    s.t = {0.3};
    const Plan plan = plan_of(s);
    for (const ViewportPlan& vp : plan.viewports) {
        const Interpolated r =
            interpolate(*vp.method, *s.keys.from, *s.keys.to, 0.3, interpolation_options(s));
        EXPECT_EQ(vp.stages.object_to_world, Mat4::affine(r.matrix)) << method_id(*vp.method);
    }
    // And a curve shown with two keys is a curve through two keys.
    s.curves = {Curve::BezierSlerp};
    const Plan with_curve = plan_of(s);
    ASSERT_EQ(with_curve.viewports.size(), 6u);
    EXPECT_EQ(with_curve.labels.back().text.substr(0, 24), "bezier-slerp  time 0.30\n");
}

const std::string kAnimated =
    (std::filesystem::path(__FILE__).parent_path() / "../model/fixtures/animated.gltf")
        .lexically_normal()
        .string();

Scenario from_animation(const std::string& channel) {
    Scenario s;
    s.model.path = kAnimated;
    s.keys.animation = channel;
    s.methods = {Method::Slerp};
    return s;
}

TEST(SequencePlan, AScenarioTakesAFilesChannelWithItsOwnSampler) {
    // animations[0] of the fixture: LINEAR, three keys from 0 to 2.5 s.
    Scenario s = from_animation("0:wing");
    ASSERT_TRUE(read_animation_keys(s).ok());
    ASSERT_EQ(s.keys.sequence.size(), 3u);
    EXPECT_EQ(s.keys.sequence.front().time, 0.0);
    EXPECT_EQ(s.keys.sequence.back().time, 2.5);
    EXPECT_EQ(s.keys.animation, "0:wing");  // kept, so that the file is written as it was
    EXPECT_TRUE(s.keys.tangents.empty());
    EXPECT_EQ(s.curves, (std::vector<Curve>{Curve::GltfLinear}));
    EXPECT_TRUE(check_complete(s).ok());
    // Reading again adds nothing twice.
    ASSERT_TRUE(read_animation_keys(s).ok());
    EXPECT_EQ(s.curves.size(), 1u);
    const Plan plan = plan_of(s);
    ASSERT_EQ(plan.viewports.size(), 2u);
    EXPECT_EQ(plan.viewports[1].curve, Curve::GltfLinear);
}

TEST(SequencePlan, ACubicSplineChannelDrawsWithItsTangents) {
    Scenario s = from_animation("2");
    s.t = {0.5};
    ASSERT_TRUE(read_animation_keys(s).ok());
    ASSERT_EQ(s.keys.tangents.size(), 2u);
    ASSERT_EQ(s.curves, (std::vector<Curve>{Curve::GltfCubicSpline}));
    const Sequence with(s.keys.sequence, interpolation_options(s), s.keys.tangents);
    const Sequence without(s.keys.sequence, interpolation_options(s));
    const Plan plan = plan_of(s);
    const Mat3 drawn = object_rotation(plan.viewports[1]);
    const SequenceMethod cubic{Curve::GltfCubicSpline, Method::Slerp};
    EXPECT_LE(largest_difference(drawn, with.value(cubic, 0.5).matrix), 1e-15);
    // The fixture's tangents matter: without them the curve is elsewhere.
    EXPECT_GT(largest_difference(drawn, without.value(cubic, 0.5).matrix), 0.01);
}

TEST(SequencePlan, BadChannelsAreNamed) {
    Scenario s = from_animation("7");
    auto r = read_animation_keys(s);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "keys.animation '7': " + kAnimated + " has 3 animations");
    s = from_animation("0:tail");
    r = read_animation_keys(s);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message,
              "keys.animation '0:tail': " + kAnimated +
                  ": animation 0 turns no node 'tail' (its rotation channels turn 0 \"wing\")");
    s = from_animation("0");
    s.curves = {Curve::GltfCubicSpline};
    r = read_animation_keys(s);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "keys.animation '0': curves lists gltf-cubicspline, but " +
                                     kAnimated +
                                     ": animations[0].channels[0] is LINEAR, without tangents");
    Scenario builtin;
    builtin.keys.animation = "0";
    r = read_animation_keys(builtin);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message,
              "keys.animation '0': the bundled aircraft has no animations (set model.path)");
    // Nothing to read: nothing done.
    Scenario plain;
    EXPECT_TRUE(read_animation_keys(plain).ok());
    EXPECT_TRUE(plain.keys.sequence.empty());
}

}  // namespace
}  // namespace attitude::scene
