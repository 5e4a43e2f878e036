// Tests of the glTF loader (src/model/gltf_loader.hpp) on the hand-made
// fixtures of tests/model/fixtures/, written by tests/model/make_fixtures.py,
// whose docstrings state the geometry that the expected numbers here come from.
//
//   GltfFeatures    one test per feature: what is drawn, numerically
//   GltfRefusals    one case per malformed or hostile file: the exact message
//   GltfFileGate    symbolic links, made at run time in a temporary copy
//   GltfDefects     loader defects these tests found (they fail until fixed)
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include "model/gltf_loader.hpp"

namespace {

using namespace attitude;
using namespace attitude::model;
namespace fs = std::filesystem;

const std::string kFixtures = ATTITUDE_MODEL_FIXTURES;

std::string fixture(const std::string& name) {
    return kFixtures + "/" + name;
}

// The error message of loading `path`, or a marker when it loads.
std::string load_error(const std::string& path, const LoadOptions& options = {}) {
    auto r = load_gltf(path, options);
    if (r) return "(loaded without an error)";
    return r.error().message;
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Loads or fails the test, naming the message.
#define ASSERT_LOADS(model, ...)                                        \
    auto model##_result = load_gltf(__VA_ARGS__);                       \
    ASSERT_TRUE(model##_result.ok()) << model##_result.error().message; \
    const Model& model = *model##_result

constexpr float kTol = 1e-5f;

::testing::AssertionResult near3(Vec3f actual, Vec3f expected, float tol = kTol) {
    if (std::fabs(actual.x - expected.x) <= tol && std::fabs(actual.y - expected.y) <= tol &&
        std::fabs(actual.z - expected.z) <= tol)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "(" << actual.x << ", " << actual.y << ", " << actual.z << ") is not (" << expected.x
           << ", " << expected.y << ", " << expected.z << ")";
}

template <std::size_t N>
::testing::AssertionResult near_n(const std::array<float, N>& actual,
                                  const std::array<float, N>& expected, float tol = kTol) {
    for (std::size_t i = 0; i < N; ++i)
        if (!(std::fabs(actual[i] - expected[i]) <= tol)) {
            auto f = ::testing::AssertionFailure() << "component " << i << ":";
            for (std::size_t k = 0; k < N; ++k)
                f << " " << actual[k] << "/" << expected[k];
            return f << " (actual/expected)";
        }
    return ::testing::AssertionSuccess();
}

void expect_positions(const Primitive& p, const std::vector<Vec3f>& expected,
                      const std::string& what) {
    ASSERT_EQ(p.positions.size(), expected.size()) << what;
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_TRUE(near3(p.positions[i], expected[i])) << what << " vertex " << i;
}

Vec3f cross3(Vec3f a, Vec3f b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
float dot3(Vec3f a, Vec3f b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
float length3(Vec3f a) {
    return std::sqrt(dot3(a, a));
}

// The geometric normal of triangle t from its winding (counter-clockwise front).
Vec3f face_normal(const Primitive& p, std::size_t t) {
    const Vec3f a = p.positions[p.indices[3 * t]], b = p.positions[p.indices[3 * t + 1]],
                c = p.positions[p.indices[3 * t + 2]];
    return cross3(b - a, c - a);
}

// Every normal unit length, and on the front side of every triangle using it.
void expect_normals_face_front(const Primitive& p, const std::string& what) {
    ASSERT_EQ(p.normals.size(), p.positions.size()) << what;
    for (std::size_t i = 0; i < p.normals.size(); ++i)
        EXPECT_NEAR(length3(p.normals[i]), 1.0f, kTol) << what << " normal " << i;
    for (std::size_t t = 0; t < p.indices.size() / 3; ++t)
        for (int k = 0; k < 3; ++k)
            EXPECT_GT(
                dot3(p.normals[p.indices[3 * t + static_cast<std::size_t>(k)]], face_normal(p, t)),
                0.0f)
                << what << " triangle " << t << " corner " << k
                << ": the normal faces away from the winding";
}

std::array<int, 4> pixel(const Texture& t, int x, int y) {
    const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(t.width) +
                            static_cast<std::size_t>(x)) *
                           4;
    return {t.rgba[at], t.rgba[at + 1], t.rgba[at + 2], t.rgba[at + 3]};
}

const std::vector<Vec3f> kQuad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<std::uint32_t> kQuadIndices = {0, 1, 2, 0, 2, 3};
const std::vector<Vec2f> kQuadUv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};

// textured.gltf, datauri.gltf and textured.glb draw the same quad.
void expect_textured_quad(const Model& m) {
    EXPECT_EQ(m.warnings, std::vector<std::string>{});
    EXPECT_EQ(m.scene, 0);
    EXPECT_EQ(m.node_count, 1);
    EXPECT_EQ(m.mesh_count, 1);
    ASSERT_EQ(m.primitives.size(), 1u);
    const Primitive& p = m.primitives[0];
    expect_positions(p, kQuad, "quad");
    EXPECT_EQ(p.indices, kQuadIndices);
    EXPECT_EQ(p.texcoords, kQuadUv);
    EXPECT_TRUE(p.colors.empty());
    EXPECT_EQ(p.material, 0);
    EXPECT_EQ(p.source, "meshes[0].primitives[0] under nodes[0]");
    expect_normals_face_front(p, "quad");
    ASSERT_EQ(m.materials.size(), 1u);
    const Material& mat = m.materials[0];
    EXPECT_EQ(mat.name, "checker");
    EXPECT_TRUE(near_n(mat.base_color, {1.0f, 0.5f, 0.25f, 1.0f}));
    EXPECT_EQ(mat.base_color_texture, 0);
    EXPECT_EQ(mat.base_color_texcoord, 0);
    EXPECT_TRUE(mat.double_sided);
    EXPECT_FALSE(mat.blend);
    ASSERT_EQ(m.textures.size(), 1u);
    EXPECT_EQ(m.vertex_count(), 4u);
    EXPECT_EQ(m.triangle_count(), 2u);
}

void expect_checker(const Texture& t) {
    EXPECT_EQ(t.name, "checker");
    ASSERT_EQ(t.width, 4);
    ASSERT_EQ(t.height, 2);
    ASSERT_EQ(t.rgba.size(), 4u * 2u * 4u);
    EXPECT_EQ(pixel(t, 0, 0), (std::array<int, 4>{255, 0, 0, 255}));
    EXPECT_EQ(pixel(t, 1, 0), (std::array<int, 4>{0, 255, 0, 255}));
    EXPECT_EQ(pixel(t, 3, 0), (std::array<int, 4>{255, 255, 255, 255}));
    EXPECT_EQ(pixel(t, 1, 1), (std::array<int, 4>{10, 20, 30, 255}));
    EXPECT_EQ(pixel(t, 2, 1), (std::array<int, 4>{255, 255, 0, 128}));
    EXPECT_EQ(pixel(t, 3, 1), (std::array<int, 4>{0, 0, 0, 0}));
    // The sampler: NEAREST magnification, CLAMP_TO_EDGE in s, MIRRORED_REPEAT in t.
    EXPECT_TRUE(t.nearest);
    EXPECT_FALSE(t.repeat_s);
    EXPECT_FALSE(t.mirror_s);
    EXPECT_FALSE(t.repeat_t);
    EXPECT_TRUE(t.mirror_t);
}

// ---- features -------------------------------------------------------------------

TEST(GltfFeatures, SeparateBinAndPngTexture) {
    ASSERT_LOADS(m, fixture("textured.gltf"));
    EXPECT_EQ(m.path, fixture("textured.gltf"));
    expect_textured_quad(m);
    expect_checker(m.textures[0]);
}

TEST(GltfFeatures, DataUris) {
    ASSERT_LOADS(m, fixture("datauri.gltf"));
    expect_textured_quad(m);
    expect_checker(m.textures[0]);
}

TEST(GltfFeatures, GlbWithImageInBufferView) {
    ASSERT_LOADS(m, fixture("textured.glb"));
    expect_textured_quad(m);
    // An RGB PNG, decoded to RGBA with opaque alpha.
    const Texture& t = m.textures[0];
    EXPECT_EQ(t.name, "small");
    ASSERT_EQ(t.width, 2);
    ASSERT_EQ(t.height, 2);
    EXPECT_EQ(pixel(t, 0, 0), (std::array<int, 4>{255, 0, 0, 255}));
    EXPECT_EQ(pixel(t, 1, 0), (std::array<int, 4>{0, 255, 0, 255}));
    EXPECT_EQ(pixel(t, 0, 1), (std::array<int, 4>{0, 0, 255, 255}));
    EXPECT_EQ(pixel(t, 1, 1), (std::array<int, 4>{40, 80, 120, 255}));
}

TEST(GltfFeatures, ImagesNotDecodedWhenNotAsked) {
    LoadOptions o;
    o.decode_images = false;
    ASSERT_LOADS(m, fixture("textured.gltf"), o);
    ASSERT_EQ(m.primitives.size(), 1u);
    EXPECT_EQ(m.vertex_count(), 4u);
}

TEST(GltfFeatures, FromMemoryWithDataUris) {
    const std::string bytes = read_bytes(fixture("datauri.gltf"));
    auto r = load_gltf_from_memory(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                   bytes.size(), "mem.gltf", "");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->path, "mem.gltf");
    expect_textured_quad(*r);
}

// hierarchy.gltf: nodes[0] T(10,0,0) R(z, 90) S(2) > nodes[1] matrix T(0,1,0) >
// nodes[2] T(0,0,3); both 1 and 2 draw T. World = (10,0,0) + 2 Rz(p + offsets),
// Rz(x, y, z) = (-y, x, z).
TEST(GltfFeatures, TrsAndMatrixHierarchyFlattened) {
    ASSERT_LOADS(m, fixture("hierarchy.gltf"));
    EXPECT_EQ(m.scene, 0);
    EXPECT_EQ(m.node_count, 3);
    EXPECT_EQ(m.mesh_count, 1);  // one mesh, drawn twice
    ASSERT_EQ(m.primitives.size(), 2u);
    EXPECT_EQ(m.primitives[0].source, "meshes[0].primitives[0] under nodes[1]");
    EXPECT_EQ(m.primitives[1].source, "meshes[0].primitives[0] under nodes[2]");
    expect_positions(m.primitives[0], {{8, 0, 0}, {8, 2, 0}, {6, 0, 0}}, "nodes[1]");
    expect_positions(m.primitives[1], {{8, 0, 6}, {8, 2, 6}, {6, 0, 6}}, "nodes[2]");
    for (const Primitive& p : m.primitives) {
        EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 1, 2}));
        for (const Vec3f& n : p.normals)
            EXPECT_TRUE(near3(n, {0, 0, 1}));
    }
    EXPECT_TRUE(near3({static_cast<float>(m.bounds.min.x), static_cast<float>(m.bounds.min.y),
                       static_cast<float>(m.bounds.min.z)},
                      {6, 0, 0}));
    EXPECT_TRUE(near3({static_cast<float>(m.bounds.max.x), static_cast<float>(m.bounds.max.y),
                       static_cast<float>(m.bounds.max.z)},
                      {8, 2, 6}));
}

TEST(GltfFeatures, SecondScene) {
    LoadOptions o;
    o.scene = 1;
    ASSERT_LOADS(m, fixture("hierarchy.gltf"), o);
    EXPECT_EQ(m.scene, 1);
    EXPECT_EQ(m.node_count, 1);
    ASSERT_EQ(m.primitives.size(), 1u);
    EXPECT_EQ(m.primitives[0].source, "meshes[0].primitives[0] under nodes[3]");
    // matrix: x scaled by 3, then translated by (0, 0, -5)
    expect_positions(m.primitives[0], {{0, 0, -5}, {3, 0, -5}, {0, 1, -5}}, "nodes[3]");
}

TEST(GltfFeatures, SceneThatDoesNotExist) {
    LoadOptions o;
    o.scene = 9;
    EXPECT_EQ(load_error(fixture("hierarchy.gltf"), o),
              fixture("hierarchy.gltf") + ": scene: 9 does not exist (the file has 2 scenes)");
}

TEST(GltfFeatures, IndexTypesAndNonIndexed) {
    ASSERT_LOADS(m, fixture("indices.gltf"));
    ASSERT_EQ(m.primitives.size(), 4u);
    const std::vector<std::vector<std::uint32_t>> expected = {{0, 1, 2, 0, 2, 3},   // u8
                                                              {1, 2, 3, 1, 3, 0},   // u16
                                                              {2, 3, 0, 2, 0, 1},   // u32
                                                              {0, 1, 2, 3, 4, 5}};  // non-indexed
    for (std::size_t i = 0; i < 3; ++i) {
        expect_positions(m.primitives[i], kQuad, "primitive " + std::to_string(i));
        EXPECT_EQ(m.primitives[i].indices, expected[i]) << "primitive " << i;
        expect_normals_face_front(m.primitives[i], "primitive " + std::to_string(i));
    }
    expect_positions(m.primitives[3], {kQuad[0], kQuad[1], kQuad[2], kQuad[0], kQuad[2], kQuad[3]},
                     "non-indexed");
    EXPECT_EQ(m.primitives[3].indices, expected[3]);
    EXPECT_EQ(m.vertex_count(), 18u);
    EXPECT_EQ(m.triangle_count(), 8u);
}

// Specification 3.7.2.1: strip triangle i is (v_i, v_{i+1+i%2}, v_{i+2-i%2}),
// fan triangle i is (v_{i+1}, v_{i+2}, v_0).
TEST(GltfFeatures, TriangleStripAndFan) {
    ASSERT_LOADS(m, fixture("strip_fan.gltf"));
    ASSERT_EQ(m.primitives.size(), 2u);
    const Primitive& strip = m.primitives[0];
    expect_positions(strip, {{0, 1, 0}, {0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {2, 1, 0}}, "strip");
    EXPECT_EQ(strip.indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
    // The fan's vertices are stored shuffled; indices [1, 3, 4, 0, 2] restore fan order.
    const Primitive& fan = m.primitives[1];
    expect_positions(fan, {{0, 1, 0}, {0, 0, 0}, {-1, 1, 0}, {1, 0, 0}, {1, 1, 0}}, "fan");
    EXPECT_EQ(fan.indices, (std::vector<std::uint32_t>{3, 4, 1, 4, 0, 1, 0, 2, 1}));
    for (const Primitive* p : {&strip, &fan}) {
        ASSERT_EQ(p->indices.size(), 9u);
        for (std::size_t t = 0; t < 3; ++t)
            EXPECT_GT(face_normal(*p, t).z, 0.0f)
                << p->source << " triangle " << t << " is not counter-clockwise from +z";
        expect_normals_face_front(*p, p->source);
    }
    EXPECT_EQ(m.warnings, std::vector<std::string>{});
}

TEST(GltfFeatures, PointsAndLinesSkippedWithWarnings) {
    ASSERT_LOADS(m, fixture("points_lines.gltf"));
    ASSERT_EQ(m.primitives.size(), 1u);
    EXPECT_EQ(m.primitives[0].source, "meshes[0].primitives[0] under nodes[0]");
    EXPECT_EQ(m.warnings, (std::vector<std::string>{
                              "meshes[0].primitives[1]: mode 0 (points or lines) is not drawn",
                              "meshes[0].primitives[2]: mode 1 (points or lines) is not drawn",
                              "meshes[0].primitives[3]: mode 2 (points or lines) is not drawn",
                              "meshes[0].primitives[4]: mode 3 (points or lines) is not drawn"}));
}

TEST(GltfFeatures, InterleavedWithByteStride) {
    ASSERT_LOADS(m, fixture("interleaved.gltf"));
    ASSERT_EQ(m.primitives.size(), 1u);
    const Primitive& p = m.primitives[0];
    expect_positions(p, kQuad, "interleaved");
    EXPECT_EQ(p.indices, kQuadIndices);
    const std::vector<Vec3f> normals = {
        {0, 0, 1}, {0, 0.6f, 0.8f}, {0.6f, 0, 0.8f}, {0, -0.6f, 0.8f}};
    const std::vector<Vec4f> colors = {
        {1, 0, 0, 1}, {0, 1, 0, 0.5f}, {0, 0, 1, 0.25f}, {1, 1, 1, 0}};
    ASSERT_EQ(p.normals.size(), 4u);
    ASSERT_EQ(p.colors.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_TRUE(near3(p.normals[i], normals[i])) << "vertex " << i;
        EXPECT_TRUE(near_n(p.colors[i], colors[i])) << "vertex " << i;
    }
}

TEST(GltfFeatures, SparseAccessors) {
    ASSERT_LOADS(m, fixture("sparse.gltf"));
    ASSERT_EQ(m.primitives.size(), 2u);
    // On a bufferView: vertices 1 and 3 replaced.
    expect_positions(m.primitives[0], {{0, 0, 0}, {5, 0, 0}, {1, 1, 0}, {5, 5, 0}},
                     "sparse over a bufferView");
    EXPECT_EQ(m.primitives[0].indices, kQuadIndices);
    // Without a bufferView: zeros, then vertices 1 and 2 set; the node moves z by 1.
    expect_positions(m.primitives[1], {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, "sparse over zeros");
}

TEST(GltfFeatures, QuantizedAndNormalizedIntegers) {
    ASSERT_LOADS(m, fixture("quantized.gltf"));
    EXPECT_EQ(m.warnings, std::vector<std::string>{});
    ASSERT_EQ(m.primitives.size(), 2u);
    const Primitive& a = m.primitives[0];
    // Plain SHORT positions 0 and 100 under a node scale of 0.01.
    expect_positions(a, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "SHORT positions");
    for (const Vec3f& n : a.normals)
        EXPECT_TRUE(near3(n, {0, 0, 1}));  // normalised BYTE 127
    ASSERT_EQ(a.texcoords.size(), 3u);     // normalised USHORT
    EXPECT_TRUE(near_n(a.texcoords[0], {0, 0}));
    EXPECT_TRUE(near_n(a.texcoords[1], {1, 0}));
    EXPECT_TRUE(near_n(a.texcoords[2], {0, 1}));
    ASSERT_EQ(a.colors.size(), 3u);  // normalised UBYTE RGBA
    EXPECT_TRUE(near_n(a.colors[0], {1, 0, 0, 1}));
    EXPECT_TRUE(near_n(a.colors[1], {0, 1, 0, 1}));
    EXPECT_TRUE(near_n(a.colors[2], {0, 0, 1, 0.2f}));
    const Primitive& b = m.primitives[1];
    // Normalised BYTE positions: -128 clamps to -1 (specification 3.11).
    expect_positions(b, {{-1, 0, 1}, {1, 0, 1}, {0, 1, 1}}, "normalised BYTE positions");
    for (const Vec3f& n : b.normals)
        EXPECT_TRUE(near3(n, {0, 0, 1}));  // normalised SHORT 32767
    ASSERT_EQ(b.texcoords.size(), 3u);     // plain UBYTE
    EXPECT_TRUE(near_n(b.texcoords[1], {1, 0}));
    EXPECT_TRUE(near_n(b.texcoords[2], {0, 1}));
}

TEST(GltfFeatures, FlatNormalsComputedWhenAbsent) {
    ASSERT_LOADS(m, fixture("normals.gltf"));
    ASSERT_EQ(m.primitives.size(), 2u);
    const Primitive& flat = m.primitives[0];
    // A vertex per corner, so that each triangle has its own normal.
    ASSERT_EQ(flat.positions.size(), 9u);
    EXPECT_EQ(flat.indices, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
    const Vec3f expected[] = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}};
    for (std::size_t v = 0; v < 9; ++v)
        EXPECT_TRUE(near3(flat.normals[v], expected[v / 3])) << "corner " << v;
    expect_normals_face_front(flat, "flat");
    expect_positions(flat,
                     {{0, 0, 0},
                      {5, 0, 0},
                      {0, 5, 0},
                      {0, 0, 0},
                      {0, 0, 5},
                      {5, 0, 0},
                      {0, 0, 0},
                      {0, 5, 0},
                      {0, 0, 5}},
                     "flat");
}

TEST(GltfFeatures, GivenNormalsKeptAndMadeUnit) {
    ASSERT_LOADS(m, fixture("normals.gltf"));
    ASSERT_EQ(m.primitives.size(), 2u);
    const Primitive& given = m.primitives[1];
    ASSERT_EQ(given.positions.size(), 3u);  // indexed, not split per corner
    EXPECT_EQ(given.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    for (const Vec3f& n : given.normals)
        EXPECT_TRUE(near3(n, {0, 0, 1}));  // (0, 0, 2) in the file
    expect_normals_face_front(given, "given");
}

TEST(GltfFeatures, VertexColors) {
    ASSERT_LOADS(m, fixture("colors.gltf"));
    ASSERT_EQ(m.primitives.size(), 5u);
    const std::vector<std::vector<Vec4f>> expected = {
        {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}},         // float RGB: alpha 1
        {{1, 0, 0, 0.5f}, {0, 1, 0, 0.25f}, {0, 0, 1, 1}},  // float RGBA
        {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}},         // normalised UBYTE RGB
        {{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 0.2f}},      // normalised UBYTE RGBA (51 / 255)
        {{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 1}}};        // normalised USHORT RGBA
    for (std::size_t i = 0; i < 5; ++i) {
        ASSERT_EQ(m.primitives[i].colors.size(), 3u) << "primitive " << i;
        for (std::size_t v = 0; v < 3; ++v)
            EXPECT_TRUE(near_n(m.primitives[i].colors[v], expected[i][v]))
                << "primitive " << i << " vertex " << v;
    }
}

// nodes[0] scale (-1, 1, 1) on T without normals: the winding is flipped so
// that the triangle stays counter-clockwise seen from +z, its normal +z.
TEST(GltfFeatures, MirroredNodeFlipsWinding) {
    ASSERT_LOADS(m, fixture("mirrored.gltf"));
    ASSERT_EQ(m.primitives.size(), 3u);
    const Primitive& p = m.primitives[0];
    EXPECT_EQ(p.source, "meshes[0].primitives[0] under nodes[0]");
    ASSERT_EQ(p.indices.size(), 3u);
    // T's corners mirrored, (0,0,0) (-1,0,0) (0,1,0), drawn in the order a, c, b.
    const std::vector<Vec3f> corners = {p.positions[p.indices[0]], p.positions[p.indices[1]],
                                        p.positions[p.indices[2]]};
    EXPECT_TRUE(near3(corners[0], {0, 0, 0}));
    EXPECT_TRUE(near3(corners[1], {0, 1, 0}));
    EXPECT_TRUE(near3(corners[2], {-1, 0, 0}));
    EXPECT_GT(face_normal(p, 0).z, 0.0f);
    for (const Vec3f& n : p.normals)
        EXPECT_TRUE(near3(n, {0, 0, 1}));
    expect_normals_face_front(p, "mirrored, flat normals");
}

TEST(GltfFeatures, MirroredNodeFlipsWindingOfIndexedPrimitive) {
    ASSERT_LOADS(m, fixture("mirrored.gltf"));
    ASSERT_EQ(m.primitives.size(), 3u);
    const Primitive& p = m.primitives[1];
    EXPECT_EQ(p.source, "meshes[1].primitives[0] under nodes[1]");
    expect_positions(p, {{0, 0, 1}, {-1, 0, 1}, {0, 1, 1}}, "mirrored");
    EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 2, 1}));
    EXPECT_GT(face_normal(p, 0).z, 0.0f);
}

// Scale (-1, -1, 1) is a rotation by 180 degrees: no mirror, no flip.
TEST(GltfFeatures, TwoNegativeScalesDoNotFlip) {
    ASSERT_LOADS(m, fixture("mirrored.gltf"));
    ASSERT_EQ(m.primitives.size(), 3u);
    const Primitive& p = m.primitives[2];
    expect_positions(p, {{0, 0, 2}, {-1, 0, 2}, {0, -1, 2}}, "rotated");
    EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    for (const Vec3f& n : p.normals)
        EXPECT_TRUE(near3(n, {0, 0, 1}));
    expect_normals_face_front(p, "rotated");
}

TEST(GltfFeatures, GlbAndGltfAgree) {
    ASSERT_LOADS(a, fixture("mirrored.gltf"));
    ASSERT_LOADS(b, fixture("mirrored.glb"));
    ASSERT_EQ(a.primitives.size(), b.primitives.size());
    for (std::size_t i = 0; i < a.primitives.size(); ++i) {
        EXPECT_EQ(a.primitives[i].positions, b.primitives[i].positions);
        EXPECT_EQ(a.primitives[i].normals, b.primitives[i].normals);
        EXPECT_EQ(a.primitives[i].indices, b.primitives[i].indices);
    }
}

TEST(GltfFeatures, BoundsAsAuthored) {
    ASSERT_LOADS(m, fixture("bounds.gltf"));
    EXPECT_EQ(m.authored_bounds.min, (Vec3{2, 3, 4}));
    EXPECT_EQ(m.authored_bounds.max, (Vec3{6, 5, 5}));
    EXPECT_EQ(m.bounds.min, m.authored_bounds.min);
    EXPECT_EQ(m.bounds.max, m.authored_bounds.max);
}

// Centre (4, 4, 4.5), largest side 4: scaled by 0.5 about the centre.
TEST(GltfFeatures, FitIntoUnitCubeCentred) {
    LoadOptions o;
    o.placement = ModelPlacement::Fit;
    ASSERT_LOADS(m, fixture("bounds.gltf"), o);
    EXPECT_EQ(m.authored_bounds.min, (Vec3{2, 3, 4}));
    EXPECT_EQ(m.authored_bounds.max, (Vec3{6, 5, 5}));
    const Vec3 lo = m.bounds.min, hi = m.bounds.max;
    EXPECT_NEAR(lo.x, -1.0, 1e-12);
    EXPECT_NEAR(lo.y, -0.5, 1e-12);
    EXPECT_NEAR(lo.z, -0.25, 1e-12);
    EXPECT_NEAR(hi.x, 1.0, 1e-12);
    EXPECT_NEAR(hi.y, 0.5, 1e-12);
    EXPECT_NEAR(hi.z, 0.25, 1e-12);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(m.bounds.centre()[k], 0.0, 1e-12) << "axis " << k;
    float extreme = 0;
    for (const Primitive& p : m.primitives)
        for (const Vec3f& v : p.positions)
            for (int k = 0; k < 3; ++k) {
                EXPECT_LE(std::fabs(v[k]), 1.0f) << "axis " << k;
                extreme = std::max(extreme, std::fabs(v[k]));
            }
    EXPECT_FLOAT_EQ(extreme, 1.0f);
    ASSERT_EQ(m.primitives.size(), 1u);
    expect_positions(m.primitives[0],
                     {{-1, -0.5f, -0.25f},
                      {1, -0.5f, -0.25f},
                      {1, 0.5f, 0.25f},
                      {-1, -0.5f, -0.25f},
                      {1, 0.5f, 0.25f},
                      {-1, 0.5f, 0.25f}},
                     "fitted");
}

TEST(GltfFeatures, LimitsFromText) {
    LoaderLimits l;
    ASSERT_TRUE(set_limit(l, "vertices=2").ok());
    EXPECT_EQ(l.max_vertices, 2u);
    ASSERT_TRUE(set_limit(l, "json_depth=10").ok());
    EXPECT_EQ(l.max_json_depth, 10u);
    auto unknown = set_limit(l, "bogus=1");
    ASSERT_FALSE(unknown.ok());
    EXPECT_EQ(unknown.error().message,
              "'bogus': unknown limit (file_bytes buffer_bytes total_bytes vertices indices "
              "image_pixels image_side "
              "json_depth node_depth instances animation_keys)");
    auto negative = set_limit(l, "vertices=-1");
    ASSERT_FALSE(negative.ok());
    EXPECT_EQ(negative.error().message, "'vertices=-1': the value must be a whole number");
    auto no_value = set_limit(l, "vertices");
    ASSERT_FALSE(no_value.ok());
    EXPECT_EQ(no_value.error().message, "'vertices': expected NAME=VALUE");
}

// ---- refusals: one per failure mode, the whole message ---------------------------

struct Refusal {
    const char* file;                // under fixtures/bad/
    std::string message;             // after "<path>: "
    std::uint64_t max_vertices = 0;  // 0: the default
};

void PrintTo(const Refusal& r, std::ostream* os) {
    *os << r.file;
}

// A gtest name from a file name: "node_cycle.gltf" -> "node_cycle_gltf".
std::string test_name(const char* file) {
    std::string name;
    for (const char* c = file; *c; ++c)
        name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
    return name;
}

const std::string kPos = "meshes[0].primitives[0].attributes.POSITION (accessors[0])";

const Refusal kRefusals[] = {
    // [1] files
    {"traversal_buffer.gltf", "buffers[0].uri '../textured.bin': leaves the model's folder"},
    {"traversal_buffer_encoded.gltf",
     "buffers[0].uri '%2e%2e/textured.bin': leaves the model's folder"},
    {"traversal_image.gltf", "images[0].uri '../checker.png': leaves the model's folder"},
    {"traversal_image_encoded.gltf",
     "images[0].uri '%2e%2e/checker.png': leaves the model's folder"},
    {"absolute.gltf", "buffers[0].uri '/etc/passwd': absolute paths are refused"},
    {"directory.gltf", "buffers[0].uri 'subdir': is a directory, not a file"},
    {"missing_file.gltf", "buffers[0].uri 'missing.bin': the file does not exist"},
    // [2] the GLB container
    {"truncated.glb", "GLB: the header says 1452 bytes, the file has 1352"},
    {"truncated_header.glb", "GLB: the file is 12 bytes, too short for a GLB header"},
    {"json_chunk_too_long.glb", "GLB: the JSON chunk's length 1452 runs past the end of the file"},
    {"bin_chunk_too_long.glb", "GLB: the BIN chunk's length 1452 runs past the end of the file"},
    {"version.glb", "GLB: version 1 (only 2 is glTF 2.0)"},
    // [3] JSON, buffers and ranges
    {"base64.gltf", "buffers[0].uri: the data URI is not valid base64 (character '!' at offset 4)"},
    {"datauri_length.gltf", "buffers[0].uri: the data URI holds 36 bytes, byteLength says 40"},
    {"view_past_buffer.gltf",
     "bufferViews[0]: bytes 0 to 48 run past the end of buffers[0] (36 bytes)"},
    {"missing_buffer.gltf", "bufferViews[0].buffer: 3 is not a buffer (the file has 1)"},
    {"stride_not_multiple.gltf", "bufferViews[0].byteStride: 6 is not a multiple of 4 in [4, 252]"},
    {"stride_too_large.gltf", "bufferViews[0].byteStride: 256 is not a multiple of 4 in [4, 252]"},
    {"stride_too_small.gltf", kPos + ": byteStride 8 is less than the element size 12"},
    {"stride_overrun.gltf", kPos + ": reads 8 bytes past the end of bufferViews[0]"},
    {"accessor_past_view.gltf", kPos + ": reads 12 bytes past the end of bufferViews[0]"},
    {"huge_count.gltf", "meshes: the scene needs more than 16000000 vertices (vertices)"},
    {"count_out_of_range.gltf", "accessors[0].count: 4294967299 is out of range"},
    {"index_out_of_range.gltf",
     "meshes[0].primitives[0].indices (accessors[1]): index 7 at position 2 is out of range (the "
     "primitive has 3 vertices)"},
    {"nan_position.gltf", kPos + ": holds a NaN or infinite value"},
    {"infinite_normal.gltf",
     "meshes[0].primitives[0].attributes.NORMAL (accessors[1]): holds a NaN or infinite value"},
    // structure
    {"node_cycle.gltf", "nodes[0]: is its own ancestor (the node hierarchy has a cycle)"},
    {"two_parents.gltf", "nodes[2]: has two parents, nodes[0] and nodes[1]"},
    {"own_child.gltf", "nodes[0]: is its own child"},
    {"node_depth.gltf", "nodes[256]: nested more than 256 deep (node_depth)"},
    {"deep_json.gltf",
     "extras[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]"
     "[0]"
     "[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]"
     "[0][0][0][0]: nested more than 64 levels deep (json_depth)"},
    {"required_extension.gltf",
     "extensionsRequired: 'KHR_draco_mesh_compression' is not supported"},
    {"invalid_json.gltf", "not valid JSON"},
    {"empty.gltf", "the file is empty"},
    // a limit
    {"limit_vertices.gltf", "meshes: the scene needs more than 2 vertices (vertices)", 2},
};

class GltfRefusals : public ::testing::TestWithParam<Refusal> {};

TEST_P(GltfRefusals, ExactMessage) {
    const Refusal& r = GetParam();
    const std::string path = fixture(std::string("bad/") + r.file);
    LoadOptions o;
    if (r.max_vertices) o.limits.max_vertices = r.max_vertices;
    EXPECT_EQ(load_error(path, o), path + ": " + r.message);
}

INSTANTIATE_TEST_SUITE_P(Bad, GltfRefusals, ::testing::ValuesIn(kRefusals),
                         [](const ::testing::TestParamInfo<Refusal>& param) {
                             return test_name(param.param.file);
                         });

TEST(GltfRefusalsOther, ModelFileMissing) {
    EXPECT_EQ(load_error(fixture("no-such-model.gltf")),
              fixture("no-such-model.gltf") + ": No such file or directory");
}

TEST(GltfRefusalsOther, ModelFileOverTheLimit) {
    LoadOptions o;
    o.limits.max_file_bytes = 100;
    EXPECT_EQ(
        load_error(fixture("textured.gltf"), o),
        fixture("textured.gltf") + ": is 1753 bytes, over the limit of 100 bytes (file_bytes)");
}

// A .glb that does not start with the GLB magic is read as JSON too (a
// glTF saved under the other extension loads), and when that fails the
// message says what a GLB starts with; the extension is matched in any case.
TEST(GltfRefusalsOther, AGlbWithoutItsMagicSaysWhatAGlbStartsWith) {
    const std::string garbage = "PK\x03\x04 not a model";
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(garbage.data());
    for (const char* name : {"plane.glb", "PLANE.GLB"}) {
        auto r = load_gltf_from_memory(bytes, garbage.size(), name, "");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(
            r.error().message,
            std::string(name) +
                ": not a GLB (it does not start with the bytes 'glTF') and not glTF JSON either");
    }
    auto r = load_gltf_from_memory(bytes, garbage.size(), "plane.gltf", "");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "plane.gltf: not valid JSON");
}

TEST(GltfRefusalsOther, FromMemoryRefusesExternalFiles) {
    const std::string bytes = read_bytes(fixture("textured.gltf"));
    auto r = load_gltf_from_memory(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                   bytes.size(), "fuzz.gltf", "");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message,
              "fuzz.gltf: buffers[0].uri 'textured.bin': external files are not allowed here");
}

// ---- the file gate and symbolic links --------------------------------------------

// A fresh folder under the system's temporary folder, removed afterwards.
class GltfFileGate : public ::testing::Test {
  protected:
    void SetUp() override {
        std::string pattern = (fs::temp_directory_path() / "attitude-model-test-XXXXXX").string();
        ASSERT_NE(mkdtemp(pattern.data()), nullptr);
        root_ = pattern;
        model_ = root_ / "model";
        outside_ = root_ / "outside";
        fs::create_directories(model_);
        fs::create_directories(outside_);
        for (const char* f : {"textured.gltf", "textured.bin", "checker.png"}) {
            fs::copy_file(fixture(f), model_ / f);
            fs::copy_file(fixture(f), outside_ / f);
        }
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(root_, ec);
    }
    // Replaces model/<name> with a symbolic link to `target`.
    void link(const std::string& name, const fs::path& target) {
        fs::remove(model_ / name);
        fs::create_symlink(target, model_ / name);
    }
    std::string gltf() const { return (model_ / "textured.gltf").string(); }
    fs::path root_, model_, outside_;
};

TEST_F(GltfFileGate, CopyLoads) {
    ASSERT_LOADS(m, gltf());
    expect_textured_quad(m);
}

TEST_F(GltfFileGate, BufferSymlinkOutside) {
    link("textured.bin", outside_ / "textured.bin");
    EXPECT_EQ(load_error(gltf()), gltf() +
                                      ": buffers[0].uri 'textured.bin': resolves outside the "
                                      "model's folder (through a symbolic link)");
}

TEST_F(GltfFileGate, RelativeBufferSymlinkOutside) {
    link("textured.bin", "../outside/textured.bin");
    EXPECT_EQ(load_error(gltf()), gltf() +
                                      ": buffers[0].uri 'textured.bin': resolves outside the "
                                      "model's folder (through a symbolic link)");
}

TEST_F(GltfFileGate, ImageSymlinkOutside) {
    link("checker.png", outside_ / "checker.png");
    EXPECT_EQ(load_error(gltf()), gltf() +
                                      ": images[0].uri 'checker.png': resolves outside the model's "
                                      "folder (through a symbolic link)");
}

TEST_F(GltfFileGate, FolderSymlinkOutside) {
    // "data/textured.bin" where model/data is a link to ../outside.
    fs::create_directory_symlink(outside_, model_ / "data");
    std::string text = read_bytes(gltf());
    const std::string from = "\"uri\": \"textured.bin\"", to = "\"uri\": \"data/textured.bin\"";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), to);
    std::ofstream(gltf(), std::ios::binary) << text;
    EXPECT_EQ(load_error(gltf()),
              gltf() +
                  ": buffers[0].uri 'data/textured.bin': resolves outside the model's folder "
                  "(through a symbolic link)");
}

TEST_F(GltfFileGate, SymlinkInsideLoads) {
    fs::create_directories(model_ / "store");
    fs::rename(model_ / "textured.bin", model_ / "store" / "real.bin");
    link("textured.bin", "store/real.bin");
    ASSERT_LOADS(m, gltf());
    expect_textured_quad(m);
}

TEST_F(GltfFileGate, ModelThroughSymlinkedFolderLoads) {
    // The model's own folder reached through a link: its files are still inside.
    fs::create_directory_symlink(model_, root_ / "alias");
    ASSERT_LOADS(m, (root_ / "alias" / "textured.gltf").string());
    expect_textured_quad(m);
}

// ---- defects found by these tests ------------------------------------------------
//
// Each states the behaviour the loader should have; they fail until the loader
// is fixed (none crashes, so none is skipped).

// A mirroring node with the file's own normals: the winding is flipped (right),
// but the normals go through the cofactor matrix, det(M) M^-T, whose sign is
// wrong when det(M) < 0, so every normal points into the surface.
// gltf_loader.cpp, extract(): `const Mat3 normal_matrix = cofactor(linear);`
// needs the sign of the determinant (or the flip applied to the normal).
TEST(GltfDefects, MirroredNodeKeepsGivenNormalsFacingOut) {
    ASSERT_LOADS(m, fixture("mirrored.gltf"));
    ASSERT_EQ(m.primitives.size(), 3u);
    const Primitive& p = m.primitives[1];  // scale (-1, 1, 1), NORMAL +z
    for (const Vec3f& n : p.normals)
        EXPECT_TRUE(near3(n, {0, 0, 1})) << "a mirror in x keeps +z normals +z";
    expect_normals_face_front(p, "mirrored, given normals");
}

// "./textured.bin" is a relative uri inside the folder; the precheck accepts
// it, but tinygltf looks it up as "<folder>/./textured.bin", which fs_exists()
// turns into "./textured.bin" and then refuses as tinygltf's second search path
// (gltf_loader.cpp, fs_exists(): `if (rel.rfind("./", 0) == 0) return false;`).
// The message is tinygltf's "File not found : ./textured.bin".
TEST(GltfDefects, DotSlashUriLoads) {
    ASSERT_LOADS(m, fixture("dot_slash.gltf"));
    expect_textured_quad(m);
}

// An accessor with "bufferView": -5 is read as if it had none (all zeros) and
// draws a degenerate triangle; the loader's message for a bufferView index
// that is not a bufferView applies. gltf_loader.cpp, Extractor::floats():
// `if (a.bufferView >= 0)` treats every negative index as absent.
TEST(GltfDefects, NegativeBufferViewIsRefused) {
    const std::string path = fixture("defects/negative_buffer_view.gltf");
    EXPECT_EQ(load_error(path), path + ": " + kPos + ": bufferView -5 does not exist");
}

// Messages that come from tinygltf (or from a check that does not know the
// case) do not follow "<file>: <glTF element>: <problem>".
struct Unclear {
    const char* file;     // under fixtures/defects/
    const char* element;  // what the message should name after "<path>: "
    const char* mention;  // a word the problem should use, or ""
};

void PrintTo(const Unclear& u, std::ostream* os) {
    *os << u.file;
}

class GltfDefectsMessages : public ::testing::TestWithParam<Unclear> {};

TEST_P(GltfDefectsMessages, NameTheElement) {
    const Unclear& u = GetParam();
    const std::string path = fixture(std::string("defects/") + u.file);
    const std::string message = load_error(path);
    const std::string prefix = path + ": " + u.element;
    EXPECT_EQ(message.rfind(prefix, 0), 0u)
        << "message: " << message << "\nexpected to start with: " << prefix;
    EXPECT_NE(message.find(u.mention), std::string::npos)
        << "message: " << message << "\nexpected to mention: " << u.mention;
}

INSTANTIATE_TEST_SUITE_P(
    Defects, GltfDefectsMessages,
    ::testing::Values(
        // tinygltf: "'count' property is not a positive integer."
        Unclear{"count_not_integer.gltf", "accessors[0].count", ""},
        // tinygltf: "'type' property is missing in `Accessor'."
        Unclear{"accessor_without_type.gltf", "accessors[0]", "type"},
        // tinygltf: "Only one of `bufferView` or `uri` should be defined, ..."
        Unclear{"image_uri_and_buffer_view.gltf", "images[0]", ""},
        // tinygltf: "BIN Chunk end does not aligned to a 4-byte boundary."
        Unclear{"bin_chunk_unaligned.glb", "GLB: ", "BIN chunk"},
        // loader: "buffers[0]: refers to the GLB's BIN chunk, which is missing"; the
        // BIN chunk is there, after a JSON chunk whose length is not a multiple of 4
        Unclear{"json_chunk_unpadded.glb", "GLB: ", "JSON chunk"},
        // loader: "...: has 0 components per element, expected 3"
        Unclear{"accessor_mat4.gltf", "meshes[0].primitives[0].attributes.POSITION (accessors[0])",
                "MAT4"}),
    [](const ::testing::TestParamInfo<Unclear>& param) { return test_name(param.param.file); });

// A PNG whose first IDAT chunk is empty reached stb_image, which copied it
// into a buffer it had not made yet (memcpy to null, stbi__getn: UBSan's
// first finding, by the fuzzer). The loader now refuses such an image
// itself, before stb_image sees it, and draws without it; under the
// sanitizers (tools/check-sanitizers.sh runs this label) any return of the
// fault aborts the test.
TEST(GltfDefects, APngWithAnEmptyFirstIdatIsDrawnWithoutAndNamed) {
    ASSERT_LOADS(m, fixture("defects/png_empty_first_idat.gltf"));
    EXPECT_EQ(
        m.warnings,
        (std::vector<std::string>{
            "images[0]: a PNG whose first IDAT chunk is empty; drawn without it",
            "materials[0]: its base colour texture has no decodable image; drawn without it"}));
}

// The fuzzer's input itself (tests/fuzz/found/gltf_loader/, kept beside the seeds): the
// mutated textured fixture stops at its broken indices, as the release
// build always said, and no longer passes through the fault on the way.
TEST(GltfDefects, TheFuzzersStbInputEndsAtItsIndices) {
    const std::string path = kFixtures + "/../../fuzz/found/gltf_loader/loader-ubsan-stb-getn.glb";
    EXPECT_EQ(load_error(path),
              path +
                  ": meshes[0].primitives[0].indices (accessors[3]): index 16256 at position 3 is "
                  "out of range (the primitive has 4 vertices)");
}

// An empty BIN chunk is allowed (the specification says it SHOULD be omitted,
// not that it must); tinygltf refuses it with "Insufficient storage space for
// Chunk1(BIN data). ... but got 4." Either load it or refuse it in our words.
TEST(GltfDefects, EmptyBinChunkLoadsOrIsNamed) {
    const std::string path = fixture("defects/empty_bin_chunk.glb");
    auto r = load_gltf(path);
    if (!r) {
        EXPECT_EQ(r.error().message.rfind(path + ": GLB: ", 0), 0u) << r.error().message;
    }
}

}  // namespace

// ---- animations (glTF 2.0, 3.11): the rotation channels, checked ------------

namespace {
std::array<double, 4> about_z(double degrees) {  // [w, x, y, z]
    const double h = degrees * std::numbers::pi / 360.0;
    return {std::cos(h), 0.0, 0.0, std::sin(h)};
}
void expect_quats(const std::vector<std::array<double, 4>>& got,
                  const std::vector<std::array<double, 4>>& want, double tol) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i)
        for (std::size_t c = 0; c < 4; ++c)
            EXPECT_NEAR(got[i][c], want[i][c], tol) << "key " << i << " component " << c;
}
}  // namespace

TEST(GltfAnimations, RotationChannelsOfEachSamplerLoad) {
    for (const char* file : {"animated.gltf", "animated.glb"}) {
        ASSERT_LOADS(m, fixture(file));
        ASSERT_EQ(m.animations.size(), 3u) << file;
        const Animation& turn = m.animations[0];
        EXPECT_EQ(turn.name, "turn");
        EXPECT_EQ(turn.other_channels, 1);  // the translation channel
        ASSERT_EQ(turn.rotations.size(), 1u);
        const RotationChannel& r = turn.rotations[0];
        EXPECT_EQ(r.source, "animations[0].channels[0]");
        EXPECT_EQ(r.node, 0);
        EXPECT_EQ(r.node_name, "wing");
        EXPECT_EQ(r.interpolation, "LINEAR");
        EXPECT_EQ(r.times, (std::vector<double>{0.0, 1.0, 2.5}));
        expect_quats(r.values, {about_z(0), about_z(90), about_z(180)}, 1e-7);  // stored as floats
        EXPECT_TRUE(r.in_tangents.empty());
        // Normalised shorts: 23170 / 32767 = 0.70711 to 5 digits, renormalised.
        const RotationChannel& flip = m.animations[1].rotations[0];
        EXPECT_EQ(flip.interpolation, "STEP");
        expect_quats(flip.values, {about_z(0), about_z(-90)}, 1e-9);
        // CUBICSPLINE: value, in- and out-tangent of each key, reordered to w, x, y, z.
        const RotationChannel& cubic = m.animations[2].rotations[0];
        EXPECT_EQ(cubic.interpolation, "CUBICSPLINE");
        expect_quats(cubic.values, {about_z(0), about_z(90)}, 1e-7);
        expect_quats(cubic.out_tangents, {{0, 0, 0, 0.5}, {0, 0, 0, 0}}, 0);
        expect_quats(cubic.in_tangents, {{0, 0, 0, 0}, {0, 0, 0, 0}}, 0);
        EXPECT_TRUE(m.warnings.empty());
    }
}

// An accessor without a bufferView is all zeros unless sparse, as glTF
// allows: the times 0, 1, 2 of this channel come from its sparse part.
TEST(GltfAnimations, TimesFromASparseAccessorWithoutABufferView) {
    ASSERT_LOADS(m, fixture("animated_sparse.gltf"));
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_EQ(m.animations[0].rotations[0].times, (std::vector<double>{0.0, 1.0, 2.0}));
    expect_quats(m.animations[0].rotations[0].values, {about_z(0), about_z(45), about_z(90)}, 1e-7);
}

TEST(GltfAnimations, AChannelWithoutATargetNodeIsIgnoredByItsOwnIndex) {
    ASSERT_LOADS(m, fixture("defects/anim_channel_without_node.gltf"));
    EXPECT_EQ(m.animations[0].rotations.size(), 0u);
    EXPECT_EQ(m.animations[0].other_channels, 1);
    EXPECT_EQ(
        m.warnings,
        std::vector<std::string>{
            "animations[0].channels[0]: has no sampler, target node or target path; ignored"});
}

TEST(GltfAnimations, TheKeyLimitIsNamed) {
    LoadOptions o;
    ASSERT_TRUE(set_limit(o.limits, "animation_keys=2"));
    const std::string path = fixture("animated.gltf");
    EXPECT_EQ(load_error(path, o), path +
                                       ": animations[0].samplers[0].input (accessors[2]): count 3 "
                                       "is over the limit of 2 (animation_keys)");
}

struct AnimationDefect {
    const char* file;  // under fixtures/defects/
    const char* message;
};
void PrintTo(const AnimationDefect& d, std::ostream* os) {
    *os << d.file;
}
class GltfAnimationDefects : public ::testing::TestWithParam<AnimationDefect> {};

TEST_P(GltfAnimationDefects, AreRefusedNamingTheElement) {
    const std::string path = fixture(std::string("defects/") + GetParam().file);
    EXPECT_EQ(load_error(path), path + ": " + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Animations, GltfAnimationDefects,
    ::testing::Values(
        AnimationDefect{"anim_times_not_increasing.gltf",
                        "animations[0].samplers[0].input (accessors[2]): its times must increase "
                        "strictly: element 2 (1) "
                        "is not after element 1 (1)"},
        AnimationDefect{"anim_cubic_count.gltf",
                        "animations[2].samplers[0].output (accessors[8]): has 5 elements; "
                        "CUBICSPLINE with 2 keys needs 6 "
                        "(an in-tangent, a value and an out-tangent per key)"},
        AnimationDefect{"anim_zero_rotation.gltf",
                        "animations[0].samplers[0].output (accessors[3]): element 1 is not a "
                        "rotation (its length is 0)"},
        AnimationDefect{"anim_integer_not_normalized.gltf",
                        "animations[1].samplers[0].output (accessors[6]): rotations must be VEC4 "
                        "floats or normalised "
                        "bytes or shorts"},
        AnimationDefect{
            "anim_bad_interpolation.gltf",
            "animations[1].samplers[0].interpolation: 'SMOOTH' is not STEP, LINEAR or CUBICSPLINE"},
        AnimationDefect{"anim_sampler_without_input.gltf",
                        "animations[0].samplers[0]: has no input accessor"},
        AnimationDefect{"anim_bad_path.gltf",
                        "animations[0].channels[1].target.path: 'rotate' is not translation, "
                        "rotation, scale or weights"},
        AnimationDefect{"anim_node_missing.gltf",
                        "animations[1].channels[0].target.node: 7 does not exist"},
        AnimationDefect{
            "anim_sampler_missing.gltf",
            "animations[1].channels[0].sampler: 3 does not exist in animations[1].samplers"},
        AnimationDefect{
            "anim_times_not_float.gltf",
            "animations[1].samplers[0].input (accessors[5]): key times must be SCALAR floats"}),
    [](const ::testing::TestParamInfo<AnimationDefect>& param) {
        return test_name(param.param.file);
    });
