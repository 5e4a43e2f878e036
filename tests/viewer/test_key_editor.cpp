// One key in every representation, and set from any of them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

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

// ---- forms edited as a whole (FormDraft, key_form_values, key_from_form)

TEST(FormDrafts, ANewMatrixIsEnteredThroughItsNineFieldsAtOnce) {
    // 90 degrees about z: every row differs from the identity's, so no row
    // applied alone (the old editor) could make a rotation.
    ViewerState state;
    state.set_editor_representation(0, Representation::Matrix);
    FormDraft d;
    d.follow(key_form_values(state.key_forms_of(0), Representation::Matrix));
    ASSERT_EQ(d.values.size(), 9u);
    const std::vector<double> typed = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    Mat3 m0 = state.key(0).matrix();
    for (int row = 0; row < 3; ++row) {
        for (int j = 0; j < 3; ++j)
            d.values[std::size_t(row * 3 + j)] = typed[std::size_t(row * 3 + j)];
        d.edit();
        // Mid-way, one row typed: the draft keeps it and the key is untouched.
        EXPECT_TRUE(MatNear(state.key(0).matrix(), m0, 0));
        d.follow(key_form_values(state.key_forms_of(0), Representation::Matrix));  // the next frame
        EXPECT_EQ(d.values[std::size_t(row * 3)], typed[std::size_t(row * 3)])
            << "a frame lost what was typed";
    }
    d.applied(state.set_key(0, key_from_form(Representation::Matrix, d.values)));
    EXPECT_FALSE(d.edited);
    EXPECT_TRUE(d.refusal.empty());
    Mat3 want;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            want(i, j) = typed[std::size_t(i * 3 + j)];
    EXPECT_TRUE(MatNear(state.key(0).matrix(), want, 0));
    EXPECT_EQ(state.key(0).representation(), Representation::Matrix);
}

TEST(FormDrafts, ARefusalKeepsTheKeyAndWhatWasTypedAndSaysWhy) {
    ViewerState state;
    const Mat3 before = state.key(1).matrix();
    FormDraft d;
    d.follow(key_form_values(state.key_forms_of(1), Representation::Matrix));
    d.values = {1, 0, 0, 0, 2, 0, 0, 0, 1};  // a stretch, not a rotation
    d.edit();
    d.applied(state.set_key(1, key_from_form(Representation::Matrix, d.values)));
    EXPECT_TRUE(d.edited);
    EXPECT_NE(d.refusal.find("not a rotation"), std::string::npos) << d.refusal;
    EXPECT_EQ(d.values[4], 2);
    d.follow(key_form_values(state.key_forms_of(1), Representation::Matrix));
    EXPECT_EQ(d.values[4], 2) << "a refused draft must not snap back";
    EXPECT_TRUE(MatNear(state.key(1).matrix(), before, 0));
    d.revert();
    d.follow(key_form_values(state.key_forms_of(1), Representation::Matrix));
    EXPECT_TRUE(d.refusal.empty());
    EXPECT_EQ(d.values[4], before(1, 1));
}

TEST(FormDrafts, AMatrixTypedWithFewDigitsIsOfferedItsNearestRotation) {
    // Rz(30 deg) written to four decimals: 0.8660 -0.5000 0 / 0.5000 0.8660 0
    // / 0 0 1 is 2.5e-5 from orthonormal, past the 1e-6 the matrix form asks.
    const std::vector<double> typed{0.8660, -0.5, 0, 0.5, 0.8660, 0, 0, 0, 1};
    ASSERT_FALSE(key_from_form(Representation::Matrix, typed).ok());
    const auto offer = nearest_rotation_offer(typed);
    ASSERT_TRUE(offer.has_value());
    // The offer is a rotation the form takes, within the rounding of what was typed.
    const auto key = key_from_form(Representation::Matrix, *offer);
    ASSERT_TRUE(key.ok()) << key.error().message;
    const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
    const std::vector<double> exact{c, -s, 0, s, c, 0, 0, 0, 1};
    for (std::size_t i = 0; i < 9; ++i) {
        EXPECT_NEAR((*offer)[i], exact[i], 3e-5) << i;
        EXPECT_NEAR((*offer)[i], typed[i], 3e-5) << i;
    }
    // Nothing to offer: a stretch (a typo, not rounding), a reflection, a
    // matrix with no unique nearest rotation, a NaN, the wrong count.
    EXPECT_FALSE(nearest_rotation_offer({1, 0, 0, 0, 2, 0, 0, 0, 1}).has_value());
    EXPECT_FALSE(nearest_rotation_offer({-1, 0, 0, 0, 1, 0, 0, 0, 1}).has_value());
    EXPECT_FALSE(nearest_rotation_offer({0, 0, 0, 0, 0, 0, 0, 0, 0}).has_value());
    EXPECT_FALSE(nearest_rotation_offer({std::nan(""), 0, 0, 0, 1, 0, 0, 0, 1}).has_value());
    EXPECT_FALSE(nearest_rotation_offer({1, 0, 0}).has_value());
    // Just inside and just outside kNearRotationOffer of the identity.
    EXPECT_TRUE(nearest_rotation_offer({1.04, 0, 0, 0, 1, 0, 0, 0, 1}).has_value());
    EXPECT_FALSE(nearest_rotation_offer({1.06, 0, 0, 0, 1, 0, 0, 0, 1}).has_value());
}

TEST(FormDrafts, AQuaternionIsNormalisedOnceFromAllFourNumbers) {
    // (1, 1, 0, 0) typed one number at a time and normalised after each (the
    // old editor) ends elsewhere; applied as a whole it is 90 degrees about x.
    ViewerState state;
    auto key = key_from_form(Representation::Quaternion, {1, 1, 0, 0});
    ASSERT_TRUE(key);
    ASSERT_TRUE(state.set_key(0, key));
    const Quat q = state.key_forms_of(0).quat;
    EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(q.x, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(q.y, 0, 1e-15);
    EXPECT_NEAR(q.z, 0, 1e-15);
    EXPECT_FALSE(key_from_form(Representation::Quaternion, {0, 0, 0, 0}));
}

TEST(FormDrafts, FormsGiveAndTakeTheirNumbersInFieldOrder) {
    const Orientation key = fixed_key(10, 20, 30);
    const KeyForms f = key_forms(key, AxisOrder::xyz());
    for (Representation r :
         {Representation::Quaternion, Representation::Matrix, Representation::Look}) {
        const auto values = key_form_values(f, r);
        auto back = key_from_form(r, values);
        ASSERT_TRUE(back) << representation_name(r);
        EXPECT_TRUE(MatNear(back->matrix(), key.matrix(), 1e-12)) << representation_name(r);
        EXPECT_EQ(back->representation(), r);
    }
    EXPECT_TRUE(key_form_values(f, Representation::Fixed).empty());
    const auto wrong = key_from_form(Representation::Matrix, {1, 0, 0});
    ASSERT_FALSE(wrong);
    EXPECT_NE(wrong.error().message.find("expected 9 numbers, got 3"), std::string::npos)
        << wrong.error().message;
    const auto look = key_from_form(Representation::Look, {0, 1, 0, 0, 2, 0});
    ASSERT_FALSE(look);
    EXPECT_NE(look.error().message.find("parallel"), std::string::npos);
}

}  // namespace
}  // namespace attitude::viewer
