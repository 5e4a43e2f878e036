// What the viewer used to draw itself, now plan content described by the
// scenario (issue 28): the gimbal rings of the fixed-angle method with their
// labels and lock banner (overlays.gimbal_rings) and the picked vertex's
// cross (overlays.picked_vertex). attitude shot of a viewer's export draws
// them as the window does; tests/viewer/xvfb_viewer.py compares the pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "core/orientation_spec.hpp"
#include "scene/gimbal_rings.hpp"
#include "scene/shot.hpp"

namespace attitude::scene {
namespace {

Scenario gimbal_lock_keys() {
    Scenario s;
    s.keys.from = *parse_orientation_spec("fixed:xyz:0,90,0");
    s.keys.to = *parse_orientation_spec("fixed:xyz:90,45,90");
    return s;
}

// Three vertices in two primitives: vertex 2 is the second primitive's first.
ModelRef three_vertices() {
    model::Model m;
    model::Primitive a, b;
    a.positions = {{0, 0, 0}, {1, 0, 0}};
    a.normals = {{0, 0, 1}, {0, 0, 1}};
    b.positions = {{0.25f, 0.5f, -0.75f}};
    b.normals = {{0, 0, 1}};
    m.primitives = {a, b};
    return share_model(std::move(m));
}

Plan plan_of(const Scenario& s, ModelRef model = share_model(model::Model{})) {
    auto shot = Shot::create(s, std::move(model));
    EXPECT_TRUE(shot) << shot.error().message;
    return shot ? shot->plan(0) : Plan{};
}

std::vector<const GeometryDraw*> over_everything(const ViewportPlan& vp) {
    std::vector<const GeometryDraw*> out;
    for (const Draw& d : vp.draws)
        if (const auto* g = std::get_if<GeometryDraw>(&d); g && !g->state.depth_test)
            out.push_back(g);
    return out;
}

std::vector<std::string> texts_inside(const Plan& plan, const Rect& r) {
    std::vector<std::string> out;
    for (const TextRun& t : plan.labels)
        if (t.clip == r) out.push_back(t.text);
    return out;
}

const ViewportPlan& viewport_of(const Plan& plan, Method m) {
    for (const ViewportPlan& vp : plan.viewports)
        if (vp.method == m && !vp.curve) return vp;
    ADD_FAILURE() << "no viewport of " << method_id(m);
    return plan.viewports.front();
}

TEST(GimbalRingsInThePlan, OffByDefaultAndTheFrameIsUnchanged) {
    Scenario s = gimbal_lock_keys();
    const Plan plain = plan_of(s);
    for (const ViewportPlan& vp : plain.viewports)
        EXPECT_TRUE(over_everything(vp).empty());
    s.overlays.gimbal_rings = true;
    const Plan with = plan_of(s);
    // Only the fixed-angle viewport changes.
    for (std::size_t i = 0; i < plain.viewports.size(); ++i) {
        if (plain.viewports[i].method == Method::FixedLerp) continue;
        EXPECT_EQ(plain.viewports[i].draws.size(), with.viewports[i].draws.size());
    }
}

TEST(GimbalRingsInThePlan, ThreeRingsAndTheirLabelsInTheFixedAngleViewportOnly) {
    Scenario s = gimbal_lock_keys();
    s.overlays.gimbal_rings = true;
    s.t = {0.5};  // fixed (45, 67.5, 45): no lock
    const Plan plan = plan_of(s);
    for (const ViewportPlan& vp : plan.viewports) {
        const auto drawn = over_everything(vp);
        if (vp.method != Method::FixedLerp) {
            EXPECT_TRUE(drawn.empty()) << method_id(*vp.method);
            EXPECT_EQ(texts_inside(plan, vp.rect).size(), 1u) << "only the method's own label";
            continue;
        }
        ASSERT_EQ(drawn.size(), 3u) << "three rings, no banner";
        // Each ring is the gimbal of the fixed angles at the viewport's t, in world space.
        const FixedAngles at = fixed_lerp(s.keys.from->fixed(AxisOrder::xyz()),
                                          s.keys.to->fixed(AxisOrder::xyz()), 0.5);
        const GimbalRings want = gimbal_rings(at);
        for (std::size_t k = 0; k < 3; ++k) {
            ASSERT_EQ(drawn[k]->topology, Topology::Lines);
            ASSERT_EQ(drawn[k]->vertices.size(), 2 * (want.rings[k].points.size() - 1));
            const auto& v =
                drawn[k]->vertices[2];  // the second segment's start: the ring's second point
            EXPECT_NEAR(v.position[0], want.rings[k].points[1].x, 1e-6);
            EXPECT_NEAR(v.position[1], want.rings[k].points[1].y, 1e-6);
            EXPECT_NEAR(v.position[2], want.rings[k].points[1].z, 1e-6);
        }
        std::vector<std::string> texts = texts_inside(plan, vp.rect);
        std::sort(texts.begin(), texts.end());
        ASSERT_EQ(texts.size(), 4u);
        EXPECT_EQ(texts[0], "a (xyz x)");
        EXPECT_EQ(texts[1], "b (xyz y)");
        EXPECT_EQ(texts[2], "c (xyz z)");
        // The labels stay inside the viewport and apart from each other.
        std::vector<const TextRun*> rings;
        for (const TextRun& t : plan.labels)
            if (t.clip == vp.rect && t.text.size() == 9) rings.push_back(&t);
        ASSERT_EQ(rings.size(), 3u);
        for (const TextRun* t : rings) {
            EXPECT_GE(t->x, float(vp.rect.x));
            EXPECT_GE(t->y, float(vp.rect.y));
            EXPECT_LE(double(t->x) + 9 * kLabelAdvancePerEm * double(t->size),
                      vp.rect.x + vp.rect.width);
        }
        // Nor over the viewport's own label (its method and t), which comes first.
        const TextRun* own = nullptr;
        for (const TextRun& t : plan.labels)
            if (t.clip == vp.rect && !own) own = &t;
        ASSERT_TRUE(own && own->text.rfind("fixed", 0) == 0);
        const double own_bottom =
            double(own->y) + double(line_count(own->text)) * 2384.0 / 2048.0 * double(own->size);
        for (const TextRun* t : rings)
            EXPECT_GE(double(t->y), own_bottom - 1e-3) << t->text << " over the method's label";
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t j = i + 1; j < 3; ++j) {
                const double wi = 9 * kLabelAdvancePerEm * double(rings[i]->size),
                             wj = 9 * kLabelAdvancePerEm * double(rings[j]->size);
                const bool apart_x = double(rings[i]->x) + wi <= double(rings[j]->x) ||
                                     double(rings[j]->x) + wj <= double(rings[i]->x);
                const bool apart_y = std::fabs(rings[i]->y - rings[j]->y) >= rings[i]->size;
                EXPECT_TRUE(apart_x || apart_y) << rings[i]->text << " over " << rings[j]->text;
            }
    }
}

TEST(GimbalRingsInThePlan, AtTheLockABannerAcrossTheViewportsFootSaysSo) {
    Scenario s = gimbal_lock_keys();
    s.overlays.gimbal_rings = true;
    s.t = {0};             // fixed (0, 90, 0): the outer and inner rings coincide
    s.image.width = 2000;  // roomy cells: the banner's long form
    const Plan plan = plan_of(s);
    const ViewportPlan& fixed = viewport_of(plan, Method::FixedLerp);
    const auto drawn = over_everything(fixed);
    ASSERT_EQ(drawn.size(), 4u) << "three rings and the banner";
    EXPECT_EQ(drawn[3]->topology, Topology::Triangles);
    const auto texts = texts_inside(plan, fixed.rect);
    std::string banner;
    for (const std::string& t : texts)
        if (t.rfind("GIMBAL LOCK", 0) == 0) banner = t;
    ASSERT_FALSE(banner.empty());
    std::string joined = banner;
    std::replace(joined.begin(), joined.end(), '\n', ' ');
    EXPECT_EQ(joined, "GIMBAL LOCK: rings c and a turn about one line");
    // Near the lock the rings are drawn wider.
    const auto unlocked = [&] {
        Scenario u = s;
        u.t = {0.5};
        return over_everything(viewport_of(plan_of(u), Method::FixedLerp))[0]->uniforms.line[2];
    }();
    EXPECT_GT(drawn[0]->uniforms.line[2], unlocked);
}

TEST(GimbalRingsInThePlan, ANarrowViewportLabelsTheRingsByTheirLetters) {
    Scenario s = gimbal_lock_keys();
    s.overlays.gimbal_rings = true;
    s.methods.assign(kAllMethods.begin(), kAllMethods.end());
    s.t = {0};
    s.image.width = 480;  // eight cells of 60 pixels
    s.image.height = 270;
    const Plan plan = plan_of(s);
    const ViewportPlan& fixed = viewport_of(plan, Method::FixedLerp);
    std::vector<std::string> texts = texts_inside(plan, fixed.rect);
    EXPECT_NE(std::find(texts.begin(), texts.end(), "a"), texts.end());
    EXPECT_NE(std::find(texts.begin(), texts.end(), "c"), texts.end());
    EXPECT_NE(std::find(texts.begin(), texts.end(), "GIMBAL\nLOCK"), texts.end())
        << "wrapped to the cell";
}

TEST(PickedVertexInThePlan, ACrossAtTheVertexInEveryViewportWhereItsMethodPutsIt) {
    Scenario s = gimbal_lock_keys();
    s.overlays.picked_vertex = 2;
    const Plan plan = plan_of(s, three_vertices());
    for (const ViewportPlan& vp : plan.viewports) {
        const auto drawn = over_everything(vp);
        ASSERT_EQ(drawn.size(), 2u) << "a dark halo, then the white cross";
        const MeshDraw& mesh = std::get<MeshDraw>(vp.draws.front());
        for (const GeometryDraw* g : drawn) {
            // In object space about vertex 2, drawn with the method's own stages.
            EXPECT_EQ(g->uniforms.object_to_world, mesh.uniforms.object_to_world);
            ASSERT_EQ(g->vertices.size(), 6u);
            for (int axis = 0; axis < 3; ++axis) {
                const float mid = 0.5f * (g->vertices[2 * std::size_t(axis)].position[axis] +
                                          g->vertices[2 * std::size_t(axis) + 1].position[axis]);
                EXPECT_NEAR(mid, (std::array<float, 3>{0.25f, 0.5f, -0.75f})[std::size_t(axis)],
                            1e-6);
            }
        }
        EXPECT_FLOAT_EQ(drawn[0]->uniforms.line[2], 3 * drawn[1]->uniforms.line[2]);
        EXPECT_EQ(drawn[1]->vertices[0].color[0], 1.0f);
    }
}

TEST(PickedVertexInThePlan, AVertexPastTheModelsIsRefusedNamingTheField) {
    Scenario s = gimbal_lock_keys();
    s.overlays.picked_vertex = 3;
    const auto shot = Shot::create(s, three_vertices());
    ASSERT_FALSE(shot);
    EXPECT_EQ(shot.error().message,
              "overlays.picked_vertex: 3 is past the model's vertices (3: 0 to 2)");
}

TEST(PlanMarksScenario, BothFieldsReadWriteAndOverrideAsTheFileSays) {
    Scenario s = gimbal_lock_keys();
    ASSERT_TRUE(apply_override(s, "overlays.gimbal_rings", "true"));
    ASSERT_TRUE(apply_override(s, "overlays.picked_vertex", "17"));
    EXPECT_TRUE(s.overlays.gimbal_rings);
    EXPECT_EQ(s.overlays.picked_vertex, 17);
    const auto back = parse_scenario(to_json(s), "round trip", "");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(*back, s);
    ASSERT_TRUE(apply_override(s, "overlays.picked_vertex", "null"));
    EXPECT_FALSE(s.overlays.picked_vertex);
    EXPECT_FALSE(apply_override(s, "overlays.picked_vertex", "-1"));
    EXPECT_FALSE(apply_override(s, "overlays.picked_vertex", "1.5"));
    EXPECT_FALSE(apply_override(s, "overlays.gimbal_rings", "yes"));
}

}  // namespace
}  // namespace attitude::scene
