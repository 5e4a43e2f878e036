// One key in every representation, and set from any of them.
#include <gtest/gtest.h>

#include <limits>

#include "core/orientation_spec.hpp"
#include "unit/test_helpers.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

using test::MatNear;

Orientation fixed_key(double a, double b, double c, AxisOrder order = AxisOrder::xyz()) {
    return Orientation(FixedAngles{order, Degrees(a), Degrees(b), Degrees(c)});
}

TEST(KeyForms, EveryFormDescribesTheSameRotation) {
    const Orientation key = fixed_key(10, 20, 30);
    const KeyForms f = key_forms(key, AxisOrder::xyz());
    EXPECT_EQ(f.authored, Representation::Fixed);
    EXPECT_EQ(f.spec, to_spec(key));
    EXPECT_NEAR(f.fixed_deg[0], 10, 1e-12);
    EXPECT_NEAR(f.fixed_deg[1], 20, 1e-12);
    EXPECT_NEAR(f.fixed_deg[2], 30, 1e-12);
    const Mat3 m = key.matrix();
    EXPECT_TRUE(MatNear(to_matrix(EulerAngles{f.order, Degrees(f.euler_deg[0]),
                                              Degrees(f.euler_deg[1]), Degrees(f.euler_deg[2])}),
                        m, 1e-12));
    EXPECT_TRUE(MatNear(to_matrix(AxisAngle{f.axis, Degrees(f.angle_deg)}), m, 1e-12));
    EXPECT_TRUE(MatNear(to_matrix(f.quat), m, 1e-12));
    EXPECT_TRUE(MatNear(to_matrix(ExpMap{f.exp_map}), m, 1e-12));
    EXPECT_TRUE(MatNear(f.matrix, m, 0));
    EXPECT_TRUE(MatNear(*look_rotation(f.look_direction, f.look_up), m, 1e-12));
}

TEST(KeyForms, FixedAnglesReadInAnotherOrderAreThatOrdersAngles) {
    const Orientation key = fixed_key(10, 20, 30);
    const AxisOrder zyx = *AxisOrder::parse("zyx");
    const KeyForms f = key_forms(key, zyx);
    EXPECT_TRUE(MatNear(to_matrix(FixedAngles{zyx, Degrees(f.fixed_deg[0]), Degrees(f.fixed_deg[1]),
                                              Degrees(f.fixed_deg[2])}),
                        key.matrix(), 1e-12));
    EXPECT_GT(std::fabs(f.fixed_deg[0] - 10), 1);  // not the authored numbers
}

TEST(KeyEditor, EachBuilderAuthorsItsOwnForm) {
    const Orientation reference = fixed_key(10, 20, 30);
    const KeyForms f = key_forms(reference, AxisOrder::xyz());
    const std::pair<Result<Orientation>, Representation> built[] = {
        {key_from_fixed(AxisOrder::xyz(), f.fixed_deg), Representation::Fixed},
        {key_from_euler(AxisOrder::xyz(), f.euler_deg), Representation::Euler},
        {key_from_axis_angle(3.0 * f.axis, f.angle_deg), Representation::AxisAngle},
        {key_from_quat(-2.0 * f.quat), Representation::Quaternion},
        {key_from_exp_map(f.exp_map), Representation::ExpMap},
        {key_from_matrix(f.matrix), Representation::Matrix},
        {key_from_look(5.0 * f.look_direction, f.look_up), Representation::Look},
        {key_from_spec(f.spec), Representation::Fixed},
    };
    for (const auto& [key, representation] : built) {
        ASSERT_TRUE(key) << key.error().message;
        EXPECT_EQ(key->representation(), representation);
        EXPECT_TRUE(MatNear(key->matrix(), reference.matrix(), 1e-12))
            << representation_name(representation);
    }
    // A quaternion keeps its sign, normalised.
    const Quat q = key_from_quat(-2.0 * f.quat)->quat();
    EXPECT_NEAR(q.w, -f.quat.w, 1e-15);
}

TEST(KeyEditor, InvalidInputIsRefusedWithAMessage) {
    Mat3 sheared = Mat3::identity();
    sheared(0, 1) = 0.1;
    const std::pair<Result<Orientation>, std::string> refused[] = {
        {key_from_axis_angle({0, 0, 0}, 30), "axis is zero"},
        {key_from_quat({0, 0, 0, 0}), "zero quaternion"},
        {key_from_matrix(sheared), "not a rotation"},
        {key_from_matrix(-1.0 * Mat3::identity()), "not a rotation"},
        {key_from_look({0, 0, 0}, {0, 1, 0}), "direction is zero"},
        {key_from_look({0, 2, 0}, {0, 1, 0}), "parallel"},
        {key_from_look({1, 0, 0}, {0, 0, 0}), "up hint is zero"},
        {key_from_fixed(AxisOrder::xyz(), {0, std::nan(""), 0}), "finite"},
        {key_from_exp_map({std::numeric_limits<double>::infinity(), 0, 0}), "finite"},
        {key_from_spec("axis:0,0,0:10"), "axis is zero"},
    };
    for (const auto& [key, words] : refused) {
        ASSERT_FALSE(key) << words;
        EXPECT_NE(key.error().message.find(words), std::string::npos) << key.error().message;
    }
}

TEST(KeyEditor, RefusedEditLeavesTheKeyUnchanged) {
    ViewerState state;
    const std::string before = to_spec(state.key(1));
    const auto r = state.set_key(1, key_from_quat({0, 0, 0, 0}));
    EXPECT_FALSE(r);
    EXPECT_EQ(to_spec(state.key(1)), before);
    EXPECT_EQ(state.message().level, Message::Level::Error);
    EXPECT_EQ(state.message().text.rfind("key 1: quaternion:", 0), 0u) << state.message().text;
}

TEST(KeyEditor, EditingOneFormUpdatesTheOthersWhenReRead) {
    ViewerState state;
    ASSERT_TRUE(state.set_key(0, key_from_axis_angle({0, 1, 0}, 90)));
    EXPECT_EQ(state.key(0).representation(), Representation::AxisAngle);
    EXPECT_EQ(state.editor_representation(0), Representation::AxisAngle);
    const KeyForms f = state.key_forms_of(0);
    EXPECT_NEAR(f.fixed_deg[1], 90, 1e-9);
    EXPECT_NEAR(f.quat.w, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(f.look_direction.x, 1, 1e-15);  // the nose turned from +z to +x
}

TEST(KeyEditor, KeyInRepresentationKeepsTheRotation) {
    const Quat q = normalized(Quat{0.3, -0.5, 0.7, 0.2});
    for (int r = 0; r <= static_cast<int>(Representation::Look); ++r) {
        const auto representation = static_cast<Representation>(r);
        const Orientation key = key_in_representation(q, representation, *AxisOrder::parse("zxz"));
        EXPECT_EQ(key.representation(), representation);
        EXPECT_TRUE(MatNear(key.matrix(), to_matrix(q), 1e-12))
            << representation_name(representation);
    }
}

}  // namespace
}  // namespace attitude::viewer
