// The glTF loader's step [5], extract_model: what tinygltf parsed, into
// model::Model, in the order it is checked (the loader's steps [1] to [4]
// are gltf_loader.cpp's):
//
//   accessors        Extractor: each accessor read as floats or indices,
//                    its bufferView, stride, sparse and count ranges
//                    checked before the output is allocated
//   [5a] nodes       scene_roots(), check_node_tree(), mesh_instances():
//                    the scene's roots, the hierarchy checked to be a
//                    tree, each mesh a node places with its world transform
//   [5b] materials   extract_materials(): base colours, and the textures
//                    they show, each once
//   [5c] primitives  check_flattened_size() (the caps, before allocating),
//                    then per placed mesh (extract_instance()) each
//                    primitive (extract_primitive()): its attributes,
//                    triangle list and world-space vertices
//   [5d] placement   place(): the bounds, and Fit
//   [5]              extract_model() runs them in that order, then reads
//                    the animations' rotation channels (gltf_animations.cpp)
//
// Every error is "<glTF element>: <what is wrong>"; the loader puts the
// file's name in front.
#include "model/gltf_loader_extract.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "math/mat.hpp"
#include "math/quat.hpp"
#include "math/rotation.hpp"
#include "model/gltf_animations.hpp"

namespace attitude::model {

namespace {

// ---- accessors -------------------------------------------------------------------

int component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;  // matrices are not vertex data we read
    }
}

// One component as float: normalised integers per the glTF specification
// (3.11), plain integers as their value (KHR_mesh_quantization).
float read_component(const std::uint8_t* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto v = static_cast<std::int8_t>(p[0]);
            return normalized ? std::max(static_cast<float>(v) / 127.0f, -1.0f)
                              : static_cast<float>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? static_cast<float>(p[0]) / 255.0f : static_cast<float>(p[0]);
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(static_cast<float>(v) / 32767.0f, -1.0f)
                              : static_cast<float>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? static_cast<float>(v) / 65535.0f : static_cast<float>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return static_cast<float>(v);
        }
        default:
            return 0.0f;
    }
}

std::uint32_t read_index(const std::uint8_t* p, int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        default: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
    }
}

// A checked window on bytes: `count` elements of `element` bytes, `stride`
// apart, starting at `offset` within bufferViews[view].
struct Span {
    const std::uint8_t* first = nullptr;
    std::uint64_t stride = 0;
};

class Extractor {
  public:
    Extractor(const tinygltf::Model& g, const LoadOptions& o) : g_(g), o_(o) {}

    Result<Span> view_span(int view, std::uint64_t offset, std::uint64_t count,
                           std::uint64_t element, std::uint64_t stride,
                           const std::string& what) const {
        if (view < 0 || static_cast<std::size_t>(view) >= g_.bufferViews.size())
            return error(what + ": bufferView " + std::to_string(view) + " does not exist");
        const tinygltf::BufferView& bv = g_.bufferViews[static_cast<std::size_t>(view)];
        if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= g_.buffers.size())
            return error(idx("bufferViews", static_cast<std::size_t>(view)) + ": buffer " +
                         std::to_string(bv.buffer) + " does not exist");
        const auto& data = g_.buffers[static_cast<std::size_t>(bv.buffer)].data;
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
            return error(idx("bufferViews", static_cast<std::size_t>(view)) +
                         ": runs past the end of its buffer");
        if (stride == 0) stride = element;
        if (stride < element)
            return error(what + ": byteStride " + std::to_string(stride) +
                         " is less than the element size " + std::to_string(element));
        // The last element ends at offset + stride * (count - 1) + element;
        // count <= 2^31 and stride <= 252, so 64 bits cannot overflow here.
        const std::uint64_t end = offset + stride * (count - 1) + element;
        if (end > bv.byteLength)
            return error(what + ": reads " + std::to_string(end - bv.byteLength) +
                         " bytes past the end of bufferViews[" + std::to_string(view) + "]");
        return Span{data.data() + bv.byteOffset + offset, stride};
    }

    // Reads accessors[index] as `count * components` floats.
    Result<std::vector<float>> floats(int index, int want_components_min, int want_components_max,
                                      const std::string& what,
                                      int* components_out = nullptr) const {
        const std::string name =
            what + " (" + idx("accessors", static_cast<std::size_t>(std::max(index, 0))) + ")";
        if (index < 0 || static_cast<std::size_t>(index) >= g_.accessors.size())
            return error(what + ": accessor " + std::to_string(index) + " does not exist");
        const tinygltf::Accessor& a = g_.accessors[static_cast<std::size_t>(index)];
        const int csize = component_size(a.componentType);
        const int comps = component_count(a.type);
        if (csize == 0)
            return error(name + ": componentType " + std::to_string(a.componentType) +
                         " is not valid");
        if (comps == 0) {
            const char* type = a.type == TINYGLTF_TYPE_MAT2   ? "MAT2"
                               : a.type == TINYGLTF_TYPE_MAT3 ? "MAT3"
                                                              : "MAT4";
            return error(name + ": is " + type + "; vertex attributes are SCALAR or VEC2 to VEC4");
        }
        if (comps < want_components_min || comps > want_components_max)
            return error(name + ": has " + std::to_string(comps) +
                         " components per element, expected " +
                         std::to_string(want_components_min) +
                         (want_components_max != want_components_min
                              ? " to " + std::to_string(want_components_max)
                              : ""));
        if (a.count == 0) return error(name + ": count is 0");
        if (a.count > o_.limits.max_vertices)
            return error(name + ": count " + std::to_string(a.count) + " is over the limit of " +
                         std::to_string(o_.limits.max_vertices) + " (vertices)");
        if (components_out) *components_out = comps;
        if (a.bufferView < -1)
            return error(name + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
        const std::uint64_t element =
            static_cast<std::uint64_t>(csize) * static_cast<std::uint64_t>(comps);
        // Every range is checked before the output is allocated.
        std::optional<Span> span;
        if (a.bufferView >= 0) {
            const std::size_t stride =
                static_cast<std::size_t>(a.bufferView) < g_.bufferViews.size()
                    ? g_.bufferViews[static_cast<std::size_t>(a.bufferView)].byteStride
                    : 0;
            auto s = view_span(a.bufferView, a.byteOffset, a.count, element, stride, name);
            if (!s) return s.error();
            span = *s;
        } else if (static_cast<std::uint64_t>(a.count) * element > o_.limits.max_buffer_bytes) {
            // Zeros from nowhere: as large as a buffer may be, and no larger.
            return error(name + ": " + std::to_string(a.count) +
                         " elements without a bufferView exceed " +
                         mib(o_.limits.max_buffer_bytes) + " (buffer_bytes)");
        }
        std::vector<float> out(static_cast<std::size_t>(a.count) * static_cast<std::size_t>(comps),
                               0.0f);
        if (span) {
            for (std::size_t i = 0; i < a.count; ++i)
                for (int c = 0; c < comps; ++c)
                    out[i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] =
                        read_component(
                            span->first + span->stride * i + static_cast<std::size_t>(c * csize),
                            a.componentType, a.normalized);
        }
        if (a.sparse.isSparse) {
            const auto& s = a.sparse;
            if (s.count <= 0 || static_cast<std::size_t>(s.count) > a.count)
                return error(name + ": sparse.count " + std::to_string(s.count) +
                             " is not in [1, count]");
            const int isize = component_size(s.indices.componentType);
            if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                return error(name +
                             ": sparse.indices.componentType is not an unsigned integer type");
            if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
                return error(name + ": sparse byteOffset is negative");
            auto ispan =
                view_span(s.indices.bufferView, static_cast<std::uint64_t>(s.indices.byteOffset),
                          static_cast<std::uint64_t>(s.count), static_cast<std::uint64_t>(isize), 0,
                          name + " sparse.indices");
            if (!ispan) return ispan.error();
            auto vspan =
                view_span(s.values.bufferView, static_cast<std::uint64_t>(s.values.byteOffset),
                          static_cast<std::uint64_t>(s.count), element, 0, name + " sparse.values");
            if (!vspan) return vspan.error();
            for (std::size_t k = 0; k < static_cast<std::size_t>(s.count); ++k) {
                const std::uint32_t target =
                    read_index(ispan->first + ispan->stride * k, s.indices.componentType);
                if (target >= a.count)
                    return error(name + ": sparse index " + std::to_string(target) +
                                 " is out of range (count " + std::to_string(a.count) + ")");
                for (int c = 0; c < comps; ++c)
                    out[target * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] =
                        read_component(
                            vspan->first + vspan->stride * k + static_cast<std::size_t>(c * csize),
                            a.componentType, a.normalized);
            }
        } else if (a.bufferView < 0) {
            // No bufferView and not sparse: all zeros, as the specification says.
        }
        for (float f : out)
            if (!std::isfinite(f)) return error(name + ": holds a NaN or infinite value");
        return out;
    }

    Result<std::vector<std::uint32_t>> indices(int index, std::size_t vertex_count,
                                               const std::string& what) const {
        const std::string name =
            what + " (" + idx("accessors", static_cast<std::size_t>(std::max(index, 0))) + ")";
        if (index < 0 || static_cast<std::size_t>(index) >= g_.accessors.size())
            return error(what + ": accessor " + std::to_string(index) + " does not exist");
        const tinygltf::Accessor& a = g_.accessors[static_cast<std::size_t>(index)];
        if (a.type != TINYGLTF_TYPE_SCALAR) return error(name + ": indices must be SCALAR");
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            return error(name + ": indices must be unsigned bytes, shorts or ints");
        if (a.count > o_.limits.max_indices)
            return error(name + ": count " + std::to_string(a.count) + " is over the limit of " +
                         std::to_string(o_.limits.max_indices) + " (indices)");
        if (a.count == 0) return std::vector<std::uint32_t>{};
        if (a.sparse.isSparse) return error(name + ": sparse index accessors are not supported");
        const int csize = component_size(a.componentType);
        if (a.bufferView < 0) return error(name + ": indices need a bufferView");
        const std::size_t stride =
            static_cast<std::size_t>(a.bufferView) < g_.bufferViews.size()
                ? g_.bufferViews[static_cast<std::size_t>(a.bufferView)].byteStride
                : 0;
        auto span = view_span(a.bufferView, a.byteOffset, a.count,
                              static_cast<std::uint64_t>(csize), stride, name);
        if (!span) return span.error();
        std::vector<std::uint32_t> out(a.count);
        for (std::size_t i = 0; i < a.count; ++i) {
            out[i] = read_index(span->first + span->stride * i, a.componentType);
            if (out[i] >= vertex_count)
                return error(name + ": index " + std::to_string(out[i]) + " at position " +
                             std::to_string(i) + " is out of range (the primitive has " +
                             std::to_string(vertex_count) + " vertices)");
        }
        return out;
    }

  private:
    const tinygltf::Model& g_;
    const LoadOptions& o_;
};

// ---- [5a] the scene's nodes ------------------------------------------------------

// A node's local transform: its matrix, else translation * rotation *
// scale; `problem` says what is wrong with a malformed one.
Mat4 node_matrix(const tinygltf::Node& n, const std::string& what, std::string* problem) {
    const auto finite = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16 || !finite(n.matrix)) {
            *problem = what + ".matrix: needs 16 finite numbers";
            return Mat4::identity();
        }
        Mat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                m(r, c) = n.matrix[static_cast<std::size_t>(c * 4 + r)];  // column-major
        return m;
    }
    Vec3 t{0, 0, 0}, s{1, 1, 1};
    Quat q = Quat::identity();
    if (!n.translation.empty()) {
        if (n.translation.size() != 3 || !finite(n.translation))
            *problem = what + ".translation: needs 3 finite numbers";
        else
            t = {n.translation[0], n.translation[1], n.translation[2]};
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3 || !finite(n.scale))
            *problem = what + ".scale: needs 3 finite numbers";
        else
            s = {n.scale[0], n.scale[1], n.scale[2]};
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4 || !finite(n.rotation))
            *problem = what + ".rotation: needs 4 finite numbers";
        else {
            q = {n.rotation[3], n.rotation[0], n.rotation[1],
                 n.rotation[2]};  // glTF stores x, y, z, w
            if (!(norm(q) > 0))
                *problem = what + ".rotation: the zero quaternion is not a rotation";
            else
                q = normalized(q);
        }
    }
    Mat3 rs = to_matrix(q);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            rs(i, j) *= s[j];
    return Mat4::affine(rs, t);
}

// A mesh placed by a node of the scene.
struct Instance {
    int node;
    int mesh;
    Mat4 transform;
};

// The scene's root nodes: the scene asked for, else the file's default, else
// scene 0 (m.scene says which); a file without scenes draws every node that
// is no node's child (m.scene -1).
Result<std::vector<int>> scene_roots(const tinygltf::Model& g, const LoadOptions& o, Model& m) {
    int scene = o.scene.value_or(g.defaultScene >= 0 ? g.defaultScene : 0);
    std::vector<int> roots;
    if (g.scenes.empty()) {
        if (o.scene)
            return error("scenes: the file has no scenes, so scene " + std::to_string(*o.scene) +
                         " does not exist");
        m.warnings.push_back("scenes: the file has none; drawing every root node");
        std::vector<bool> child(g.nodes.size(), false);
        for (const auto& n : g.nodes)
            for (int c : n.children)
                if (c >= 0 && static_cast<std::size_t>(c) < g.nodes.size())
                    child[static_cast<std::size_t>(c)] = true;
        for (std::size_t i = 0; i < g.nodes.size(); ++i)
            if (!child[i]) roots.push_back(static_cast<int>(i));
        scene = -1;
    } else {
        if (scene < 0 || static_cast<std::size_t>(scene) >= g.scenes.size())
            return error("scene: " + std::to_string(scene) + " does not exist (the file has " +
                         std::to_string(g.scenes.size()) + " scenes)");
        roots = g.scenes[static_cast<std::size_t>(scene)].nodes;
    }
    m.scene = scene;
    return roots;
}

// That the node hierarchy is a tree (children that exist, one parent each,
// no cycles), so that the walk from the roots (mesh_instances) ends.
Result<bool> check_node_tree(const tinygltf::Model& g) {
    std::vector<int> parent(g.nodes.size(), -1);
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
        for (int c : g.nodes[i].children) {
            if (c < 0 || static_cast<std::size_t>(c) >= g.nodes.size())
                return error(idx("nodes", i) + ".children: " + std::to_string(c) +
                             " is not a node");
            if (static_cast<std::size_t>(c) == i)
                return error(idx("nodes", i) + ": is its own child");
            if (parent[static_cast<std::size_t>(c)] >= 0 &&
                parent[static_cast<std::size_t>(c)] != static_cast<int>(i))
                return error(
                    idx("nodes", static_cast<std::size_t>(c)) + ": has two parents, " +
                    idx("nodes", static_cast<std::size_t>(parent[static_cast<std::size_t>(c)])) +
                    " and " + idx("nodes", i));
            parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
        }
    }
    // A cycle would make every node on it have a parent; walk up from each.
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
        std::size_t steps = 0;
        for (int p = parent[i]; p >= 0; p = parent[static_cast<std::size_t>(p)]) {
            if (static_cast<std::size_t>(p) == i || ++steps > g.nodes.size())
                return error(idx("nodes", i) +
                             ": is its own ancestor (the node hierarchy has a cycle)");
        }
    }
    return true;
}

// Every mesh the scene's nodes place, with its node's world transform,
// counting the nodes: an explicit stack (a deep file cannot overflow ours)
// and the depth limit (node_depth).
Result<std::vector<Instance>> mesh_instances(const tinygltf::Model& g, const LoadOptions& o,
                                             const std::vector<int>& roots, Model& m) {
    std::vector<Instance> instances;
    std::vector<bool> visited(g.nodes.size(), false);
    struct Frame {
        int node;
        Mat4 parent;
        std::uint32_t depth;
    };
    std::vector<Frame> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
        if (*it < 0 || static_cast<std::size_t>(*it) >= g.nodes.size())
            return error(idx("scenes", static_cast<std::size_t>(std::max(m.scene, 0))) +
                         ".nodes: " + std::to_string(*it) + " is not a node");
        stack.push_back({*it, Mat4::identity(), 1});
    }
    while (!stack.empty()) {
        const Frame f = stack.back();
        stack.pop_back();
        const auto ni = static_cast<std::size_t>(f.node);
        if (visited[ni]) return error(idx("nodes", ni) + ": appears twice in the scene");
        visited[ni] = true;
        if (f.depth > o.limits.max_node_depth)
            return error(idx("nodes", ni) + ": nested more than " +
                         std::to_string(o.limits.max_node_depth) + " deep (node_depth)");
        const tinygltf::Node& n = g.nodes[ni];
        std::string problem;
        const Mat4 world = f.parent * node_matrix(n, idx("nodes", ni), &problem);
        if (!problem.empty()) return error(problem);
        ++m.node_count;
        if (n.mesh >= 0) {
            if (static_cast<std::size_t>(n.mesh) >= g.meshes.size())
                return error(idx("nodes", ni) + ".mesh: " + std::to_string(n.mesh) +
                             " is not a mesh");
            if (instances.size() >= o.limits.max_instances)
                return error("nodes: more than " + std::to_string(o.limits.max_instances) +
                             " mesh instances (instances)");
            instances.push_back({f.node, n.mesh, world});
        } else if (n.mesh < -1) {
            return error(idx("nodes", ni) + ".mesh: " + std::to_string(n.mesh) + " is not a mesh");
        }
        if (n.skin >= 0)
            m.warnings.push_back(idx("nodes", ni) +
                                 ": skinning is ignored; drawn in its bind pose");
        for (auto c = n.children.rbegin(); c != n.children.rend(); ++c)
            stack.push_back({*c, world, f.depth + 1});
    }
    return instances;
}

// ---- [5b] materials and textures -------------------------------------------------

// The texture of a decoded image (gt.source) with its sampler's wrap and
// filter, where it names a sampler.
Texture texture_of_image(const tinygltf::Model& g, const tinygltf::Texture& gt) {
    const tinygltf::Image& im = g.images[static_cast<std::size_t>(gt.source)];
    Texture t;
    t.name = im.name.empty() ? im.uri : im.name;
    t.width = im.width;
    t.height = im.height;
    t.rgba = im.image;
    if (gt.sampler >= 0) {
        const tinygltf::Sampler& s = g.samplers[static_cast<std::size_t>(gt.sampler)];
        t.repeat_s = s.wrapS == TINYGLTF_TEXTURE_WRAP_REPEAT;
        t.repeat_t = s.wrapT == TINYGLTF_TEXTURE_WRAP_REPEAT;
        t.mirror_s = s.wrapS == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
        t.mirror_t = s.wrapT == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
        t.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    }
    return t;
}

// Every material, in the file's order (primitives name them by index), and
// the textures their base colours show, each glTF texture once however many
// materials use it.
Result<bool> extract_materials(const tinygltf::Model& g, const LoadOptions& o, Model& m) {
    std::map<int, int> texture_of;  // glTF texture index -> Model::textures index
    for (std::size_t i = 0; i < g.materials.size(); ++i) {
        const tinygltf::Material& gm = g.materials[i];
        Material mat;
        mat.name = gm.name;
        const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
        if (f.size() == 4 &&
            std::all_of(f.begin(), f.end(), [](double x) { return std::isfinite(x); }))
            for (int k = 0; k < 4; ++k)
                mat.base_color[static_cast<std::size_t>(k)] =
                    static_cast<float>(std::clamp(f[static_cast<std::size_t>(k)], 0.0, 1.0));
        else if (!f.empty())
            return error(idx("materials", i) +
                         ".pbrMetallicRoughness.baseColorFactor: needs 4 finite numbers");
        mat.double_sided = gm.doubleSided;
        mat.blend = gm.alphaMode == "BLEND";
        const int ti = gm.pbrMetallicRoughness.baseColorTexture.index;
        if (ti >= 0) {
            if (static_cast<std::size_t>(ti) >= g.textures.size())
                return error(idx("materials", i) +
                             ".pbrMetallicRoughness.baseColorTexture.index: " + std::to_string(ti) +
                             " is not a texture");
            const tinygltf::Texture& gt = g.textures[static_cast<std::size_t>(ti)];
            if (gt.source >= 0 && static_cast<std::size_t>(gt.source) >= g.images.size())
                return error(idx("textures", static_cast<std::size_t>(ti)) +
                             ".source: " + std::to_string(gt.source) + " is not an image");
            if (gt.sampler >= 0 && static_cast<std::size_t>(gt.sampler) >= g.samplers.size())
                return error(idx("textures", static_cast<std::size_t>(ti)) +
                             ".sampler: " + std::to_string(gt.sampler) + " is not a sampler");
            const bool usable =
                gt.source >= 0 && !g.images[static_cast<std::size_t>(gt.source)].image.empty();
            if (usable) {
                auto [it, fresh] = texture_of.emplace(ti, static_cast<int>(m.textures.size()));
                if (fresh) m.textures.push_back(texture_of_image(g, gt));
                mat.base_color_texture = it->second;
                mat.base_color_texcoord =
                    std::max(0, gm.pbrMetallicRoughness.baseColorTexture.texCoord);
            } else if (o.decode_images) {
                m.warnings.push_back(
                    idx("materials", i) +
                    ": its base colour texture has no decodable image; drawn without it");
            }
        }
        m.materials.push_back(std::move(mat));
    }
    return true;
}

// ---- [5c] primitives -------------------------------------------------------------

// v as a unit vector in floats, or `fallback` where v has no direction.
Vec3f unit_or(Vec3 v, Vec3f fallback) {
    const auto u = unit_vector(v);
    if (!u) return fallback;
    return {static_cast<float>(u->x), static_cast<float>(u->y), static_cast<float>(u->z)};
}

// Counts before allocating: the caps (vertices, indices) apply to what
// flattening will create, a vertex per corner where normals are computed.
// Counts the distinct meshes placed too.
Result<bool> check_flattened_size(const tinygltf::Model& g, const LoadOptions& o,
                                  const std::vector<Instance>& instances, Model& m) {
    std::uint64_t planned_vertices = 0, planned_indices = 0;
    std::vector<bool> mesh_seen(g.meshes.size(), false);
    for (const Instance& inst : instances) {
        const tinygltf::Mesh& mesh = g.meshes[static_cast<std::size_t>(inst.mesh)];
        if (!mesh_seen[static_cast<std::size_t>(inst.mesh)]) {
            mesh_seen[static_cast<std::size_t>(inst.mesh)] = true;
            ++m.mesh_count;
        }
        for (const auto& p : mesh.primitives) {
            const auto pos = p.attributes.find("POSITION");
            if (pos == p.attributes.end() || pos->second < 0 ||
                static_cast<std::size_t>(pos->second) >= g.accessors.size())
                continue;
            const std::uint64_t count = g.accessors[static_cast<std::size_t>(pos->second)].count;
            const std::uint64_t idxs =
                (p.indices >= 0 && static_cast<std::size_t>(p.indices) < g.accessors.size())
                    ? g.accessors[static_cast<std::size_t>(p.indices)].count
                    : count;
            const bool computed_normals = !p.attributes.count("NORMAL");
            planned_vertices += computed_normals ? 3 * idxs : count;
            planned_indices += 3 * idxs;
            if (planned_vertices > o.limits.max_vertices)
                return error("meshes: the scene needs more than " +
                             std::to_string(o.limits.max_vertices) + " vertices (vertices)");
            if (planned_indices > o.limits.max_indices)
                return error("meshes: the scene needs more than " +
                             std::to_string(o.limits.max_indices) + " indices (indices)");
        }
    }
    return true;
}

// A primitive's vertex attributes as the file has them, read and checked.
struct Attributes {
    std::vector<float> positions;  // 3 a vertex
    std::vector<float> normals;    // 3 a vertex, or none
    std::vector<float> colors;     // color_components a vertex, or none
    int color_components = 4;
    std::vector<float> uvs;  // 2 a vertex, or none: the base colour texture's TEXCOORD_n
};

// POSITION, and NORMAL, COLOR_0 and the TEXCOORD_n of the material's base
// colour texture where the primitive has them, each with POSITION's count.
Result<Attributes> read_attributes(const Extractor& ex, const tinygltf::Primitive& gp,
                                   int position_accessor, const std::string& what, Model& m) {
    Attributes a;
    auto positions = ex.floats(position_accessor, 3, 3, what + ".attributes.POSITION");
    if (!positions) return positions.error();
    a.positions = std::move(positions).value();
    const std::size_t n = a.positions.size() / 3;
    if (const auto it = gp.attributes.find("NORMAL"); it != gp.attributes.end()) {
        auto r = ex.floats(it->second, 3, 3, what + ".attributes.NORMAL");
        if (!r) return r.error();
        if (r->size() != a.positions.size())
            return error(what + ".attributes.NORMAL: count differs from POSITION's");
        a.normals = std::move(r).value();
    }
    if (const auto it = gp.attributes.find("COLOR_0"); it != gp.attributes.end()) {
        auto r = ex.floats(it->second, 3, 4, what + ".attributes.COLOR_0", &a.color_components);
        if (!r) return r.error();
        if (r->size() / static_cast<std::size_t>(a.color_components) != n)
            return error(what + ".attributes.COLOR_0: count differs from POSITION's");
        a.colors = std::move(r).value();
    }
    if (gp.material >= 0) {
        const Material& mat = m.materials[static_cast<std::size_t>(gp.material)];
        if (mat.base_color_texture >= 0) {
            const std::string name = "TEXCOORD_" + std::to_string(mat.base_color_texcoord);
            if (const auto it = gp.attributes.find(name); it != gp.attributes.end()) {
                auto r = ex.floats(it->second, 2, 2, what + ".attributes." + name);
                if (!r) return r.error();
                if (r->size() / 2 != n)
                    return error(what + ".attributes." + name + ": count differs from POSITION's");
                a.uvs = std::move(r).value();
            } else {
                m.warnings.push_back(
                    what + ": its material has a texture but the primitive has no " + name);
            }
        }
    }
    return a;
}

// The primitive's triangles as a list of its n vertices' indices: its
// indices as authored (0 to n - 1 without), strips and fans as lists, and
// each triangle turned over under a mirroring transform (`mirrored`).
Result<std::vector<std::uint32_t>> triangle_list(const Extractor& ex, const tinygltf::Primitive& gp,
                                                 int mode, std::size_t n, bool mirrored,
                                                 const std::string& what, Model& m) {
    std::vector<std::uint32_t> list;  // as authored, before winding fixes
    if (gp.indices >= 0) {
        auto r = ex.indices(gp.indices, n, what + ".indices");
        if (!r) return r.error();
        list = std::move(r).value();
    } else if (gp.indices < -1) {
        return error(what + ".indices: " + std::to_string(gp.indices) + " is not an accessor");
    } else {
        list.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            list[i] = static_cast<std::uint32_t>(i);
    }
    // Strips and fans as triangle lists, keeping glTF's winding
    // (specification 3.7.2.1).
    std::vector<std::uint32_t> tris;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (list.size() % 3 != 0)
            m.warnings.push_back(what +
                                 ": index count is not a multiple of 3; the rest is ignored");
        tris.assign(list.begin(), list.begin() + static_cast<std::ptrdiff_t>(list.size() / 3 * 3));
    } else if (list.size() >= 3) {
        for (std::size_t i = 0; i + 2 < list.size(); ++i) {
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                const bool odd = i % 2 == 1;
                tris.insert(tris.end(),
                            {list[i], list[i + (odd ? 2 : 1)], list[i + (odd ? 1 : 2)]});
            } else {
                tris.insert(tris.end(), {list[i + 1], list[i + 2], list[0]});
            }
        }
    }
    if (mirrored)
        for (std::size_t t = 0; t < tris.size(); t += 3)
            std::swap(tris[t + 1], tris[t + 2]);
    return tris;
}

// The vertices and indices of `prim` in world space: positions through the
// instance's transform and normals through `normal_matrix`; without normals
// in the file, flat ones, which take a vertex per corner.
void flatten_into(Primitive& prim, const Attributes& authored, std::vector<std::uint32_t> tris,
                  const Mat4& transform, const Mat3& normal_matrix) {
    const std::size_t n = authored.positions.size() / 3;
    const auto& positions = authored.positions;
    const auto& normals = authored.normals;
    const auto& colors = authored.colors;
    const auto& uvs = authored.uvs;
    const int color_components = authored.color_components;
    const auto world_position = [&](std::size_t v) {
        return transform.transform_point({static_cast<double>(positions[3 * v]),
                                          static_cast<double>(positions[3 * v + 1]),
                                          static_cast<double>(positions[3 * v + 2])});
    };
    const auto to_f = [](Vec3 p) {
        return Vec3f{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    };
    const auto color_of = [&](std::size_t v) {
        Vec4f c{1, 1, 1, 1};
        for (int k = 0; k < color_components; ++k)
            c[static_cast<std::size_t>(k)] = colors[v * static_cast<std::size_t>(color_components) +
                                                    static_cast<std::size_t>(k)];
        return c;
    };
    if (!normals.empty()) {
        prim.positions.resize(n);
        prim.normals.resize(n);
        for (std::size_t v = 0; v < n; ++v) {
            prim.positions[v] = to_f(world_position(v));
            const Vec3 nn{static_cast<double>(normals[3 * v]),
                          static_cast<double>(normals[3 * v + 1]),
                          static_cast<double>(normals[3 * v + 2])};
            prim.normals[v] = unit_or(normal_matrix * nn, {0, 1, 0});
        }
        if (!colors.empty())
            for (std::size_t v = 0; v < n; ++v)
                prim.colors.push_back(color_of(v));
        if (!uvs.empty())
            for (std::size_t v = 0; v < n; ++v)
                prim.texcoords.push_back({uvs[2 * v], uvs[2 * v + 1]});
        prim.indices = std::move(tris);
    } else {
        // No normals: flat ones, which needs a vertex per corner
        // (specification 3.7.2.1: "client implementations MUST
        // calculate flat normals").
        for (std::size_t t = 0; t < tris.size(); t += 3) {
            const Vec3 a = world_position(tris[t]), b = world_position(tris[t + 1]),
                       c = world_position(tris[t + 2]);
            const Vec3f face = unit_or(cross(b - a, c - a), {0, 1, 0});
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = tris[t + static_cast<std::size_t>(k)];
                prim.indices.push_back(static_cast<std::uint32_t>(prim.positions.size()));
                prim.positions.push_back(to_f(k == 0 ? a : (k == 1 ? b : c)));
                prim.normals.push_back(face);
                if (!colors.empty()) prim.colors.push_back(color_of(v));
                if (!uvs.empty()) prim.texcoords.push_back({uvs[2 * v], uvs[2 * v + 1]});
            }
        }
    }
}

// One primitive (`what`) of a placed mesh into m.primitives, or a warning
// where it is not drawn: points and lines, no POSITION, no triangles.
Result<bool> extract_primitive(const Extractor& ex, const tinygltf::Primitive& gp,
                               const Instance& inst, bool mirrored, const Mat3& normal_matrix,
                               const std::string& what, Model& m) {
    const int mode = gp.mode < 0 ? TINYGLTF_MODE_TRIANGLES : gp.mode;
    if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE ||
        mode == TINYGLTF_MODE_LINE_LOOP || mode == TINYGLTF_MODE_LINE_STRIP) {
        m.warnings.push_back(what + ": mode " + std::to_string(mode) +
                             " (points or lines) is not drawn");
        return true;
    }
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN)
        return error(what + ".mode: " + std::to_string(mode) + " is not a glTF primitive mode");
    const auto pos = gp.attributes.find("POSITION");
    if (pos == gp.attributes.end()) {
        m.warnings.push_back(what + ": has no POSITION attribute; not drawn");
        return true;
    }
    if (gp.material >= 0 && static_cast<std::size_t>(gp.material) >= m.materials.size())
        return error(what + ".material: " + std::to_string(gp.material) + " is not a material");
    if (gp.material < -1)
        return error(what + ".material: " + std::to_string(gp.material) + " is not a material");

    auto attributes = read_attributes(ex, gp, pos->second, what, m);
    if (!attributes) return attributes.error();
    auto tris = triangle_list(ex, gp, mode, attributes->positions.size() / 3, mirrored, what, m);
    if (!tris) return tris.error();
    Primitive prim;
    prim.material = gp.material;
    prim.source = what + " under " + idx("nodes", static_cast<std::size_t>(inst.node));
    flatten_into(prim, *attributes, std::move(tris).value(), inst.transform, normal_matrix);
    for (const Vec3f& p : prim.positions)
        if (!is_finite(p)) return error(prim.source + ": a transformed position is not finite");
    if (prim.indices.empty()) {
        m.warnings.push_back(what + ": has no triangles");
        return true;
    }
    m.primitives.push_back(std::move(prim));
    return true;
}

// Every primitive of a placed mesh, in world space.
Result<bool> extract_instance(const Extractor& ex, const tinygltf::Model& g, const Instance& inst,
                              Model& m) {
    const tinygltf::Mesh& mesh = g.meshes[static_cast<std::size_t>(inst.mesh)];
    const Mat3 linear = inst.transform.upper3x3();
    const bool mirrored = linear.determinant() < 0;
    // The cofactor is det(M) M^-T: for a mirror its sign turns the
    // normals inward, so it is negated back.
    const Mat3 normal_matrix = (mirrored ? -1.0 : 1.0) * cofactor(linear);
    if (!mesh.primitives.empty() && mesh.primitives.front().targets.size() > 0)
        m.warnings.push_back(idx("meshes", static_cast<std::size_t>(inst.mesh)) +
                             ": morph targets are ignored");
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const std::string what =
            idx("meshes", static_cast<std::size_t>(inst.mesh)) + "." + idx("primitives", pi);
        auto done =
            extract_primitive(ex, mesh.primitives[pi], inst, mirrored, normal_matrix, what, m);
        if (!done) return done.error();
    }
    return true;
}

// ---- [5d] bounds and placement ---------------------------------------------------

// The bounds of what is drawn, as authored, then the placement: Fit centres
// the model and scales its longest side to 2 (and its bounds with it).
void place(const LoadOptions& o, Model& m) {
    bool any = false;
    Bounds b;
    for (const Primitive& p : m.primitives)
        for (const Vec3f& v : p.positions) {
            const Vec3 d{static_cast<double>(v.x), static_cast<double>(v.y),
                         static_cast<double>(v.z)};
            if (!any) b.min = b.max = d;
            any = true;
            for (int k = 0; k < 3; ++k) {
                b.min[k] = std::min(b.min[k], d[k]);
                b.max[k] = std::max(b.max[k], d[k]);
            }
        }
    if (!any) m.warnings.push_back("the scene has no triangles to draw");
    m.authored_bounds = b;
    m.bounds = b;
    if (o.placement == ModelPlacement::Fit && any) {
        const Vec3 c = b.centre(), size = b.size();
        const double half = 0.5 * std::max({size.x, size.y, size.z});
        const double s = half > 0 ? 1.0 / half : 1.0;
        for (Primitive& p : m.primitives)
            for (Vec3f& v : p.positions)
                v = {static_cast<float>((static_cast<double>(v.x) - c.x) * s),
                     static_cast<float>((static_cast<double>(v.y) - c.y) * s),
                     static_cast<float>((static_cast<double>(v.z) - c.z) * s)};
        m.bounds = {s * (b.min - c), s * (b.max - c)};
    }
}

}  // namespace

// ---- [5] extract, in the order its checks are made -------------------------------

Result<Model> extract_model(const tinygltf::Model& g, const LoadOptions& o,
                            const std::vector<std::vector<std::size_t>>& animation_channels,
                            Model m) {
    const Extractor ex(g, o);
    auto roots = scene_roots(g, o, m);
    if (!roots) return roots.error();
    if (auto tree = check_node_tree(g); !tree) return tree.error();
    auto instances = mesh_instances(g, o, *roots, m);
    if (!instances) return instances.error();
    if (auto materials = extract_materials(g, o, m); !materials) return materials.error();
    if (auto fits = check_flattened_size(g, o, *instances, m); !fits) return fits.error();
    for (const Instance& inst : *instances)
        if (auto done = extract_instance(ex, g, inst, m); !done) return done.error();
    place(o, m);

    const AccessorReader read = [&](int accessor, int components, const std::string& what) {
        return ex.floats(accessor, components, components, what);
    };
    auto animations =
        extract_animations(g, animation_channels, read, o.limits.max_animation_keys, m.warnings);
    if (!animations) return animations.error();
    m.animations = std::move(animations).value();
    return m;
}

}  // namespace attitude::model
