// glTF loading, in the order the bytes are trusted:
//
//   [1] files      read_file_inside(): regular files inside the model's folder
//                  only, after resolving "..", percent-encoding and symbolic
//                  links; capped in size
//   [2] container  split_glb(): the GLB header and chunk lengths
//   [3] JSON       precheck_json(): depth, integer ranges, and everything
//                  tinygltf 2.7.0 reads without checking: buffer sources and
//                  sizes, bufferView ranges, image sources
//   [4] tinygltf   parses into tinygltf::Model through our file callbacks
//   [5] extract    accessors, indices, nodes, materials and textures, each
//                  range checked before it is read, into model::Model; the
//                  animations' rotation channels (gltf_animations.cpp)
//
// Every error is "<file>: <glTF element>: <what is wrong>".
#include "model/gltf_loader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/ascii.hpp"
#include "math/mat.hpp"
#include "math/quat.hpp"
#include "math/rotation.hpp"
#include "model/gltf_animations.hpp"
#include "model/png_guard.hpp"
#include "model/tinygltf.hpp"

namespace attitude::model {

std::size_t Model::vertex_count() const {
    std::size_t n = 0;
    for (const auto& p : primitives) n += p.positions.size();
    return n;
}

std::size_t Model::triangle_count() const {
    std::size_t n = 0;
    for (const auto& p : primitives) n += p.indices.size() / 3;
    return n;
}

Result<bool> set_limit(LoaderLimits& limits, const std::string& assignment) {
    const size_t eq = assignment.find('=');
    if (eq == std::string::npos) return error("'" + assignment + "': expected NAME=VALUE");
    const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
    char* end = nullptr;
    errno = 0;
    const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE || text[0] == '-')
        return error("'" + assignment + "': the value must be a whole number");
    std::map<std::string, std::function<void()>> setters = {
        {"file_bytes", [&] { limits.max_file_bytes = value; }},
        {"buffer_bytes", [&] { limits.max_buffer_bytes = value; }},
        {"total_bytes", [&] { limits.max_total_bytes = value; }},
        {"vertices", [&] { limits.max_vertices = value; }},
        {"indices", [&] { limits.max_indices = value; }},
        {"image_pixels", [&] { limits.max_image_pixels = value; }},
        {"image_side", [&] { limits.max_image_side = static_cast<std::uint32_t>(std::min<unsigned long long>(value, UINT32_MAX)); }},
        {"json_depth", [&] { limits.max_json_depth = static_cast<std::uint32_t>(std::min<unsigned long long>(value, 100000)); }},
        {"node_depth", [&] { limits.max_node_depth = static_cast<std::uint32_t>(std::min<unsigned long long>(value, 100000)); }},
        {"instances", [&] { limits.max_instances = value; }},
        {"animation_keys", [&] { limits.max_animation_keys = value; }},
    };
    const auto it = setters.find(name);
    if (it == setters.end())
        return error("'" + name +
                     "': unknown limit (file_bytes buffer_bytes total_bytes vertices indices image_pixels "
                     "image_side json_depth node_depth instances animation_keys)");
    it->second();
    return true;
}

namespace {

using Json = nlohmann::json;

std::string mib(std::uint64_t bytes) {
    if (bytes < (1u << 20)) return std::to_string(bytes) + " bytes";
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
    return s.str();
}

std::string idx(const char* array, std::size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

// ---- [1] files ----------------------------------------------------------------

// The same decoding tinygltf applies to a uri before it asks for the file
// ('+' is a space, %XX a byte), so that what is checked is what is read.
std::string uri_decode(const std::string& s) {
    std::string out;
    const auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;  // as tinygltf does
    };
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '+') out += ' ';
        else if (s[i] == '%' && s.size() > i + 2) {
            out += static_cast<char>((hex(s[i + 1]) << 4) | hex(s[i + 2]));
            i += 2;
        } else out += s[i];
    }
    return out;
}

// Whether `real` lies strictly inside `folder` (both resolved paths).
bool inside(const std::string& folder, const std::string& real) {
    const std::string prefix = folder == "/" ? folder : folder + "/";
    return real.size() > prefix.size() && real.compare(0, prefix.size(), prefix) == 0;
}

struct FileGate {
    std::string folder;  // realpath of the model's folder, empty: no external files
    const LoaderLimits* limits = nullptr;
    std::uint64_t total = 0;  // bytes read so far, all files
    std::string last_error;   // for tinygltf's callbacks, which cannot return ours
};

// A regular file inside gate.folder, read whole. `what` names it for messages.
Result<std::vector<std::uint8_t>> read_file_inside(FileGate& gate, const std::string& relative,
                                                   const std::string& what) {
    if (gate.folder.empty()) return error(what + ": external files are not allowed here");
    if (relative.empty()) return error(what + ": the file name is empty");
    if (relative.find('\0') != std::string::npos) return error(what + ": the file name contains a NUL byte");
    if (relative[0] == '/' || relative[0] == '\\') return error(what + ": absolute paths are refused");
    if (relative.find("://") != std::string::npos || relative.rfind("file:", 0) == 0)
        return error(what + ": only relative file names and data: URIs are supported");
    // Lexically first, so that "../x" is refused whether or not it exists.
    int depth = 0;
    for (std::size_t start = 0; start <= relative.size();) {
        const std::size_t slash = std::min(relative.find('/', start), relative.size());
        const std::string part = relative.substr(start, slash - start);
        if (part == "..") {
            if (--depth < 0) return error(what + ": leaves the model's folder");
        } else if (!part.empty() && part != ".") {
            ++depth;
        }
        start = slash + 1;
    }
    const std::string joined = gate.folder + "/" + relative;
    char resolved[PATH_MAX];
    if (!realpath(joined.c_str(), resolved)) {
        if (errno == ENOENT || errno == ENOTDIR) return error(what + ": the file does not exist");
        return error(what + ": cannot be resolved (" + std::strerror(errno) + ")");
    }
    const std::string real = resolved;
    struct stat st{};
    if (stat(real.c_str(), &st) != 0) return error(what + ": cannot be read (" + std::strerror(errno) + ")");
    if (S_ISDIR(st.st_mode)) return error(what + ": is a directory, not a file");
    // Then through symbolic links, which can point anywhere.
    if (!inside(gate.folder, real))
        return error(what + ": resolves outside the model's folder (through a symbolic link)");
    if (!S_ISREG(st.st_mode)) return error(what + ": is not a regular file");
    const auto size = static_cast<std::uint64_t>(st.st_size);
    if (size > gate.limits->max_file_bytes)
        return error(what + ": is " + mib(size) + ", over the limit of " + mib(gate.limits->max_file_bytes) +
                     " (file_bytes)");
    if (gate.total + size > gate.limits->max_total_bytes)
        return error(what + ": the files together exceed " + mib(gate.limits->max_total_bytes) + " (total_bytes)");
    std::ifstream in(real, std::ios::binary);
    std::vector<std::uint8_t> data(static_cast<std::size_t>(size));
    if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(size)))
        return error(what + ": cannot be read");
    gate.total += size;
    return data;
}

// tinygltf's file system, bound to the gate. It finds files by joining the
// model's folder (and ".") with the decoded uri; only paths the gate accepts
// exist, and writing is refused outright.
// tinygltf looks in the model's folder (the base directory we give it), then
// in the working directory ("./" + uri); only the first is ours to serve.
std::optional<std::string> relative_to_gate(const FileGate& gate, const std::string& path) {
    const std::string prefix = gate.folder == "/" ? gate.folder : gate.folder + "/";
    if (gate.folder.empty() || path.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    return path.substr(prefix.size());
}
bool fs_exists(const std::string& path, void* user) {
    auto& gate = *static_cast<FileGate*>(user);
    const auto rel = relative_to_gate(gate, path);
    if (!rel) return false;
    char resolved[PATH_MAX];
    if (!realpath((gate.folder + "/" + *rel).c_str(), resolved)) return false;
    struct stat st{};
    return inside(gate.folder, resolved) && stat(resolved, &st) == 0 && S_ISREG(st.st_mode);
}
std::string fs_expand(const std::string& path, void*) { return path; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto& gate = *static_cast<FileGate*>(user);
    const auto rel = relative_to_gate(gate, path);
    if (!rel) {
        if (err) *err = "outside the model's folder";
        return false;
    }
    auto data = read_file_inside(gate, *rel, "'" + path + "'");
    if (!data) {
        gate.last_error = data.error().message;
        if (err) *err = data.error().message;
        return false;
    }
    *out = std::move(data).value();
    return true;
}
bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing files is not allowed";
    return false;
}

// ---- [2] container -------------------------------------------------------------

std::uint32_t le32(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

bool has_glb_extension(const std::string& name) {
    return name.size() >= 4 && ascii_lower(name.substr(name.size() - 4)) == ".glb";
}

struct Container {
    bool binary = false;
    std::string json;
    std::uint64_t bin_size = 0;  // the BIN chunk's length, 0 when absent
    bool has_bin = false;
    std::uint64_t empty_bin_at = 0;  // where an empty BIN chunk starts (it may be there; tinygltf refuses it)
};

Result<Container> split_container(const std::uint8_t* data, std::size_t size) {
    Container c;
    if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) {
        c.binary = true;
        if (size < 20) return error("GLB: the file is " + std::to_string(size) + " bytes, too short for a GLB header");
        const std::uint32_t version = le32(data + 4), length = le32(data + 8);
        if (version != 2) return error("GLB: version " + std::to_string(version) + " (only 2 is glTF 2.0)");
        if (length != size)
            return error("GLB: the header says " + std::to_string(length) + " bytes, the file has " + std::to_string(size));
        const std::uint64_t json_length = le32(data + 12);
        if (le32(data + 16) != 0x4E4F534Au) return error("GLB: the first chunk is not JSON");
        if (20 + json_length > length)
            return error("GLB: the JSON chunk's length " + std::to_string(json_length) + " runs past the end of the file");
        if (json_length == 0) return error("GLB: the JSON chunk is empty");
        if (json_length % 4 != 0)
            return error("GLB: the JSON chunk's length " + std::to_string(json_length) + " is not a multiple of 4");
        c.json.assign(reinterpret_cast<const char*>(data + 20), static_cast<std::size_t>(json_length));
        std::uint64_t at = 20 + json_length;
        at = (at + 3) & ~std::uint64_t{3};
        if (at + 8 <= length) {
            const std::uint64_t bin_length = le32(data + at);
            if (le32(data + at + 4) == 0x004E4942u) {
                if (at + 8 + bin_length > length)
                    return error("GLB: the BIN chunk's length " + std::to_string(bin_length) + " runs past the end of the file");
                if (bin_length % 4 != 0)
                    return error("GLB: the BIN chunk's length " + std::to_string(bin_length) + " is not a multiple of 4");
                c.has_bin = bin_length > 0;
                c.bin_size = bin_length;
                c.empty_bin_at = bin_length == 0 ? at : 0;
            }
        } else if (at < length && at + 8 > length) {
            return error("GLB: " + std::to_string(length - at) + " stray bytes after the JSON chunk");
        }
    } else {
        c.json.assign(reinterpret_cast<const char*>(data), size);
    }
    return c;
}

// ---- [3] JSON ------------------------------------------------------------------

// Where tinygltf would index an array with a number it never checked.
struct Declared {
    std::vector<std::uint64_t> buffer_bytes;
    std::vector<bool> image_used;  // as a material's base colour texture
    // Per animation, the index in the file of each channel tinygltf keeps (it
    // drops a channel without a sampler, target node or path, and the rest
    // move up): so that messages name the file's own channel.
    std::vector<std::vector<std::size_t>> animation_channels;
    std::vector<std::string> warnings;
};

std::optional<std::uint64_t> uint_field(const Json& o, const char* key) {
    const auto it = o.find(key);
    if (it == o.end() || !it->is_number_unsigned()) return std::nullopt;
    return it->get<std::uint64_t>();
}

// Decoded length of a base64 payload, or empty when it is not base64.
std::optional<std::uint64_t> base64_length(const std::string& s, std::size_t from, std::string* bad) {
    std::size_t n = 0, pad = 0;
    for (std::size_t i = from; i < s.size(); ++i) {
        const char ch = s[i];
        const bool alpha = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
                           ch == '+' || ch == '/';
        if (ch == '=') {
            ++pad;
            continue;
        }
        if (!alpha || pad > 0) {
            *bad = "character '" + std::string(1, ch) + "' at offset " + std::to_string(i - from);
            return std::nullopt;
        }
        ++n;
    }
    if (pad > 2 || (n + pad) % 4 != 0) {
        *bad = "its length is not a multiple of 4";
        return std::nullopt;
    }
    return (n + pad) / 4 * 3 - pad;
}

// tinygltf's list of data URI prefixes; any other "data:" uri it would treat
// as a file name.
constexpr const char* kDataPrefixes[] = {
    "data:application/octet-stream;base64,", "data:image/jpeg;base64,", "data:image/png;base64,",
    "data:image/bmp;base64,", "data:image/gif;base64,", "data:text/plain;base64,",
    "data:application/gltf-buffer;base64,"};

Result<std::uint64_t> check_data_uri(const std::string& uri, const std::string& what) {
    for (const char* prefix : kDataPrefixes) {
        const std::size_t n = std::strlen(prefix);
        if (uri.compare(0, n, prefix) == 0) {
            std::string bad;
            const auto length = base64_length(uri, n, &bad);
            if (!length) return error(what + ": the data URI is not valid base64 (" + bad + ")");
            return *length;
        }
    }
    return error(what + ": unsupported data URI (" + uri.substr(0, std::min<std::size_t>(uri.find(','), 40)) +
                 "); expected base64 with a glTF buffer or image type");
}

Result<Declared> precheck_json(const Json& root, const Container& c, FileGate& gate, const LoaderLimits& limits) {
    if (!root.is_object()) return error("the top level is not a JSON object");

    // Depth and integer ranges, without recursion. tinygltf converts integers
    // to int by truncation and walks "extras" recursively. The stack holds one
    // iterator per level, so memory grows with depth, not with the file, and
    // a value's path is spelt out only for a message.
    struct Level {
        const Json* node;
        Json::const_iterator it;
    };
    std::vector<Level> stack{{&root, root.begin()}};
    const auto path_here = [&]() {
        std::string p;
        for (const Level& l : stack) {
            if (l.it == l.node->end()) continue;
            if (l.node->is_object()) p += (p.empty() ? "" : ".") + l.it.key();
            else p += "[" + std::to_string(l.it - l.node->begin()) + "]";
        }
        return p.empty() ? std::string("JSON") : p;
    };
    while (!stack.empty()) {
        Level& top = stack.back();
        if (top.it == top.node->end()) {
            stack.pop_back();
            if (!stack.empty()) ++stack.back().it;
            continue;
        }
        const Json& v = *top.it;
        if (stack.size() > limits.max_json_depth)
            return error(path_here() + ": nested more than " + std::to_string(limits.max_json_depth) +
                         " levels deep (json_depth)");
        if (v.is_number_integer()) {
            const bool too_big = v.is_number_unsigned() ? v.get<std::uint64_t>() > 0x7fffffffu
                                                        : (v.get<std::int64_t>() < -0x7fffffffll - 1);
            if (too_big) return error(path_here() + ": " + v.dump() + " is out of range");
        } else if (v.is_structured()) {
            stack.push_back({&v, v.begin()});
            continue;  // the parent moves on when this level is done
        }
        ++top.it;
    }

    const auto asset = root.find("asset");
    if (asset == root.end() || !asset->is_object() || !asset->contains("version") || !(*asset)["version"].is_string())
        return error("asset.version: missing (every glTF file has one)");
    const std::string version = (*asset)["version"].get<std::string>();
    if (version.rfind("2.", 0) != 0) return error("asset.version: '" + version + "' is not glTF 2.x");

    if (const auto req = root.find("extensionsRequired"); req != root.end() && req->is_array()) {
        for (const auto& e : *req) {
            const std::string name = e.is_string() ? e.get<std::string>() : e.dump();
            if (name != "KHR_mesh_quantization" && name != "KHR_materials_unlit")
                return error("extensionsRequired: '" + name + "' is not supported");
        }
    }

    Declared d;
    if (const auto buffers = root.find("buffers"); buffers != root.end() && buffers->is_array()) {
        for (std::size_t i = 0; i < buffers->size(); ++i) {
            const Json& b = (*buffers)[i];
            const std::string what = idx("buffers", i);
            if (!b.is_object()) return error(what + ": not an object");
            const auto length = uint_field(b, "byteLength");
            if (!length || *length == 0) return error(what + ".byteLength: missing or not a positive integer");
            if (*length > limits.max_buffer_bytes)
                return error(what + ".byteLength: " + mib(*length) + " is over the limit of " +
                             mib(limits.max_buffer_bytes) + " (buffer_bytes)");
            const auto uri = b.find("uri");
            if (uri == b.end()) {
                if (!c.binary || i != 0) return error(what + ": has no uri (only the first buffer of a .glb may)");
                if (!c.has_bin) return error(what + ": refers to the GLB's BIN chunk, which is missing");
                if (*length > c.bin_size)
                    return error(what + ".byteLength: " + std::to_string(*length) + " is more than the BIN chunk's " +
                                 std::to_string(c.bin_size) + " bytes");
            } else {
                if (!uri->is_string()) return error(what + ".uri: not a string");
                const std::string u = uri->get<std::string>();
                if (u.rfind("data:", 0) == 0) {
                    auto decoded = check_data_uri(u, what + ".uri");
                    if (!decoded) return decoded.error();
                    if (*decoded != *length)
                        return error(what + ".uri: the data URI holds " + std::to_string(*decoded) +
                                     " bytes, byteLength says " + std::to_string(*length));
                } else {
                    auto file = read_file_inside(gate, uri_decode(u), what + ".uri '" + u + "'");
                    if (!file) return file.error();
                    gate.total -= file->size();  // tinygltf reads it again through the gate
                    if (file->size() != *length)
                        return error(what + ".uri '" + u + "': the file has " + std::to_string(file->size()) +
                                     " bytes, byteLength says " + std::to_string(*length));
                }
            }
            d.buffer_bytes.push_back(*length);
        }
    }

    if (const auto accessors = root.find("accessors"); accessors != root.end() && accessors->is_array()) {
        static const char* kTypes[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
        for (std::size_t i = 0; i < accessors->size(); ++i) {
            const Json& a = (*accessors)[i];
            const std::string what = idx("accessors", i);
            if (!a.is_object()) return error(what + ": not an object");
            if (!uint_field(a, "count")) return error(what + ".count: missing or not a non-negative integer");
            const auto type = a.find("type");
            if (type == a.end() || !type->is_string()) return error(what + ".type: missing or not a string");
            const std::string t = type->get<std::string>();
            if (std::none_of(std::begin(kTypes), std::end(kTypes), [&](const char* k) { return t == k; }))
                return error(what + ".type: '" + t + "' is not SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4");
            const auto ct = uint_field(a, "componentType");
            if (!ct || (*ct != 5120 && *ct != 5121 && *ct != 5122 && *ct != 5123 && *ct != 5125 && *ct != 5126))
                return error(what + ".componentType: missing or not a glTF component type");
        }
    }

    std::vector<std::pair<std::uint64_t, std::uint64_t>> views;  // (buffer, end)
    if (const auto bvs = root.find("bufferViews"); bvs != root.end() && bvs->is_array()) {
        for (std::size_t i = 0; i < bvs->size(); ++i) {
            const Json& v = (*bvs)[i];
            const std::string what = idx("bufferViews", i);
            if (!v.is_object()) return error(what + ": not an object");
            const auto buffer = uint_field(v, "buffer");
            if (!buffer) return error(what + ".buffer: missing or not a buffer index");
            if (*buffer >= d.buffer_bytes.size())
                return error(what + ".buffer: " + std::to_string(*buffer) + " is not a buffer (the file has " +
                             std::to_string(d.buffer_bytes.size()) + ")");
            const std::uint64_t offset = uint_field(v, "byteOffset").value_or(0);
            const auto length = uint_field(v, "byteLength");
            if (!length || *length == 0) return error(what + ".byteLength: missing or not a positive integer");
            if (offset + *length > d.buffer_bytes[*buffer])
                return error(what + ": bytes " + std::to_string(offset) + " to " + std::to_string(offset + *length) +
                             " run past the end of buffers[" + std::to_string(*buffer) + "] (" +
                             std::to_string(d.buffer_bytes[*buffer]) + " bytes)");
            if (v.contains("byteStride")) {
                const auto stride = uint_field(v, "byteStride");
                if (!stride || *stride < 4 || *stride > 252 || *stride % 4 != 0)
                    return error(what + ".byteStride: " + v["byteStride"].dump() + " is not a multiple of 4 in [4, 252]");
            }
            views.emplace_back(*buffer, offset + *length);
        }
    }

    if (const auto images = root.find("images"); images != root.end() && images->is_array()) {
        for (std::size_t i = 0; i < images->size(); ++i) {
            const Json& im = (*images)[i];
            const std::string what = idx("images", i);
            if (!im.is_object()) return error(what + ": not an object");
            if (im.contains("bufferView") && im.contains("uri"))
                return error(what + ": has both a uri and a bufferView (only one is allowed)");
            if (const auto bv = im.find("bufferView"); bv != im.end()) {
                if (!bv->is_number_unsigned() || bv->get<std::uint64_t>() >= views.size())
                    return error(what + ".bufferView: " + bv->dump() + " is not a bufferView");
            } else if (const auto uri = im.find("uri"); uri != im.end() && uri->is_string()) {
                const std::string u = uri->get<std::string>();
                if (u.rfind("data:", 0) == 0) {
                    auto decoded = check_data_uri(u, what + ".uri");
                    if (!decoded) return decoded.error();
                    if (*decoded == 0) return error(what + ".uri: the data URI is empty");
                } else {
                    auto file = read_file_inside(gate, uri_decode(u), what + ".uri '" + u + "'");
                    if (!file) return file.error();
                    gate.total -= file->size();
                }
            } else {
                return error(what + ": has neither a uri nor a bufferView");
            }
        }
    }
    // Images worth decoding: those a material's base colour texture shows.
    if (const auto images = root.find("images"); images != root.end() && images->is_array())
        d.image_used.assign(images->size(), false);
    const auto textures = root.find("textures");
    if (const auto materials = root.find("materials"); materials != root.end() && materials->is_array() &&
                                                       textures != root.end() && textures->is_array()) {
        for (const Json& m : *materials) {
            if (!m.is_object() || !m.contains("pbrMetallicRoughness")) continue;
            const Json& pbr = m["pbrMetallicRoughness"];
            if (!pbr.is_object() || !pbr.contains("baseColorTexture") || !pbr["baseColorTexture"].is_object()) continue;
            const auto ti = uint_field(pbr["baseColorTexture"], "index");
            if (!ti || *ti >= textures->size() || !(*textures)[*ti].is_object()) continue;
            const auto source = uint_field((*textures)[*ti], "source");
            if (source && *source < d.image_used.size()) d.image_used[*source] = true;
        }
    }
    // Animations: a sampler without input or output would make tinygltf
    // refuse the whole file in its own words; a channel it would drop is
    // named here.
    if (const auto animations = root.find("animations"); animations != root.end() && animations->is_array()) {
        for (std::size_t a = 0; a < animations->size(); ++a) {
            const Json& anim = (*animations)[a];
            d.animation_channels.emplace_back();
            if (!anim.is_object()) return error(idx("animations", a) + ": is not an object");
            if (const auto samplers = anim.find("samplers"); samplers != anim.end() && samplers->is_array())
                for (std::size_t k = 0; k < samplers->size(); ++k) {
                    const Json& smp = (*samplers)[k];
                    const std::string what = idx("animations", a) + "." + idx("samplers", k);
                    if (!smp.is_object()) return error(what + ": is not an object");
                    for (const char* field : {"input", "output"})
                        if (!uint_field(smp, field)) return error(what + ": has no " + field + " accessor");
                }
            if (const auto channels = anim.find("channels"); channels != anim.end() && channels->is_array())
                for (std::size_t k = 0; k < channels->size(); ++k) {
                    const Json& ch = (*channels)[k];
                    const bool kept = ch.is_object() && uint_field(ch, "sampler") && ch.contains("target") &&
                                      ch["target"].is_object() && uint_field(ch["target"], "node") &&
                                      ch["target"].contains("path") && ch["target"]["path"].is_string();
                    if (kept)
                        d.animation_channels.back().push_back(k);
                    else
                        d.warnings.push_back(idx("animations", a) + "." + idx("channels", k) +
                                             ": has no sampler, target node or target path; ignored");
                }
        }
    }
    return d;
}

// ---- [4] images through tinygltf ----------------------------------------------

struct ImageContext {
    const LoadOptions* options;
    std::vector<bool> used;           // from precheck_json
    std::uint64_t decoded_bytes = 0;  // counted against total_bytes
    std::vector<std::string> warnings;
};

bool load_image(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                const unsigned char* bytes, int size, void* user) {
    auto& ctx = *static_cast<ImageContext*>(user);
    const LoaderLimits& lim = ctx.options->limits;
    const std::string what = idx("images", static_cast<std::size_t>(index));
    int w = 0, h = 0, channels = 0;
    if (size > 0) {
        if (const std::string problem = png_problem(bytes, static_cast<std::size_t>(size)); !problem.empty()) {
            ctx.warnings.push_back(what + ": " + problem + "; drawn without it");
            return true;
        }
    }
    if (size <= 0 || !stbi_info_from_memory(bytes, size, &w, &h, &channels)) {
        ctx.warnings.push_back(what + ": not an image that can be decoded (PNG, JPEG, BMP, GIF); drawn without it");
        return true;
    }
    if (w <= 0 || h <= 0 || static_cast<std::uint32_t>(w) > lim.max_image_side ||
        static_cast<std::uint32_t>(h) > lim.max_image_side ||
        static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > lim.max_image_pixels) {
        if (err)
            *err = what + ": " + std::to_string(w) + "x" + std::to_string(h) +
                   " is over the image limits (image_side, image_pixels)";
        return false;
    }
    image->width = w;
    image->height = h;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    const auto i = static_cast<std::size_t>(index);
    if (!ctx.options->decode_images || i >= ctx.used.size() || !ctx.used[i]) return true;
    const std::uint64_t bytes_needed = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) * 4;
    if (ctx.decoded_bytes + bytes_needed > lim.max_total_bytes) {
        if (err) *err = what + ": decoding it would exceed " + mib(lim.max_total_bytes) + " of pixels in all (total_bytes)";
        return false;
    }
    ctx.decoded_bytes += bytes_needed;
    int dw = 0, dh = 0, dc = 0;
    unsigned char* pixels = stbi_load_from_memory(bytes, size, &dw, &dh, &dc, 4);
    if (!pixels || dw != w || dh != h) {
        stbi_image_free(pixels);
        ctx.warnings.push_back(what + ": cannot be decoded (" + std::string(stbi_failure_reason() ? stbi_failure_reason() : "unknown") +
                               "); drawn without it");
        image->width = image->height = 0;
        return true;
    }
    image->image.assign(pixels, pixels + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    stbi_image_free(pixels);
    return true;
}

// ---- [5] extraction ------------------------------------------------------------

int component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;  // matrices are not vertex data we read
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
            return normalized ? std::max(static_cast<float>(v) / 127.0f, -1.0f) : static_cast<float>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? static_cast<float>(p[0]) / 255.0f : static_cast<float>(p[0]);
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(static_cast<float>(v) / 32767.0f, -1.0f) : static_cast<float>(v);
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
        default: return 0.0f;
    }
}

std::uint32_t read_index(const std::uint8_t* p, int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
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

    Result<Span> view_span(int view, std::uint64_t offset, std::uint64_t count, std::uint64_t element,
                           std::uint64_t stride, const std::string& what) const {
        if (view < 0 || static_cast<std::size_t>(view) >= g_.bufferViews.size())
            return error(what + ": bufferView " + std::to_string(view) + " does not exist");
        const tinygltf::BufferView& bv = g_.bufferViews[static_cast<std::size_t>(view)];
        if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= g_.buffers.size())
            return error(idx("bufferViews", static_cast<std::size_t>(view)) + ": buffer " + std::to_string(bv.buffer) + " does not exist");
        const auto& data = g_.buffers[static_cast<std::size_t>(bv.buffer)].data;
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
            return error(idx("bufferViews", static_cast<std::size_t>(view)) + ": runs past the end of its buffer");
        if (stride == 0) stride = element;
        if (stride < element)
            return error(what + ": byteStride " + std::to_string(stride) + " is less than the element size " +
                         std::to_string(element));
        // The last element ends at offset + stride * (count - 1) + element;
        // count <= 2^31 and stride <= 252, so 64 bits cannot overflow here.
        const std::uint64_t end = offset + stride * (count - 1) + element;
        if (end > bv.byteLength)
            return error(what + ": reads " + std::to_string(end - bv.byteLength) + " bytes past the end of bufferViews[" +
                         std::to_string(view) + "]");
        return Span{data.data() + bv.byteOffset + offset, stride};
    }

    // Reads accessors[index] as `count * components` floats.
    Result<std::vector<float>> floats(int index, int want_components_min, int want_components_max,
                                      const std::string& what, int* components_out = nullptr) const {
        const std::string name = what + " (" + idx("accessors", static_cast<std::size_t>(std::max(index, 0))) + ")";
        if (index < 0 || static_cast<std::size_t>(index) >= g_.accessors.size())
            return error(what + ": accessor " + std::to_string(index) + " does not exist");
        const tinygltf::Accessor& a = g_.accessors[static_cast<std::size_t>(index)];
        const int csize = component_size(a.componentType);
        const int comps = component_count(a.type);
        if (csize == 0) return error(name + ": componentType " + std::to_string(a.componentType) + " is not valid");
        if (comps == 0) {
            const char* type = a.type == TINYGLTF_TYPE_MAT2 ? "MAT2" : a.type == TINYGLTF_TYPE_MAT3 ? "MAT3" : "MAT4";
            return error(name + ": is " + type + "; vertex attributes are SCALAR or VEC2 to VEC4");
        }
        if (comps < want_components_min || comps > want_components_max)
            return error(name + ": has " + std::to_string(comps) + " components per element, expected " +
                         std::to_string(want_components_min) +
                         (want_components_max != want_components_min ? " to " + std::to_string(want_components_max) : ""));
        if (a.count == 0) return error(name + ": count is 0");
        if (a.count > o_.limits.max_vertices)
            return error(name + ": count " + std::to_string(a.count) + " is over the limit of " +
                         std::to_string(o_.limits.max_vertices) + " (vertices)");
        if (components_out) *components_out = comps;
        if (a.bufferView < -1) return error(name + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
        const std::uint64_t element = static_cast<std::uint64_t>(csize) * static_cast<std::uint64_t>(comps);
        // Every range is checked before the output is allocated.
        std::optional<Span> span;
        if (a.bufferView >= 0) {
            const std::size_t stride = static_cast<std::size_t>(a.bufferView) < g_.bufferViews.size()
                                           ? g_.bufferViews[static_cast<std::size_t>(a.bufferView)].byteStride : 0;
            auto s = view_span(a.bufferView, a.byteOffset, a.count, element, stride, name);
            if (!s) return s.error();
            span = *s;
        } else if (static_cast<std::uint64_t>(a.count) * element > o_.limits.max_buffer_bytes) {
            // Zeros from nowhere: as large as a buffer may be, and no larger.
            return error(name + ": " + std::to_string(a.count) + " elements without a bufferView exceed " +
                         mib(o_.limits.max_buffer_bytes) + " (buffer_bytes)");
        }
        std::vector<float> out(static_cast<std::size_t>(a.count) * static_cast<std::size_t>(comps), 0.0f);
        if (span) {
            for (std::size_t i = 0; i < a.count; ++i)
                for (int c = 0; c < comps; ++c)
                    out[i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] =
                        read_component(span->first + span->stride * i + static_cast<std::size_t>(c * csize), a.componentType, a.normalized);
        }
        if (a.sparse.isSparse) {
            const auto& s = a.sparse;
            if (s.count <= 0 || static_cast<std::size_t>(s.count) > a.count)
                return error(name + ": sparse.count " + std::to_string(s.count) + " is not in [1, count]");
            const int isize = component_size(s.indices.componentType);
            if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                return error(name + ": sparse.indices.componentType is not an unsigned integer type");
            if (s.indices.byteOffset < 0 || s.values.byteOffset < 0) return error(name + ": sparse byteOffset is negative");
            auto ispan = view_span(s.indices.bufferView, static_cast<std::uint64_t>(s.indices.byteOffset),
                                   static_cast<std::uint64_t>(s.count), static_cast<std::uint64_t>(isize), 0, name + " sparse.indices");
            if (!ispan) return ispan.error();
            auto vspan = view_span(s.values.bufferView, static_cast<std::uint64_t>(s.values.byteOffset),
                                   static_cast<std::uint64_t>(s.count), element, 0, name + " sparse.values");
            if (!vspan) return vspan.error();
            for (std::size_t k = 0; k < static_cast<std::size_t>(s.count); ++k) {
                const std::uint32_t target = read_index(ispan->first + ispan->stride * k, s.indices.componentType);
                if (target >= a.count)
                    return error(name + ": sparse index " + std::to_string(target) + " is out of range (count " +
                                 std::to_string(a.count) + ")");
                for (int c = 0; c < comps; ++c)
                    out[target * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] =
                        read_component(vspan->first + vspan->stride * k + static_cast<std::size_t>(c * csize), a.componentType, a.normalized);
            }
        } else if (a.bufferView < 0) {
            // No bufferView and not sparse: all zeros, as the specification says.
        }
        for (float f : out)
            if (!std::isfinite(f)) return error(name + ": holds a NaN or infinite value");
        return out;
    }

    Result<std::vector<std::uint32_t>> indices(int index, std::size_t vertex_count, const std::string& what) const {
        const std::string name = what + " (" + idx("accessors", static_cast<std::size_t>(std::max(index, 0))) + ")";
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
        const std::size_t stride = static_cast<std::size_t>(a.bufferView) < g_.bufferViews.size()
                                       ? g_.bufferViews[static_cast<std::size_t>(a.bufferView)].byteStride : 0;
        auto span = view_span(a.bufferView, a.byteOffset, a.count, static_cast<std::uint64_t>(csize), stride, name);
        if (!span) return span.error();
        std::vector<std::uint32_t> out(a.count);
        for (std::size_t i = 0; i < a.count; ++i) {
            out[i] = read_index(span->first + span->stride * i, a.componentType);
            if (out[i] >= vertex_count)
                return error(name + ": index " + std::to_string(out[i]) + " at position " + std::to_string(i) +
                             " is out of range (the primitive has " + std::to_string(vertex_count) + " vertices)");
        }
        return out;
    }

private:
    const tinygltf::Model& g_;
    const LoadOptions& o_;
};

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
            for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[static_cast<std::size_t>(c * 4 + r)];  // column-major
        return m;
    }
    Vec3 t{0, 0, 0}, s{1, 1, 1};
    Quat q = Quat::identity();
    if (!n.translation.empty()) {
        if (n.translation.size() != 3 || !finite(n.translation)) *problem = what + ".translation: needs 3 finite numbers";
        else t = {n.translation[0], n.translation[1], n.translation[2]};
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3 || !finite(n.scale)) *problem = what + ".scale: needs 3 finite numbers";
        else s = {n.scale[0], n.scale[1], n.scale[2]};
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4 || !finite(n.rotation)) *problem = what + ".rotation: needs 4 finite numbers";
        else {
            q = {n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]};  // glTF stores x, y, z, w
            if (!(norm(q) > 0)) *problem = what + ".rotation: the zero quaternion is not a rotation";
            else q = normalized(q);
        }
    }
    Mat3 rs = to_matrix(q);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rs(i, j) *= s[j];
    return Mat4::affine(rs, t);
}

Vec3f unit_or(Vec3 v, Vec3f fallback) {
    const auto u = unit_vector(v);
    if (!u) return fallback;
    return {static_cast<float>(u->x), static_cast<float>(u->y), static_cast<float>(u->z)};
}

struct Instance {
    int node;
    int mesh;
    Mat4 transform;
};

Result<Model> extract(const tinygltf::Model& g, const LoadOptions& o, const Declared& declared, Model m) {
    const Extractor ex(g, o);

    // Scene and nodes: an explicit stack, a depth limit, and a check that the
    // hierarchy is a tree (no cycles, one parent each).
    int scene = o.scene.value_or(g.defaultScene >= 0 ? g.defaultScene : 0);
    std::vector<int> roots;
    if (g.scenes.empty()) {
        if (o.scene) return error("scenes: the file has no scenes, so scene " + std::to_string(*o.scene) + " does not exist");
        m.warnings.push_back("scenes: the file has none; drawing every root node");
        std::vector<bool> child(g.nodes.size(), false);
        for (const auto& n : g.nodes)
            for (int c : n.children)
                if (c >= 0 && static_cast<std::size_t>(c) < g.nodes.size()) child[static_cast<std::size_t>(c)] = true;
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

    std::vector<int> parent(g.nodes.size(), -1);
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
        for (int c : g.nodes[i].children) {
            if (c < 0 || static_cast<std::size_t>(c) >= g.nodes.size())
                return error(idx("nodes", i) + ".children: " + std::to_string(c) + " is not a node");
            if (static_cast<std::size_t>(c) == i) return error(idx("nodes", i) + ": is its own child");
            if (parent[static_cast<std::size_t>(c)] >= 0 && parent[static_cast<std::size_t>(c)] != static_cast<int>(i))
                return error(idx("nodes", static_cast<std::size_t>(c)) + ": has two parents, " +
                             idx("nodes", static_cast<std::size_t>(parent[static_cast<std::size_t>(c)])) + " and " + idx("nodes", i));
            parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
        }
    }
    // A cycle would make every node on it have a parent; walk up from each.
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
        std::size_t steps = 0;
        for (int p = parent[i]; p >= 0; p = parent[static_cast<std::size_t>(p)]) {
            if (static_cast<std::size_t>(p) == i || ++steps > g.nodes.size())
                return error(idx("nodes", i) + ": is its own ancestor (the node hierarchy has a cycle)");
        }
    }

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
            return error(idx("scenes", static_cast<std::size_t>(std::max(scene, 0))) + ".nodes: " + std::to_string(*it) + " is not a node");
        stack.push_back({*it, Mat4::identity(), 1});
    }
    while (!stack.empty()) {
        const Frame f = stack.back();
        stack.pop_back();
        const auto ni = static_cast<std::size_t>(f.node);
        if (visited[ni]) return error(idx("nodes", ni) + ": appears twice in the scene");
        visited[ni] = true;
        if (f.depth > o.limits.max_node_depth)
            return error(idx("nodes", ni) + ": nested more than " + std::to_string(o.limits.max_node_depth) + " deep (node_depth)");
        const tinygltf::Node& n = g.nodes[ni];
        std::string problem;
        const Mat4 world = f.parent * node_matrix(n, idx("nodes", ni), &problem);
        if (!problem.empty()) return error(problem);
        ++m.node_count;
        if (n.mesh >= 0) {
            if (static_cast<std::size_t>(n.mesh) >= g.meshes.size())
                return error(idx("nodes", ni) + ".mesh: " + std::to_string(n.mesh) + " is not a mesh");
            if (instances.size() >= o.limits.max_instances)
                return error("nodes: more than " + std::to_string(o.limits.max_instances) + " mesh instances (instances)");
            instances.push_back({f.node, n.mesh, world});
        } else if (n.mesh < -1) {
            return error(idx("nodes", ni) + ".mesh: " + std::to_string(n.mesh) + " is not a mesh");
        }
        if (n.skin >= 0) m.warnings.push_back(idx("nodes", ni) + ": skinning is ignored; drawn in its bind pose");
        for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.push_back({*c, world, f.depth + 1});
    }

    // Materials and the textures they use.
    std::map<int, int> texture_of;  // glTF texture index -> Model::textures index
    for (std::size_t i = 0; i < g.materials.size(); ++i) {
        const tinygltf::Material& gm = g.materials[i];
        Material mat;
        mat.name = gm.name;
        const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
        if (f.size() == 4 && std::all_of(f.begin(), f.end(), [](double x) { return std::isfinite(x); }))
            for (int k = 0; k < 4; ++k) mat.base_color[static_cast<std::size_t>(k)] = static_cast<float>(std::clamp(f[static_cast<std::size_t>(k)], 0.0, 1.0));
        else if (!f.empty())
            return error(idx("materials", i) + ".pbrMetallicRoughness.baseColorFactor: needs 4 finite numbers");
        mat.double_sided = gm.doubleSided;
        mat.blend = gm.alphaMode == "BLEND";
        const int ti = gm.pbrMetallicRoughness.baseColorTexture.index;
        if (ti >= 0) {
            if (static_cast<std::size_t>(ti) >= g.textures.size())
                return error(idx("materials", i) + ".pbrMetallicRoughness.baseColorTexture.index: " + std::to_string(ti) + " is not a texture");
            const tinygltf::Texture& gt = g.textures[static_cast<std::size_t>(ti)];
            if (gt.source >= 0 && static_cast<std::size_t>(gt.source) >= g.images.size())
                return error(idx("textures", static_cast<std::size_t>(ti)) + ".source: " + std::to_string(gt.source) + " is not an image");
            if (gt.sampler >= 0 && static_cast<std::size_t>(gt.sampler) >= g.samplers.size())
                return error(idx("textures", static_cast<std::size_t>(ti)) + ".sampler: " + std::to_string(gt.sampler) + " is not a sampler");
            const bool usable = gt.source >= 0 && !g.images[static_cast<std::size_t>(gt.source)].image.empty();
            if (usable) {
                auto [it, fresh] = texture_of.emplace(ti, static_cast<int>(m.textures.size()));
                if (fresh) {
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
                    m.textures.push_back(std::move(t));
                }
                mat.base_color_texture = it->second;
                mat.base_color_texcoord = std::max(0, gm.pbrMetallicRoughness.baseColorTexture.texCoord);
            } else if (o.decode_images) {
                m.warnings.push_back(idx("materials", i) + ": its base colour texture has no decodable image; drawn without it");
            }
        }
        m.materials.push_back(std::move(mat));
    }

    // Count before allocating: the caps apply to what flattening will create.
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
            if (pos == p.attributes.end() || pos->second < 0 || static_cast<std::size_t>(pos->second) >= g.accessors.size()) continue;
            const std::uint64_t count = g.accessors[static_cast<std::size_t>(pos->second)].count;
            const std::uint64_t idxs = (p.indices >= 0 && static_cast<std::size_t>(p.indices) < g.accessors.size())
                                           ? g.accessors[static_cast<std::size_t>(p.indices)].count : count;
            const bool computed_normals = !p.attributes.count("NORMAL");
            planned_vertices += computed_normals ? 3 * idxs : count;
            planned_indices += 3 * idxs;
            if (planned_vertices > o.limits.max_vertices)
                return error("meshes: the scene needs more than " + std::to_string(o.limits.max_vertices) + " vertices (vertices)");
            if (planned_indices > o.limits.max_indices)
                return error("meshes: the scene needs more than " + std::to_string(o.limits.max_indices) + " indices (indices)");
        }
    }

    for (const Instance& inst : instances) {
        const tinygltf::Mesh& mesh = g.meshes[static_cast<std::size_t>(inst.mesh)];
        const Mat3 linear = inst.transform.upper3x3();
        const bool mirrored = linear.determinant() < 0;
        // The cofactor is det(M) M^-T: for a mirror its sign turns the
        // normals inward, so it is negated back.
        const Mat3 normal_matrix = (mirrored ? -1.0 : 1.0) * cofactor(linear);
        if (!mesh.primitives.empty() && mesh.primitives.front().targets.size() > 0)
            m.warnings.push_back(idx("meshes", static_cast<std::size_t>(inst.mesh)) + ": morph targets are ignored");
        for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const tinygltf::Primitive& gp = mesh.primitives[pi];
            const std::string what = idx("meshes", static_cast<std::size_t>(inst.mesh)) + "." + idx("primitives", pi);
            const int mode = gp.mode < 0 ? TINYGLTF_MODE_TRIANGLES : gp.mode;
            if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
                mode == TINYGLTF_MODE_LINE_STRIP) {
                m.warnings.push_back(what + ": mode " + std::to_string(mode) + " (points or lines) is not drawn");
                continue;
            }
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
                return error(what + ".mode: " + std::to_string(mode) + " is not a glTF primitive mode");
            const auto pos = gp.attributes.find("POSITION");
            if (pos == gp.attributes.end()) {
                m.warnings.push_back(what + ": has no POSITION attribute; not drawn");
                continue;
            }
            if (gp.material >= 0 && static_cast<std::size_t>(gp.material) >= m.materials.size())
                return error(what + ".material: " + std::to_string(gp.material) + " is not a material");
            if (gp.material < -1) return error(what + ".material: " + std::to_string(gp.material) + " is not a material");

            auto positions = ex.floats(pos->second, 3, 3, what + ".attributes.POSITION");
            if (!positions) return positions.error();
            const std::size_t n = positions->size() / 3;

            std::vector<float> normals;
            if (const auto it = gp.attributes.find("NORMAL"); it != gp.attributes.end()) {
                auto r = ex.floats(it->second, 3, 3, what + ".attributes.NORMAL");
                if (!r) return r.error();
                if (r->size() != positions->size()) return error(what + ".attributes.NORMAL: count differs from POSITION's");
                normals = std::move(r).value();
            }
            std::vector<float> colors;
            int color_components = 4;
            if (const auto it = gp.attributes.find("COLOR_0"); it != gp.attributes.end()) {
                auto r = ex.floats(it->second, 3, 4, what + ".attributes.COLOR_0", &color_components);
                if (!r) return r.error();
                if (r->size() / static_cast<std::size_t>(color_components) != n) return error(what + ".attributes.COLOR_0: count differs from POSITION's");
                colors = std::move(r).value();
            }
            Primitive prim;
            prim.material = gp.material;
            prim.source = what + " under " + idx("nodes", static_cast<std::size_t>(inst.node));
            std::vector<float> uvs;
            if (gp.material >= 0) {
                const Material& mat = m.materials[static_cast<std::size_t>(gp.material)];
                if (mat.base_color_texture >= 0) {
                    const std::string name = "TEXCOORD_" + std::to_string(mat.base_color_texcoord);
                    if (const auto it = gp.attributes.find(name); it != gp.attributes.end()) {
                        auto r = ex.floats(it->second, 2, 2, what + ".attributes." + name);
                        if (!r) return r.error();
                        if (r->size() / 2 != n) return error(what + ".attributes." + name + ": count differs from POSITION's");
                        uvs = std::move(r).value();
                    } else {
                        m.warnings.push_back(what + ": its material has a texture but the primitive has no " + name);
                    }
                }
            }

            std::vector<std::uint32_t> list;  // as authored, before winding fixes
            if (gp.indices >= 0) {
                auto r = ex.indices(gp.indices, n, what + ".indices");
                if (!r) return r.error();
                list = std::move(r).value();
            } else if (gp.indices < -1) {
                return error(what + ".indices: " + std::to_string(gp.indices) + " is not an accessor");
            } else {
                list.resize(n);
                for (std::size_t i = 0; i < n; ++i) list[i] = static_cast<std::uint32_t>(i);
            }
            // Strips and fans as triangle lists, keeping glTF's winding
            // (specification 3.7.2.1).
            std::vector<std::uint32_t> tris;
            if (mode == TINYGLTF_MODE_TRIANGLES) {
                if (list.size() % 3 != 0) m.warnings.push_back(what + ": index count is not a multiple of 3; the rest is ignored");
                tris.assign(list.begin(), list.begin() + static_cast<std::ptrdiff_t>(list.size() / 3 * 3));
            } else if (list.size() >= 3) {
                for (std::size_t i = 0; i + 2 < list.size(); ++i) {
                    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                        const bool odd = i % 2 == 1;
                        tris.insert(tris.end(), {list[i], list[i + (odd ? 2 : 1)], list[i + (odd ? 1 : 2)]});
                    } else {
                        tris.insert(tris.end(), {list[i + 1], list[i + 2], list[0]});
                    }
                }
            }
            if (mirrored)
                for (std::size_t t = 0; t < tris.size(); t += 3) std::swap(tris[t + 1], tris[t + 2]);

            const auto world_position = [&](std::size_t v) {
                return inst.transform.transform_point({static_cast<double>((*positions)[3 * v]), static_cast<double>((*positions)[3 * v + 1]), static_cast<double>((*positions)[3 * v + 2])});
            };
            const auto to_f = [](Vec3 p) { return Vec3f{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}; };
            const auto color_of = [&](std::size_t v) {
                Vec4f c{1, 1, 1, 1};
                for (int k = 0; k < color_components; ++k) c[static_cast<std::size_t>(k)] = colors[v * static_cast<std::size_t>(color_components) + static_cast<std::size_t>(k)];
                return c;
            };
            if (!normals.empty()) {
                prim.positions.resize(n);
                prim.normals.resize(n);
                for (std::size_t v = 0; v < n; ++v) {
                    prim.positions[v] = to_f(world_position(v));
                    const Vec3 nn{static_cast<double>(normals[3 * v]), static_cast<double>(normals[3 * v + 1]), static_cast<double>(normals[3 * v + 2])};
                    prim.normals[v] = unit_or(normal_matrix * nn, {0, 1, 0});
                }
                if (!colors.empty())
                    for (std::size_t v = 0; v < n; ++v) prim.colors.push_back(color_of(v));
                if (!uvs.empty())
                    for (std::size_t v = 0; v < n; ++v) prim.texcoords.push_back({uvs[2 * v], uvs[2 * v + 1]});
                prim.indices = std::move(tris);
            } else {
                // No normals: flat ones, which needs a vertex per corner
                // (specification 3.7.2.1: "client implementations MUST
                // calculate flat normals").
                for (std::size_t t = 0; t < tris.size(); t += 3) {
                    const Vec3 a = world_position(tris[t]), b = world_position(tris[t + 1]), c = world_position(tris[t + 2]);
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
            for (const Vec3f& p : prim.positions)
                if (!is_finite(p)) return error(prim.source + ": a transformed position is not finite");
            if (prim.indices.empty()) {
                m.warnings.push_back(what + ": has no triangles");
                continue;
            }
            m.primitives.push_back(std::move(prim));
        }
    }

    // Bounds, then the placement.
    bool any = false;
    Bounds b;
    for (const Primitive& p : m.primitives)
        for (const Vec3f& v : p.positions) {
            const Vec3 d{static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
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
                v = {static_cast<float>((static_cast<double>(v.x) - c.x) * s), static_cast<float>((static_cast<double>(v.y) - c.y) * s),
                     static_cast<float>((static_cast<double>(v.z) - c.z) * s)};
        m.bounds = {s * (b.min - c), s * (b.max - c)};
    }

    const AccessorReader read = [&](int accessor, int components, const std::string& what) {
        return ex.floats(accessor, components, components, what);
    };
    auto animations = extract_animations(g, declared.animation_channels, read, o.limits.max_animation_keys, m.warnings);
    if (!animations) return animations.error();
    m.animations = std::move(animations).value();
    return m;
}

void add_warnings(Model& m, const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (!line.empty()) m.warnings.push_back(line);
}

}  // namespace

Result<Model> load_gltf_from_memory(const std::uint8_t* data, std::size_t size, const std::string& name,
                                    const std::string& folder, const LoadOptions& options) {
    const auto fail = [&](const Error& e) { return Error{name + ": " + e.message}; };
    if (size > options.limits.max_file_bytes)
        return Error{name + ": is " + mib(size) + ", over the limit of " + mib(options.limits.max_file_bytes) + " (file_bytes)"};
    if (size == 0) return Error{name + ": the file is empty"};

    FileGate gate;
    gate.limits = &options.limits;
    gate.total = size;
    if (!folder.empty()) {
        char resolved[PATH_MAX];
        if (!realpath(folder.c_str(), resolved)) return Error{name + ": its folder cannot be resolved"};
        gate.folder = resolved;
    }

    auto container = split_container(data, size);
    if (!container) return fail(container.error());
    const Json root = Json::parse(container->json, nullptr, /*allow_exceptions=*/false);
    if (root.is_discarded()) {
        if (container->binary) return Error{name + ": not valid JSON in the GLB's JSON chunk"};
        // A .glb that is neither: say what a GLB must start with, not only
        // that the JSON it was then read as is broken.
        if (has_glb_extension(name))
            return Error{name + ": not a GLB (it does not start with the bytes 'glTF') and not glTF JSON either"};
        return Error{name + ": not valid JSON"};
    }
    auto declared = precheck_json(root, *container, gate, options.limits);
    if (!declared) return fail(declared.error());

    tinygltf::TinyGLTF loader;
    tinygltf::FsCallbacks fs{&fs_exists, &fs_expand, &fs_read, &fs_write, &gate};
    loader.SetFsCallbacks(fs);
    ImageContext images{&options, declared->image_used, 0, {}};
    loader.SetImageLoader(&load_image, &images);
    tinygltf::Model g;
    std::string err, warn;
    const std::string base = gate.folder.empty() ? std::string("/nonexistent-attitude-folder") : gate.folder;
    bool ok = false;
    std::vector<std::uint8_t> trimmed;
    if (container->empty_bin_at) {
        // An empty BIN chunk is allowed (the specification says it SHOULD be
        // left out); tinygltf refuses it, so it gets the file without it.
        trimmed.assign(data, data + container->empty_bin_at);
        const auto n = static_cast<std::uint32_t>(trimmed.size());
        for (int k = 0; k < 4; ++k) trimmed[static_cast<std::size_t>(8 + k)] = static_cast<std::uint8_t>(n >> (8 * k));
        data = trimmed.data();
        size = trimmed.size();
    }
    try {
        if (container->binary)
            ok = loader.LoadBinaryFromMemory(&g, &err, &warn, data, static_cast<unsigned int>(size), base);
        else
            ok = loader.LoadASCIIFromString(&g, &err, &warn, container->json.data(),
                                            static_cast<unsigned int>(container->json.size()), base);
    } catch (const std::exception& e) {
        return Error{name + ": " + e.what()};
    }
    if (!ok) {
        std::string first = !gate.last_error.empty() ? gate.last_error : err;
        while (!first.empty() && (first.back() == '\n' || first.back() == ' ')) first.pop_back();
        if (first.empty()) first = "tinygltf could not parse it";
        return Error{name + ": " + first};
    }

    Model m;
    m.path = name;
    add_warnings(m, warn);
    for (auto& w : images.warnings) m.warnings.push_back(std::move(w));
    for (const auto& w : declared->warnings) m.warnings.push_back(w);
    auto out = extract(g, options, *declared, std::move(m));
    if (!out) return fail(out.error());
    return out;
}

Result<Model> load_gltf(const std::string& path, const LoadOptions& options) {
    struct stat st{};
    if (stat(path.c_str(), &st) != 0) return Error{path + ": " + std::strerror(errno)};
    if (!S_ISREG(st.st_mode)) return Error{path + ": is not a regular file"};
    if (static_cast<std::uint64_t>(st.st_size) > options.limits.max_file_bytes)
        return Error{path + ": is " + mib(static_cast<std::uint64_t>(st.st_size)) + ", over the limit of " +
                     mib(options.limits.max_file_bytes) + " (file_bytes)"};
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{path + ": cannot be opened"};
    std::vector<std::uint8_t> data(static_cast<std::size_t>(st.st_size));
    if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size())))
        return Error{path + ": cannot be read"};
    const std::size_t slash = path.find_last_of('/');
    const std::string folder = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    return load_gltf_from_memory(data.data(), data.size(), path, folder, options);
}

}  // namespace attitude::model
