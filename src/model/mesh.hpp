// The project's own plain mesh data: what the renderers draw. A loaded model is
// flattened: every node's transform is applied, every primitive is a triangle
// list, and every attribute is float, so the GPU code needs no glTF knowledge.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "math/vec.hpp"

namespace attitude::model {

using Vec2f = std::array<float, 2>;
using Vec3f = Vec3T<float>;
using Vec4f = std::array<float, 4>;

struct Texture {
    std::string name;
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;         // width * height * 4, rows top to bottom
    bool repeat_s = true, repeat_t = true;  // glTF sampler wrap modes (REPEAT or clamp)
    bool mirror_s = false, mirror_t = false;
    bool nearest = false;  // magnification filter NEAREST
};

struct Material {
    std::string name;
    Vec4f base_color{1, 1, 1, 1};  // baseColorFactor, linear
    int base_color_texture = -1;   // index into Model::textures
    int base_color_texcoord = 0;   // which TEXCOORD_n the texture reads
    bool double_sided = false;
    bool blend = false;  // alphaMode BLEND
};

struct Primitive {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;          // unit length, same count as positions
    std::vector<Vec4f> colors;           // COLOR_0 as RGBA, or empty
    std::vector<Vec2f> texcoords;        // the material's TEXCOORD_n, or empty
    std::vector<std::uint32_t> indices;  // triangle list, counter-clockwise front faces
    int material = -1;                   // index into Model::materials, -1 for the default
    std::string source;                  // "meshes[2].primitives[0]" under "nodes[5]"
};

struct Bounds {
    Vec3 min{0, 0, 0}, max{0, 0, 0};
    Vec3 centre() const { return 0.5 * (min + max); }
    Vec3 size() const { return max - min; }
};

// One rotation channel of a glTF animation (glTF 2.0, 3.11 and Appendix C):
// the keys its sampler holds for one node's rotation, checked (times
// strictly increasing, one value per key or three for CUBICSPLINE, values
// non-zero and normalised) and in attitude's quaternion order w, x, y, z.
struct RotationChannel {
    std::string source;  // "animations[0].channels[2]"
    int node = -1;
    std::string node_name;                      // "" when the node has none
    std::string interpolation = "LINEAR";       // STEP, LINEAR or CUBICSPLINE
    std::vector<double> times;                  // seconds, strictly increasing
    std::vector<std::array<double, 4>> values;  // unit quaternions [w, x, y, z]
    // CUBICSPLINE only: each key's in- and out-tangent, [w, x, y, z], as stored.
    std::vector<std::array<double, 4>> in_tangents, out_tangents;
};

struct Animation {
    std::string name;
    std::vector<RotationChannel> rotations;
    int other_channels = 0;  // translation, scale and weights: not read
};

struct Model {
    std::string path;
    std::vector<Primitive> primitives;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    Bounds bounds;                      // of the flattened positions as returned
    Bounds authored_bounds;             // before fitting
    int mesh_count = 0;                 // meshes drawn (each instance counted once per mesh)
    int node_count = 0;                 // nodes visited in the scene
    int scene = -1;                     // the scene drawn, -1 when the file has none
    std::vector<Animation> animations;  // every animation of the file, its rotation channels read
    std::vector<std::string> warnings;

    std::size_t vertex_count() const;
    std::size_t triangle_count() const;
};

}  // namespace attitude::model
