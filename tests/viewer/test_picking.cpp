// The vertex under the mouse, through the pipeline.
#include <gtest/gtest.h>

#include <random>

#include "model/gltf_loader.hpp"
#include "scene/shot.hpp"
#include "unit/test_helpers.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

std::vector<Vec3> aircraft_vertices() {
    auto model = model::load_gltf(std::string(ATTITUDE_DATA_DIR) + "/aircraft.glb", {});
    EXPECT_TRUE(model) << (model ? "" : model.error().message);
    std::vector<Vec3> out;
    if (!model) return out;
    for (const auto& p : model->primitives)
        for (const auto& v : p.positions)
            out.push_back({double(v.x), double(v.y), double(v.z)});
    return out;
}

TEST(Picking, ThePredictedScreenPositionPicksThatVertex) {
    const std::vector<Vec3> vertices = aircraft_vertices();
    ASSERT_GT(vertices.size(), 100u);
    ViewerState state;
    state.set_frame_size(1500, 600);
    state.playback().set_t(0.4);
    const auto cells = state.viewport_cells();
    ASSERT_EQ(cells.size(), 5u);
    std::mt19937 rng(7);
    int checked = 0;
    for (const auto& cell : cells) {
        const Interpolated r =
            interpolate(cell.method, state.key(0), state.key(1), 0.4, state.options());
        const StageMatrices stages = scene::stage_matrices(
            scene::frame_spec(state.exported_scenario(), 0), cell.rect, r.matrix);
        for (int n = 0; n < 20; ++n) {
            const std::size_t i =
                std::uniform_int_distribution<std::size_t>(0, vertices.size() - 1)(rng);
            const PipelinePoint p =
                run_pipeline(stages, {cell.rect.width, cell.rect.height}, vertices[i]);
            if (!p.inside) continue;
            const double x = cell.rect.x + p.screen->x, y = cell.rect.y + p.screen->y;
            const auto picked = state.pick(vertices, {}, x, y);
            ASSERT_TRUE(picked);
            EXPECT_EQ(picked->method, cell.method);
            EXPECT_LE(picked->distance_px, 0.5);
            // Another vertex at the same spot (a seam, a mirrored face) can
            // win on depth; it is then at least as near the eye.
            if (picked->vertex != i) {
                EXPECT_LE(picked->point.screen->z, p.screen->z);
            } else {
                EXPECT_EQ(picked->point.object, vertices[i]);
            }
            EXPECT_TRUE(state.picked());
            ++checked;
        }
    }
    EXPECT_GT(checked, 50);
}

TEST(Picking, EverySpaceIsReported) {
    const std::vector<Vec3> vertices{{0.5, 0.25, -0.5}};
    Scenario s;
    s.keys.from = Orientation();
    s.keys.to = Orientation();
    const Rect rect{100, 0, 300, 200};
    const Mat3 rotation = to_matrix(AxisAngle{{0, 1, 0}, Degrees(30)});
    const StageMatrices stages = scene::stage_matrices(scene::frame_spec(s, 0), rect, rotation);
    const PipelinePoint expected = run_pipeline(stages, {300, 200}, vertices[0]);
    ASSERT_TRUE(expected.inside);
    const auto picked =
        pick_vertex(vertices, stages, rect, 100 + expected.screen->x + 3, expected.screen->y - 2);
    ASSERT_TRUE(picked);
    EXPECT_NEAR(picked->distance_px, std::sqrt(13.0), 1e-9);
    EXPECT_EQ(picked->point.world, expected.world);
    EXPECT_NEAR(length(picked->point.world - rotation * vertices[0]), 0, 1e-15);
    EXPECT_EQ(picked->point.eye, expected.eye);
    EXPECT_EQ(picked->point.clip, expected.clip);
    EXPECT_EQ(*picked->point.ndc, *expected.ndc);
}

TEST(Picking, NothingWithinReachPicksNothing) {
    const std::vector<Vec3> vertices{{0, 0, 0}, {0, 0, 40}};  // the second is behind the eye
    Scenario s;
    s.keys.from = Orientation();
    s.keys.to = Orientation();
    const Rect rect{0, 0, 400, 400};
    const StageMatrices stages =
        scene::stage_matrices(scene::frame_spec(s, 0), rect, Mat3::identity());
    const Vec3 centre = *run_pipeline(stages, {400, 400}, vertices[0]).screen;
    EXPECT_FALSE(pick_vertex(vertices, stages, rect, centre.x + 7, centre.y));
    EXPECT_TRUE(pick_vertex(vertices, stages, rect, centre.x + 5, centre.y));
    EXPECT_FALSE(pick_vertex(std::span<const Vec3>(vertices).subspan(1), stages, rect, centre.x,
                             centre.y, 1e9));
}

TEST(Picking, TheNearerOfTwoCoincidingVerticesWins) {
    Scenario s;
    s.keys.from = Orientation();
    s.keys.to = Orientation();
    const Vec3 eye = s.observer.eye;
    const std::vector<Vec3> vertices{0.5 * eye,
                                     0.25 * eye};  // on one line of sight; the first is nearer
    const Rect rect{0, 0, 400, 400};
    const StageMatrices stages =
        scene::stage_matrices(scene::frame_spec(s, 0), rect, Mat3::identity());
    const Vec3 at = *run_pipeline(stages, {400, 400}, vertices[1]).screen;
    const auto picked = pick_vertex(vertices, stages, rect, at.x, at.y);
    ASSERT_TRUE(picked);
    EXPECT_EQ(picked->vertex, 0u);
}

TEST(Picking, AClickOnAFaceFarFromItsCornersPicksTheFrontFacesNearestCorner) {
    Scenario s;
    s.keys.from = Orientation();
    s.keys.to = Orientation();
    const Rect rect{0, 0, 400, 400};
    const StageMatrices stages =
        scene::stage_matrices(scene::frame_spec(s, 0), rect, Mat3::identity());
    // Two big squares facing the eye, one nearer it than the other, both
    // around the origin's line of sight: corners 0-3 the near one's.
    const Vec3 eye = s.observer.eye;
    const Vec3 toward = (1.0 / length(eye)) * eye;
    const Vec3 side = unit_vector(cross(toward, Vec3{0, 1, 0})).value(), up = cross(side, toward);
    std::vector<Vec3> vertices;
    for (double along : {0.3, -0.3})
        for (const auto& [a, b] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
            vertices.push_back(along * toward + a * side + b * up);
    const std::vector<std::array<std::uint32_t, 3>> triangles = {
        {0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
    // A point a little off the centre of the squares, towards corner 2.
    const Vec3 target = 0.3 * toward + 0.3 * side + 0.3 * up;
    const Vec3 at = *run_pipeline(stages, {400, 400}, target).screen;
    // Without the faces nothing is within reach: the corners are far away on screen.
    EXPECT_FALSE(pick_vertex(vertices, stages, rect, at.x, at.y));
    const auto picked = pick_vertex(vertices, stages, rect, at.x, at.y, 6.0, triangles);
    ASSERT_TRUE(picked);
    EXPECT_EQ(picked->vertex, 2u) << "the near square's corner nearest the click";
    EXPECT_GT(picked->distance_px, 6.0);
    // With only the far square, its corner.
    const std::vector<std::array<std::uint32_t, 3>> far_only = {{4, 5, 6}, {4, 6, 7}};
    const auto far = pick_vertex(vertices, stages, rect, at.x, at.y, 6.0, far_only);
    ASSERT_TRUE(far);
    EXPECT_EQ(far->vertex, 6u);
    // Off every face: back to the nearest vertex within reach, here none.
    EXPECT_FALSE(pick_vertex(vertices, stages, rect, 1, 1, 6.0, triangles));
}

TEST(Picking, TheAircraftsFuselageIsPickableAnywhereItIsDrawn) {
    auto model = model::load_gltf(std::string(ATTITUDE_DATA_DIR) + "/aircraft.glb", {});
    ASSERT_TRUE(model);
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (const auto& p : model->primitives) {
        const auto base = static_cast<std::uint32_t>(vertices.size());
        for (const auto& v : p.positions)
            vertices.push_back({double(v.x), double(v.y), double(v.z)});
        for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3)
            triangles.push_back(
                {base + p.indices[i], base + p.indices[i + 1], base + p.indices[i + 2]});
    }
    Scenario s;
    s.keys.from = Orientation();
    s.keys.to = Orientation();
    const Rect rect{0, 0, 600, 600};
    const StageMatrices stages =
        scene::stage_matrices(scene::frame_spec(s, 0), rect, Mat3::identity());
    // The middle of every triangle that faces the eye: each is pickable,
    // and the vertex picked is a corner of a triangle under the mouse.
    int tried = 0, picked_count = 0;
    for (std::size_t k = 0; k < triangles.size(); k += 7) {
        const auto& t = triangles[k];
        const Vec3 centre = (1.0 / 3) * (vertices[t[0]] + vertices[t[1]] + vertices[t[2]]);
        const auto p = run_pipeline(stages, {600, 600}, centre);
        if (!p.screen) continue;
        ++tried;
        picked_count +=
            pick_vertex(vertices, stages, rect, p.screen->x, p.screen->y, 6.0, triangles)
                .has_value();
    }
    ASSERT_GT(tried, 20);
    EXPECT_EQ(picked_count, tried) << "a click on the drawn aircraft always picks a vertex";
}

}  // namespace
}  // namespace attitude::viewer
