// Readouts per method at t and plots over t, against closed forms.
#include <gtest/gtest.h>

#include "core/orientation_spec.hpp"
#include "unit/test_helpers.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

Orientation spec(const char* text) {
    return *parse_orientation_spec(text);
}

TEST(Plots, SlerpAngularSpeedIsTheAngleBetweenTheKeys) {
    const Orientation k0 = spec("fixed:xyz:10,-20,30"), k1 = spec("axis:1,2,3:140");
    const double between = Degrees(rotation_angle_between(k0.quat(), k1.quat())).value;
    const MethodPlot plot = method_plot(Method::Slerp, k0, k1, {}, 41);
    ASSERT_EQ(plot.t.size(), 41u);
    ASSERT_EQ(plot.angular_speed_deg.size(), 40u);
    EXPECT_DOUBLE_EQ(plot.speed_t.front(), 0.5 / 40);
    for (double speed : plot.angular_speed_deg)
        EXPECT_NEAR(speed, between, 1e-6);
    for (double d : plot.degrees_from_slerp)
        EXPECT_EQ(d, 0);
    for (double det : plot.determinant)
        EXPECT_NEAR(det, 1, 1e-12);
}

TEST(Plots, FixedLerpSpeedIsNotConstantNearGimbalLock) {
    const MethodPlot plot = method_plot(Method::FixedLerp, spec("fixed:xyz:0,90,0"),
                                        spec("fixed:xyz:90,45,90"), {}, 21);
    const auto [lo, hi] =
        std::minmax_element(plot.angular_speed_deg.begin(), plot.angular_speed_deg.end());
    EXPECT_GT(*hi - *lo, 5);
    EXPECT_GT(*std::max_element(plot.degrees_from_slerp.begin(), plot.degrees_from_slerp.end()),
              10);
}

TEST(Plots, MatrixLerpDeterminantIsZeroHalfwayBetweenPlusAndMinus90AboutY) {
    const MethodPlot plot =
        method_plot(Method::MatrixLerp, spec("axis:0,1,0:90"), spec("axis:0,1,0:-90"), {}, 11);
    EXPECT_NEAR(plot.determinant[5], 0, 1e-15);
    EXPECT_NEAR(plot.determinant[0], 1, 1e-15);
    // det of the lerp is (1-2t)² in the xz block: closed form at every sample.
    for (std::size_t i = 0; i < plot.t.size(); ++i)
        EXPECT_NEAR(plot.determinant[i], std::pow(1 - 2 * plot.t[i], 2), 1e-12) << plot.t[i];
}

TEST(Plots, NiceCeilingsAreOneTwoTwoAndAHalfOrFiveTimesAPowerOfTen) {
    EXPECT_EQ(nice_ceiling(0.7), 1);
    EXPECT_EQ(nice_ceiling(1), 1);
    EXPECT_EQ(nice_ceiling(1.01), 2);
    EXPECT_EQ(nice_ceiling(2.2), 2.5);
    EXPECT_EQ(nice_ceiling(3), 5);
    EXPECT_EQ(nice_ceiling(45.1), 50);
    EXPECT_EQ(nice_ceiling(120), 200);
    EXPECT_NEAR(nice_ceiling(0.0123), 0.02, 1e-15);
}

TEST(Plots, OneAxisPerQuantityForEveryMethodWithAFlatLineReadingAsFlat) {
    const Orientation k0 = spec("fixed:xyz:0,90,0"), k1 = spec("fixed:xyz:90,45,90");
    std::vector<MethodPlot> plots;
    for (Method m : kFiveMethods)
        plots.push_back(method_plot(m, k0, k1, {}, 41));
    // Speed: from 0 up past every method's fastest, so slerp's constant
    // 45 deg per unit t sits in the middle of the axis, not on an edge.
    const PlotAxis speed = plot_axis(PlotQuantity::AngularSpeed, plots);
    EXPECT_EQ(speed.lo, 0);
    double fastest = 0;
    for (const MethodPlot& p : plots)
        for (double v : p.angular_speed_deg)
            fastest = std::max(fastest, v);
    EXPECT_GE(speed.hi, fastest);
    EXPECT_LT(speed.hi, 2.5 * fastest);
    EXPECT_EQ(speed.ticks, (std::vector<double>{0, speed.hi / 2, speed.hi}));
    // Slerp alone: a flat 45 is drawn on 0..50, in the upper part, not as a
    // full-height wobble; degrees from slerp, all zero, on 0..5.
    const std::vector<MethodPlot> slerp_only = {method_plot(Method::Slerp, k0, k1, {}, 41)};
    EXPECT_EQ(plot_axis(PlotQuantity::AngularSpeed, slerp_only).hi, 50);
    EXPECT_EQ(plot_axis(PlotQuantity::DegreesFromSlerp, slerp_only).hi, 5);
    EXPECT_EQ(plot_axis(PlotQuantity::DegreesFromSlerp, slerp_only).lo, 0);
    // The determinant: 0 to 1 for rotations; below 0 when the lerp's is.
    EXPECT_EQ(plot_axis(PlotQuantity::Determinant, slerp_only).hi, 1);
    const std::vector<MethodPlot> flip = {
        method_plot(Method::MatrixLerp, spec("axis:0,1,0:0"), spec("axis:0,1,0:180"), {}, 41)};
    const PlotAxis det = plot_axis(PlotQuantity::Determinant, flip);
    EXPECT_LE(det.lo, *std::min_element(flip[0].determinant.begin(), flip[0].determinant.end()));
    EXPECT_EQ(det.hi, 1);
    EXPECT_EQ(plot_title(PlotQuantity::AngularSpeed, false), "angular speed (deg per unit t)");
    EXPECT_EQ(plot_title(PlotQuantity::DegreesFromSlerp, true), "degrees from piecewise slerp");
}

TEST(Plots, HoveringReadsTheValueAtAnyT) {
    const MethodPlot p =
        method_plot(Method::MatrixLerp, spec("axis:0,1,0:90"), spec("axis:0,1,0:-90"), {}, 11);
    EXPECT_NEAR(plot_value_at(p, PlotQuantity::Determinant, 0.5), 0, 1e-15);
    EXPECT_NEAR(plot_value_at(p, PlotQuantity::Determinant, 0.0), 1, 1e-15);
    EXPECT_NEAR(plot_value_at(p, PlotQuantity::Determinant, -1), 1, 1e-15);  // held at the ends
    // Between samples 0.5 and 0.6: the line between their values.
    EXPECT_NEAR(plot_value_at(p, PlotQuantity::Determinant, 0.55),
                0.5 * (p.determinant[5] + p.determinant[6]), 1e-12);
    // Speed samples sit at the intervals' middles.
    EXPECT_NEAR(plot_value_at(p, PlotQuantity::AngularSpeed, p.speed_t[3]), p.angular_speed_deg[3],
                1e-12);
}

TEST(Readouts, MatrixLerpReportsItsNearestRotation) {
    const MethodReadout r =
        method_readout(Method::MatrixLerp, spec("axis:0,1,0:90"), spec("axis:0,1,0:-90"), 0.5, {});
    EXPECT_NEAR(r.determinant, 0, 1e-15);
    EXPECT_GT(r.orthonormality_error, 1);
    EXPECT_TRUE(r.is_nearest_rotation);
    EXPECT_FALSE(r.nearest_rotation_unique);
    EXPECT_NEAR(r.angle_deg, 0, 1e-9);  // the nearest to the identity
}

TEST(Readouts, EveryFormIsOfTheSameRotation) {
    const Orientation k0 = spec("fixed:xyz:10,-20,30"), k1 = spec("axis:1,2,3:140");
    InterpolationOptions options;
    options.order = *AxisOrder::parse("zyx");
    for (Method m : kAllMethods) {
        const MethodReadout r = method_readout(m, k0, k1, 0.3, options);
        const Mat3 rotation = to_matrix(r.quat);
        EXPECT_EQ(r.order, options.order);
        EXPECT_TRUE(
            test::MatNear(to_matrix(FixedAngles{r.order, Degrees(r.fixed_deg[0]),
                                                Degrees(r.fixed_deg[1]), Degrees(r.fixed_deg[2])}),
                          rotation, 1e-12))
            << method_id(m);
        EXPECT_TRUE(
            test::MatNear(to_matrix(AxisAngle{r.axis, Degrees(r.angle_deg)}), rotation, 1e-12));
        EXPECT_TRUE(test::MatNear(to_matrix(ExpMap{r.exp_map}), rotation, 1e-12));
        EXPECT_NEAR(r.determinant, r.matrix.determinant(), 0);
        const Interpolated slerp = interpolate(Method::Slerp, k0, k1, 0.3, options);
        EXPECT_NEAR(r.degrees_from_slerp, Degrees(rotation_angle_between(r.quat, slerp.quat)).value,
                    1e-12);
        if (m == Method::Slerp) {
            EXPECT_EQ(r.degrees_from_slerp, 0);
        }
    }
}

TEST(Readouts, TheStateReportsEveryEnabledMethodInOrder) {
    ViewerState state;
    ASSERT_TRUE(state.set_method_enabled(Method::Nlerp, true));
    const auto readouts = state.readouts();
    ASSERT_EQ(readouts.size(), 6u);
    EXPECT_EQ(readouts.back().method, Method::Nlerp);
    const auto plots = state.plots(5);
    ASSERT_EQ(plots.size(), 6u);
    EXPECT_EQ(plots[0].t.size(), 5u);
}

}  // namespace
}  // namespace attitude::viewer
