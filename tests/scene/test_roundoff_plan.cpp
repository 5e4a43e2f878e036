// The round-off experiment's plan (scene/roundoff.hpp) through scene::Shot:
// the shot alone decides it is a round-off scenario, runs the experiment
// once, and plans two views a column with their labels.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "scene/shot.hpp"

namespace attitude::scene {
namespace {

ModelRef aircraft() {
    static const ModelRef model = [] {
        auto m = load_scenario_model(Scenario{}, ATTITUDE_DATA_DIR);
        EXPECT_TRUE(m) << m.error().message;
        return share_model(std::move(m).value());
    }();
    return model;
}

Scenario small_roundoff() {
    auto s = load_preset("round-off", std::string(ATTITUDE_DATA_DIR) + "/scenarios");
    EXPECT_TRUE(s) << s.error().message;
    Scenario r = std::move(s).value();
    r.roundoff->frames = 720;  // two orbits: quick
    r.image.width = 900;
    r.image.height = 500;
    return r;
}

TEST(RoundoffPlan, TheShotRunsTheExperimentAndPlansTwoViewsAnApproach) {
    const Scenario s = small_roundoff();
    auto shot = Shot::create(s, aircraft());
    ASSERT_TRUE(shot) << shot.error().message;
    EXPECT_TRUE(shot->is_roundoff());
    ASSERT_NE(shot->roundoff_run(), nullptr);
    EXPECT_EQ(shot->image_count(), roundoff_frames(s).size());
    EXPECT_EQ(image_count(s), shot->image_count());
    const std::size_t approaches = s.roundoff->approaches.size();
    ASSERT_EQ(approaches, 3u);

    const Plan plan = shot->plan(0);
    EXPECT_EQ(plan.width, 900);
    EXPECT_EQ(plan.height, 500);
    ASSERT_EQ(plan.viewports.size(), 2 * approaches);
    for (std::size_t i = 0; i < plan.viewports.size(); ++i) {
        const ViewportPlan& vp = plan.viewports[i];
        EXPECT_FALSE(vp.method) << "no interpolation method";
        // Orbit and earth lines, the moon, its ghost: no mesh of the model
        // (its vertices move one by one).
        ASSERT_EQ(vp.draws.size(), 3u);
        for (const Draw& d : vp.draws)
            EXPECT_TRUE(std::holds_alternative<GeometryDraw>(d));
        EXPECT_EQ(std::get<GeometryDraw>(vp.draws[0]).topology, Topology::Lines);
        const auto& moon = std::get<GeometryDraw>(vp.draws[1]);
        EXPECT_EQ(moon.topology, Topology::Triangles);
        EXPECT_EQ(moon.vertices.size(), 3 * aircraft().model->triangle_count());
        EXPECT_TRUE(std::get<GeometryDraw>(vp.draws[2]).state.blend);
        // Column k holds views 2k (the orbit, above) and 2k + 1 (the close-up).
        const int col = static_cast<int>(i / 2);
        EXPECT_GE(vp.rect.x, col * 900 / 3);
        EXPECT_LE(vp.rect.x + vp.rect.width, (col + 1) * 900 / 3);
        if (i % 2 == 1) {
            EXPECT_GT(vp.rect.y, plan.viewports[i - 1].rect.y);
        }
    }
    // Each close-up's frame: four lines, in normalised device coordinates.
    EXPECT_EQ(plan.frame_lines.size(), 8 * approaches);
    for (const LineVertex& v : plan.frame_lines) {
        EXPECT_GE(v.position[0], -1.0f);
        EXPECT_LE(v.position[0], 1.0f);
    }
    // An approach's label and "the moon, close up" per column, the
    // magnification note last.
    ASSERT_EQ(plan.labels.size(), 2 * approaches + 1);
    EXPECT_EQ(plan.labels[0].text.rfind("transform points, float\n", 0), 0u) << plan.labels[0].text;
    EXPECT_EQ(plan.labels[1].text, "the moon, close up");
    EXPECT_EQ(plan.labels[2].text.rfind("update matrix, float\n", 0), 0u) << plan.labels[2].text;
    EXPECT_EQ(plan.labels[4].text.rfind("rebuild from angle, float\n", 0), 0u)
        << plan.labels[4].text;
    EXPECT_NE(plan.labels.back().text.find("drawn x100"), std::string::npos)
        << plan.labels.back().text;
    // One report line per image and approach.
    EXPECT_EQ(shot->report_lines().size(), shot->image_count() * approaches);
}

TEST(RoundoffPlan, LabelsOffLeaveTheViewsAlone) {
    Scenario s = small_roundoff();
    s.overlays.labels = false;
    auto shot = Shot::create(s, aircraft());
    ASSERT_TRUE(shot);
    const Plan plan = shot->plan(0);
    EXPECT_TRUE(plan.labels.empty());
    // Without labels the orbit view reaches the top of the image.
    EXPECT_EQ(plan.viewports[0].rect.y, 0);
}

TEST(RoundoffPlan, TheViewerSizeIsHonoured) {
    auto shot = Shot::create(small_roundoff(), aircraft());
    ASSERT_TRUE(shot);
    const Plan plan = shot->plan(shot->image_count() - 1, 1500, 860);
    EXPECT_EQ(plan.width, 1500);
    EXPECT_EQ(plan.viewports.back().rect.x + plan.viewports.back().rect.width, 1500 - 4);
}

TEST(RoundoffPlan, ARunTooLargeForItsModelIsRefusedNamingTheField) {
    Scenario s = small_roundoff();
    s.roundoff->frames = 10'000'000;
    auto shot = Shot::create(s, aircraft());
    ASSERT_FALSE(shot);
    EXPECT_EQ(shot.error().message.rfind("roundoff.frames: ", 0), 0u) << shot.error().message;
}

}  // namespace
}  // namespace attitude::scene
