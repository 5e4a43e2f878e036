// glTF loading, in the order the bytes are trusted:
//
//   [1] files      read_file_inside(): regular files inside the model's folder
//                  only, after resolving "..", percent-encoding and symbolic
//                  links; capped in size
//   [2] container  split_container(): the GLB header and chunk lengths
//   [3] JSON       precheck_json(): depth, integer ranges, and everything
//                  tinygltf 2.7.0 reads without checking: buffer sources and
//                  sizes, bufferView ranges, image sources
//   [4] tinygltf   parses into tinygltf::Model through our file callbacks,
//                  images decoded by load_image() after their size checks
//   [5] extract    extract_model() (gltf_loader_extract.cpp): accessors,
//                  indices, nodes, materials and textures, each range
//                  checked before it is read, into model::Model; the
//                  animations' rotation channels (gltf_animations.cpp)
//
// Then load_gltf_from_memory() runs the steps in that order, and
// load_gltf() reads the file for it.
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
#include "model/gltf_loader_extract.hpp"
#include "model/png_guard.hpp"
#include "model/tinygltf.hpp"

namespace attitude::model {

std::size_t Model::vertex_count() const {
    std::size_t n = 0;
    for (const auto& p : primitives)
        n += p.positions.size();
    return n;
}

std::size_t Model::triangle_count() const {
    std::size_t n = 0;
    for (const auto& p : primitives)
        n += p.indices.size() / 3;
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
        {"image_side",
         [&] {
             limits.max_image_side =
                 static_cast<std::uint32_t>(std::min<unsigned long long>(value, UINT32_MAX));
         }},
        {"json_depth",
         [&] {
             limits.max_json_depth =
                 static_cast<std::uint32_t>(std::min<unsigned long long>(value, 100000));
         }},
        {"node_depth",
         [&] {
             limits.max_node_depth =
                 static_cast<std::uint32_t>(std::min<unsigned long long>(value, 100000));
         }},
        {"instances", [&] { limits.max_instances = value; }},
        {"animation_keys", [&] { limits.max_animation_keys = value; }},
    };
    const auto it = setters.find(name);
    if (it == setters.end())
        return error(
            "'" + name +
            "': unknown limit (file_bytes buffer_bytes total_bytes vertices indices image_pixels "
            "image_side json_depth node_depth instances animation_keys)");
    it->second();
    return true;
}

namespace {

using Json = nlohmann::json;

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
        if (s[i] == '+')
            out += ' ';
        else if (s[i] == '%' && s.size() > i + 2) {
            out += static_cast<char>((hex(s[i + 1]) << 4) | hex(s[i + 2]));
            i += 2;
        } else
            out += s[i];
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
    if (relative.find('\0') != std::string::npos)
        return error(what + ": the file name contains a NUL byte");
    if (relative[0] == '/' || relative[0] == '\\')
        return error(what + ": absolute paths are refused");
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
    struct stat st {};
    if (stat(real.c_str(), &st) != 0)
        return error(what + ": cannot be read (" + std::strerror(errno) + ")");
    if (S_ISDIR(st.st_mode)) return error(what + ": is a directory, not a file");
    // Then through symbolic links, which can point anywhere.
    if (!inside(gate.folder, real))
        return error(what + ": resolves outside the model's folder (through a symbolic link)");
    if (!S_ISREG(st.st_mode)) return error(what + ": is not a regular file");
    const auto size = static_cast<std::uint64_t>(st.st_size);
    if (size > gate.limits->max_file_bytes)
        return error(what + ": is " + mib(size) + ", over the limit of " +
                     mib(gate.limits->max_file_bytes) + " (file_bytes)");
    if (gate.total + size > gate.limits->max_total_bytes)
        return error(what + ": the files together exceed " + mib(gate.limits->max_total_bytes) +
                     " (total_bytes)");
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
    struct stat st {};
    return inside(gate.folder, resolved) && stat(resolved, &st) == 0 && S_ISREG(st.st_mode);
}
std::string fs_expand(const std::string& path, void*) {
    return path;
}
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
             void* user) {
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
    std::uint64_t empty_bin_at =
        0;  // where an empty BIN chunk starts (it may be there; tinygltf refuses it)
};

Result<Container> split_container(const std::uint8_t* data, std::size_t size) {
    Container c;
    if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) {
        c.binary = true;
        if (size < 20)
            return error("GLB: the file is " + std::to_string(size) +
                         " bytes, too short for a GLB header");
        const std::uint32_t version = le32(data + 4), length = le32(data + 8);
        if (version != 2)
            return error("GLB: version " + std::to_string(version) + " (only 2 is glTF 2.0)");
        if (length != size)
            return error("GLB: the header says " + std::to_string(length) +
                         " bytes, the file has " + std::to_string(size));
        const std::uint64_t json_length = le32(data + 12);
        if (le32(data + 16) != 0x4E4F534Au) return error("GLB: the first chunk is not JSON");
        if (20 + json_length > length)
            return error("GLB: the JSON chunk's length " + std::to_string(json_length) +
                         " runs past the end of the file");
        if (json_length == 0) return error("GLB: the JSON chunk is empty");
        if (json_length % 4 != 0)
            return error("GLB: the JSON chunk's length " + std::to_string(json_length) +
                         " is not a multiple of 4");
        c.json.assign(reinterpret_cast<const char*>(data + 20),
                      static_cast<std::size_t>(json_length));
        std::uint64_t at = 20 + json_length;
        at = (at + 3) & ~std::uint64_t{3};
        if (at + 8 <= length) {
            const std::uint64_t bin_length = le32(data + at);
            if (le32(data + at + 4) == 0x004E4942u) {
                if (at + 8 + bin_length > length)
                    return error("GLB: the BIN chunk's length " + std::to_string(bin_length) +
                                 " runs past the end of the file");
                if (bin_length % 4 != 0)
                    return error("GLB: the BIN chunk's length " + std::to_string(bin_length) +
                                 " is not a multiple of 4");
                c.has_bin = bin_length > 0;
                c.bin_size = bin_length;
                c.empty_bin_at = bin_length == 0 ? at : 0;
            }
        } else if (at < length && at + 8 > length) {
            return error("GLB: " + std::to_string(length - at) +
                         " stray bytes after the JSON chunk");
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
std::optional<std::uint64_t> base64_length(const std::string& s, std::size_t from,
                                           std::string* bad) {
    std::size_t n = 0, pad = 0;
    for (std::size_t i = from; i < s.size(); ++i) {
        const char ch = s[i];
        const bool alpha = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                           (ch >= '0' && ch <= '9') || ch == '+' || ch == '/';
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
constexpr const char* kDataPrefixes[] = {"data:application/octet-stream;base64,",
                                         "data:image/jpeg;base64,",
                                         "data:image/png;base64,",
                                         "data:image/bmp;base64,",
                                         "data:image/gif;base64,",
                                         "data:text/plain;base64,",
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
    return error(what + ": unsupported data URI (" +
                 uri.substr(0, std::min<std::size_t>(uri.find(','), 40)) +
                 "); expected base64 with a glTF buffer or image type");
}

Result<Declared> precheck_json(const Json& root, const Container& c, FileGate& gate,
                               const LoaderLimits& limits) {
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
            if (l.node->is_object())
                p += (p.empty() ? "" : ".") + l.it.key();
            else
                p += "[" + std::to_string(l.it - l.node->begin()) + "]";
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
            return error(path_here() + ": nested more than " +
                         std::to_string(limits.max_json_depth) + " levels deep (json_depth)");
        if (v.is_number_integer()) {
            const bool too_big = v.is_number_unsigned()
                                     ? v.get<std::uint64_t>() > 0x7fffffffu
                                     : (v.get<std::int64_t>() < -0x7fffffffll - 1);
            if (too_big) return error(path_here() + ": " + v.dump() + " is out of range");
        } else if (v.is_structured()) {
            stack.push_back({&v, v.begin()});
            continue;  // the parent moves on when this level is done
        }
        ++top.it;
    }

    const auto asset = root.find("asset");
    if (asset == root.end() || !asset->is_object() || !asset->contains("version") ||
        !(*asset)["version"].is_string())
        return error("asset.version: missing (every glTF file has one)");
    const std::string version = (*asset)["version"].get<std::string>();
    if (version.rfind("2.", 0) != 0)
        return error("asset.version: '" + version + "' is not glTF 2.x");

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
            if (!length || *length == 0)
                return error(what + ".byteLength: missing or not a positive integer");
            if (*length > limits.max_buffer_bytes)
                return error(what + ".byteLength: " + mib(*length) + " is over the limit of " +
                             mib(limits.max_buffer_bytes) + " (buffer_bytes)");
            const auto uri = b.find("uri");
            if (uri == b.end()) {
                if (!c.binary || i != 0)
                    return error(what + ": has no uri (only the first buffer of a .glb may)");
                if (!c.has_bin)
                    return error(what + ": refers to the GLB's BIN chunk, which is missing");
                if (*length > c.bin_size)
                    return error(what + ".byteLength: " + std::to_string(*length) +
                                 " is more than the BIN chunk's " + std::to_string(c.bin_size) +
                                 " bytes");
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
                        return error(what + ".uri '" + u + "': the file has " +
                                     std::to_string(file->size()) + " bytes, byteLength says " +
                                     std::to_string(*length));
                }
            }
            d.buffer_bytes.push_back(*length);
        }
    }

    if (const auto accessors = root.find("accessors");
        accessors != root.end() && accessors->is_array()) {
        static const char* kTypes[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
        for (std::size_t i = 0; i < accessors->size(); ++i) {
            const Json& a = (*accessors)[i];
            const std::string what = idx("accessors", i);
            if (!a.is_object()) return error(what + ": not an object");
            if (!uint_field(a, "count"))
                return error(what + ".count: missing or not a non-negative integer");
            const auto type = a.find("type");
            if (type == a.end() || !type->is_string())
                return error(what + ".type: missing or not a string");
            const std::string t = type->get<std::string>();
            if (std::none_of(std::begin(kTypes), std::end(kTypes),
                             [&](const char* k) { return t == k; }))
                return error(what + ".type: '" + t +
                             "' is not SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4");
            const auto ct = uint_field(a, "componentType");
            if (!ct || (*ct != 5120 && *ct != 5121 && *ct != 5122 && *ct != 5123 && *ct != 5125 &&
                        *ct != 5126))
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
                return error(what + ".buffer: " + std::to_string(*buffer) +
                             " is not a buffer (the file has " +
                             std::to_string(d.buffer_bytes.size()) + ")");
            const std::uint64_t offset = uint_field(v, "byteOffset").value_or(0);
            const auto length = uint_field(v, "byteLength");
            if (!length || *length == 0)
                return error(what + ".byteLength: missing or not a positive integer");
            if (offset + *length > d.buffer_bytes[*buffer])
                return error(what + ": bytes " + std::to_string(offset) + " to " +
                             std::to_string(offset + *length) + " run past the end of buffers[" +
                             std::to_string(*buffer) + "] (" +
                             std::to_string(d.buffer_bytes[*buffer]) + " bytes)");
            if (v.contains("byteStride")) {
                const auto stride = uint_field(v, "byteStride");
                if (!stride || *stride < 4 || *stride > 252 || *stride % 4 != 0)
                    return error(what + ".byteStride: " + v["byteStride"].dump() +
                                 " is not a multiple of 4 in [4, 252]");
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
    if (const auto materials = root.find("materials");
        materials != root.end() && materials->is_array() && textures != root.end() &&
        textures->is_array()) {
        for (const Json& m : *materials) {
            if (!m.is_object() || !m.contains("pbrMetallicRoughness")) continue;
            const Json& pbr = m["pbrMetallicRoughness"];
            if (!pbr.is_object() || !pbr.contains("baseColorTexture") ||
                !pbr["baseColorTexture"].is_object())
                continue;
            const auto ti = uint_field(pbr["baseColorTexture"], "index");
            if (!ti || *ti >= textures->size() || !(*textures)[*ti].is_object()) continue;
            const auto source = uint_field((*textures)[*ti], "source");
            if (source && *source < d.image_used.size()) d.image_used[*source] = true;
        }
    }
    // Animations: a sampler without input or output would make tinygltf
    // refuse the whole file in its own words; a channel it would drop is
    // named here.
    if (const auto animations = root.find("animations");
        animations != root.end() && animations->is_array()) {
        for (std::size_t a = 0; a < animations->size(); ++a) {
            const Json& anim = (*animations)[a];
            d.animation_channels.emplace_back();
            if (!anim.is_object()) return error(idx("animations", a) + ": is not an object");
            if (const auto samplers = anim.find("samplers");
                samplers != anim.end() && samplers->is_array())
                for (std::size_t k = 0; k < samplers->size(); ++k) {
                    const Json& smp = (*samplers)[k];
                    const std::string what = idx("animations", a) + "." + idx("samplers", k);
                    if (!smp.is_object()) return error(what + ": is not an object");
                    for (const char* field : {"input", "output"})
                        if (!uint_field(smp, field))
                            return error(what + ": has no " + field + " accessor");
                }
            if (const auto channels = anim.find("channels");
                channels != anim.end() && channels->is_array())
                for (std::size_t k = 0; k < channels->size(); ++k) {
                    const Json& ch = (*channels)[k];
                    const bool kept =
                        ch.is_object() && uint_field(ch, "sampler") && ch.contains("target") &&
                        ch["target"].is_object() && uint_field(ch["target"], "node") &&
                        ch["target"].contains("path") && ch["target"]["path"].is_string();
                    if (kept)
                        d.animation_channels.back().push_back(k);
                    else
                        d.warnings.push_back(
                            idx("animations", a) + "." + idx("channels", k) +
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
        if (const std::string problem = png_problem(bytes, static_cast<std::size_t>(size));
            !problem.empty()) {
            ctx.warnings.push_back(what + ": " + problem + "; drawn without it");
            return true;
        }
    }
    if (size <= 0 || !stbi_info_from_memory(bytes, size, &w, &h, &channels)) {
        ctx.warnings.push_back(
            what + ": not an image that can be decoded (PNG, JPEG, BMP, GIF); drawn without it");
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
    const std::uint64_t bytes_needed =
        static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) * 4;
    if (ctx.decoded_bytes + bytes_needed > lim.max_total_bytes) {
        if (err)
            *err = what + ": decoding it would exceed " + mib(lim.max_total_bytes) +
                   " of pixels in all (total_bytes)";
        return false;
    }
    ctx.decoded_bytes += bytes_needed;
    int dw = 0, dh = 0, dc = 0;
    unsigned char* pixels = stbi_load_from_memory(bytes, size, &dw, &dh, &dc, 4);
    if (!pixels || dw != w || dh != h) {
        stbi_image_free(pixels);
        ctx.warnings.push_back(
            what + ": cannot be decoded (" +
            std::string(stbi_failure_reason() ? stbi_failure_reason() : "unknown") +
            "); drawn without it");
        image->width = image->height = 0;
        return true;
    }
    image->image.assign(pixels,
                        pixels + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    stbi_image_free(pixels);
    return true;
}

void add_warnings(Model& m, const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (!line.empty()) m.warnings.push_back(line);
}

}  // namespace

Result<Model> load_gltf_from_memory(const std::uint8_t* data, std::size_t size,
                                    const std::string& name, const std::string& folder,
                                    const LoadOptions& options) {
    const auto fail = [&](const Error& e) { return Error{name + ": " + e.message}; };
    if (size > options.limits.max_file_bytes)
        return Error{name + ": is " + mib(size) + ", over the limit of " +
                     mib(options.limits.max_file_bytes) + " (file_bytes)"};
    if (size == 0) return Error{name + ": the file is empty"};

    FileGate gate;
    gate.limits = &options.limits;
    gate.total = size;
    if (!folder.empty()) {
        char resolved[PATH_MAX];
        if (!realpath(folder.c_str(), resolved))
            return Error{name + ": its folder cannot be resolved"};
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
            return Error{
                name +
                ": not a GLB (it does not start with the bytes 'glTF') and not glTF JSON either"};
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
    const std::string base =
        gate.folder.empty() ? std::string("/nonexistent-attitude-folder") : gate.folder;
    bool ok = false;
    std::vector<std::uint8_t> trimmed;
    if (container->empty_bin_at) {
        // An empty BIN chunk is allowed (the specification says it SHOULD be
        // left out); tinygltf refuses it, so it gets the file without it.
        trimmed.assign(data, data + container->empty_bin_at);
        const auto n = static_cast<std::uint32_t>(trimmed.size());
        for (int k = 0; k < 4; ++k)
            trimmed[static_cast<std::size_t>(8 + k)] = static_cast<std::uint8_t>(n >> (8 * k));
        data = trimmed.data();
        size = trimmed.size();
    }
    try {
        if (container->binary)
            ok = loader.LoadBinaryFromMemory(&g, &err, &warn, data, static_cast<unsigned int>(size),
                                             base);
        else
            ok =
                loader.LoadASCIIFromString(&g, &err, &warn, container->json.data(),
                                           static_cast<unsigned int>(container->json.size()), base);
    } catch (const std::exception& e) {
        return Error{name + ": " + e.what()};
    }
    if (!ok) {
        std::string first = !gate.last_error.empty() ? gate.last_error : err;
        while (!first.empty() && (first.back() == '\n' || first.back() == ' '))
            first.pop_back();
        if (first.empty()) first = "tinygltf could not parse it";
        return Error{name + ": " + first};
    }

    Model m;
    m.path = name;
    add_warnings(m, warn);
    for (auto& w : images.warnings)
        m.warnings.push_back(std::move(w));
    for (const auto& w : declared->warnings)
        m.warnings.push_back(w);
    auto out = extract_model(g, options, declared->animation_channels, std::move(m));
    if (!out) return fail(out.error());
    return out;
}

Result<Model> load_gltf(const std::string& path, const LoadOptions& options) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) return Error{path + ": " + std::strerror(errno)};
    if (!S_ISREG(st.st_mode)) return Error{path + ": is not a regular file"};
    if (static_cast<std::uint64_t>(st.st_size) > options.limits.max_file_bytes)
        return Error{path + ": is " + mib(static_cast<std::uint64_t>(st.st_size)) +
                     ", over the limit of " + mib(options.limits.max_file_bytes) + " (file_bytes)"};
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{path + ": cannot be opened"};
    std::vector<std::uint8_t> data(static_cast<std::size_t>(st.st_size));
    if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size())))
        return Error{path + ": cannot be read"};
    const std::size_t slash = path.find_last_of('/');
    const std::string folder =
        slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    return load_gltf_from_memory(data.data(), data.size(), path, folder, options);
}

}  // namespace attitude::model
