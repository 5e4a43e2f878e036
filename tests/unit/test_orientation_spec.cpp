// The orientation spec language shared by the command line and scenario files.
#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "test_helpers.hpp"

namespace attitude {
namespace {

using test::MatNear;
using test::SameRotation;

Orientation ok(const char* spec) {
    auto r = parse_orientation_spec(spec);
    EXPECT_TRUE(r.ok()) << spec << ": " << (r.ok() ? "" : r.error().message);
    return r.ok() ? *r : Orientation();
}
std::string fails(const char* spec) {
    auto r = parse_orientation_spec(spec);
    EXPECT_FALSE(r.ok()) << spec;
    return r.ok() ? "" : r.error().message;
}

TEST(OrientationSpec, EveryKindParsesToItsRotation) {
    EXPECT_TRUE(MatNear(
        ok("fixed:xyz:10,45,90").matrix(),
        to_matrix(FixedAngles{AxisOrder::xyz(), Degrees(10), Degrees(45), Degrees(90)}), 1e-15));
    EXPECT_EQ(ok("fixed:zxz:1,2,3").representation(), Representation::Fixed);
    EXPECT_TRUE(
        MatNear(ok("euler:xyz:10,20,30").matrix(), ok("fixed:zyx:30,20,10").matrix(), 1e-15));
    EXPECT_TRUE(MatNear(ok("axis:0,2,0:90").matrix(), rotation_about(Axis::Y, Degrees(90)), 1e-15));
    EXPECT_TRUE(SameRotation(ok("quat:2,0,0,0").quat(), Quat::identity(), 0));
    EXPECT_TRUE(MatNear(ok("exp:0,0,1.5707963267948966").matrix(),
                        rotation_about(Axis::Z, Degrees(90)), 1e-15));
    EXPECT_TRUE(MatNear(ok("matrix:0,0,1,0,1,0,-1,0,0").matrix(),
                        rotation_about(Axis::Y, Degrees(90)), 1e-15));
    EXPECT_EQ(ok("look:3,-4,5").representation(), Representation::Look);
    EXPECT_TRUE(
        MatNear(ok("look:0,1,0:0,0,-1").matrix(), *look_rotation({0, 1, 0}, {0, 0, -1}), 0));
    // Spaces, a leading plus and exponents are fine.
    EXPECT_TRUE(
        MatNear(ok("fixed:xyz: +1e1, 45 ,90").matrix(), ok("fixed:xyz:10,45,90").matrix(), 0));
    // Tiny and huge quaternion and axis components are scaled before normalising.
    EXPECT_TRUE(
        SameRotation(ok("quat:1e-300,0,0,1e-300").quat(), normalized(Quat{1, 0, 0, 1}), 1e-15));
    EXPECT_TRUE(
        MatNear(ok("axis:0,1e300,0:90").matrix(), rotation_about(Axis::Y, Degrees(90)), 1e-15));
}

TEST(OrientationSpec, MessagesSayWhatIsWrong) {
    EXPECT_EQ(
        fails("fixed:xxy:1,2,3"),
        "fixed: unknown order 'xxy' (valid: xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy zxz zyz)");
    EXPECT_EQ(fails("fixed:xyz:1,2"), "fixed angles: expected 3 comma-separated numbers, got 2");
    EXPECT_EQ(fails("fixed:xyz:1,nan,3"), "fixed angles: number 2: 'nan' is not a finite number");
    EXPECT_EQ(fails("fixed:xyz:1,2,3x"), "fixed angles: number 3: '3x' is not a number");
    EXPECT_EQ(fails("euler:xyz:1,2,1e999"), "euler angles: number 3: '1e999' is out of range");
    EXPECT_EQ(fails("fixed:xyz:1,2,2e9"),
              "fixed: angle c: 2e+09 degrees is out of range (at most 1e9 in magnitude)");
    EXPECT_EQ(fails("quat:0,0,0,0"), "quat: the zero quaternion is not a rotation");
    EXPECT_EQ(fails("quat:1,0,0"), "quat: expected 4 comma-separated numbers, got 3");
    EXPECT_EQ(fails("axis:0,0,0:10"), "axis: the axis is zero");
    EXPECT_EQ(fails("axis:0,0,1"), "axis: expected axis:x,y,z:deg");
    EXPECT_EQ(fails("axis:0,0,1:inf"), "axis angle: 'inf' is not a finite number");
    EXPECT_EQ(fails("exp:1,2"), "exp: expected 3 comma-separated numbers, got 2");
    EXPECT_EQ(fails("look:0,0,0"), "look: the direction is zero");
    EXPECT_EQ(fails("look:0,2,0"),
              "look: the direction is parallel to the up hint, so the up (+y) axis is undefined; "
              "give another "
              "hint, e.g. look:0,2,0:0,0,1");
    EXPECT_EQ(fails("fixed:xyz:1,,3"), "fixed angles: number 2: empty number");
    EXPECT_NE(fails("matrix:1,0,0,0,1,0,0,0,-1").find("matrix: not a rotation"), std::string::npos);
    EXPECT_NE(fails("matrix:1,0,0,0,1,0,0,0,1.00001").find("not a rotation"), std::string::npos);
    EXPECT_NE(fails("").find("empty orientation"), std::string::npos);
    EXPECT_NE(fails("banana").find("is not an orientation"), std::string::npos);
    EXPECT_NE(fails("foo:1,2,3").find("unknown orientation kind 'foo'"), std::string::npos);
}

TEST(OrientationSpec, MatrixToleranceIsOneMillionth) {
    EXPECT_TRUE(parse_orientation_spec("matrix:1,0,0,0,1,0,0,0,1.0000004").ok());
    EXPECT_FALSE(parse_orientation_spec("matrix:1,0,0,0,1,0,0,0,1.000003").ok());
}

TEST(OrientationSpec, WritingASpecBackParsesToTheSameKey) {
    test::Random rnd(501);
    for (int k = 0; k < 500; ++k) {
        const Orientation o = rnd.key();
        const std::string spec = to_spec(o);
        const auto back = parse_orientation_spec(spec);
        ASSERT_TRUE(back.ok()) << spec << ": " << back.error().message;
        ASSERT_EQ(back->representation(), o.representation()) << spec;
        ASSERT_TRUE(MatNear(back->matrix(), o.matrix(), 1e-14)) << spec;
    }
}

// Found by fuzz_orientation_spec (tests/fuzz/found/orientation_spec/): at
// 9e8 degrees the angle's radians have no degree string that maps back to
// them at any precision of r * 180 / pi, so the spec written back was an ulp
// off (2e-9 in the matrix). Every angle a spec gives is written so that it
// reads back to the very same radians, however large (up to the 1e9 limit).
TEST(OrientationSpec, LargeAnglesAreWrittenBackExactly) {
    const auto same_radians = [](const std::string& spec) {
        const auto o = parse_orientation_spec(spec);
        EXPECT_TRUE(o.ok()) << spec;
        const auto back = parse_orientation_spec(to_spec(*o));
        EXPECT_TRUE(back.ok()) << to_spec(*o);
        return o->matrix() == back->matrix() && to_spec(*back) == to_spec(*o);
    };
    EXPECT_TRUE(same_radians("fixed:yzx:899999999.9999999,1e-7,-180"));
    test::Random rnd(77);
    for (int k = 0; k < 2000; ++k) {
        const double a = rnd.uniform(-1e9, 1e9), b = rnd.uniform(-1e6, 1e6),
                     c = rnd.uniform(-1e3, 1e3);
        char spec[160];
        std::snprintf(spec, sizeof spec, "euler:zxz:%.17g,%.17g,%.17g", a, b, c);
        ASSERT_TRUE(same_radians(spec)) << spec;
        std::snprintf(spec, sizeof spec, "axis:1,2,3:%.17g", a);
        ASSERT_TRUE(same_radians(spec)) << spec;
    }
}

TEST(Numbers, StrictParsing) {
    EXPECT_EQ(*parse_number(" 2.5 "), 2.5);
    EXPECT_EQ(*parse_number("+3"), 3.0);
    EXPECT_EQ(*parse_number("-1e-3"), -1e-3);
    for (const char* bad : {"", " ", "1.2.3", "0x10", "--1", "1e", "inf", "-nan", "1 2"})
        EXPECT_FALSE(parse_number(bad).ok()) << bad;
    EXPECT_EQ(parse_number_list("1,2,3", 0)->size(), 3u);
    EXPECT_FALSE(parse_number_list("1,2,", 0).ok());
}

}  // namespace
}  // namespace attitude
