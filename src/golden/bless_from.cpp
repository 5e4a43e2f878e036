// golden bless --from RESULTS: accept exactly the images a run wrote (the
// actual image of each failed or missing golden in its results folder, as CI
// keeps it), not a new render, so what was looked at in the report is what
// becomes the golden.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "golden/golden.hpp"
#include "render/image.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace attitude::golden {

namespace {

Result<std::string> read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return error(path.string() + ": cannot read");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

Result<BlessedFrom> bless_from_results(const std::string& results, const std::string& dir,
                                       const std::vector<Case>& cases, const std::vector<Backend>& backends,
                                       const std::string& set) {
    const fs::path folder = results;
    const fs::path root = set.empty() ? fs::path(dir) : fs::path(dir) / kDriverSetsFolder / set;
    auto text = read_text(folder / "results.json");
    if (!text) return error("--from " + results + ": no results.json of a golden run there");
    const json j = json::parse(*text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("images") || !j["images"].is_array() ||
        !j.contains("backends") || !j["backends"].is_array())
        return error("--from " + results + ": results.json is not a golden run's report");

    std::set<std::string> names;  // the scenarios this bless may touch (DIR's, or --only's)
    for (const Case& c : cases)
        if (c.error.empty()) names.insert(c.name);
    std::map<std::string, json> devices;  // backend id -> the device the run drew with
    for (const json& b : j["backends"])
        if (b.is_object() && b.value("device_ok", false) && b.contains("device"))
            devices[b.value("backend", "")] = b["device"];

    BlessedFrom done;
    std::set<std::pair<std::string, std::string>> records;  // (scenario, backend) whose record to write
    for (const json& i : j["images"]) {
        if (!i.is_object()) continue;
        const std::string status = i.value("status", ""), scenario = i.value("scenario", ""),
                          backend_id = i.value("backend", "");
        if (status != "failed" && status != "missing") continue;
        const auto backend = render::parse_backend(backend_id);
        if (!backend || std::find(backends.begin(), backends.end(), *backend) == backends.end()) continue;
        if (!names.count(scenario)) {
            done.skipped.push_back(scenario + " on " + backend_id + ": no such scenario in " + dir);
            continue;
        }
        const std::string actual = i.contains("files") ? i["files"].value("actual", "") : "";
        if (actual.empty() || !is_plain_relative(actual)) {  // nothing kept, or a path out of the folder
            done.skipped.push_back(scenario + " on " + backend_id + ": the run kept no actual image");
            continue;
        }
        const std::size_t frame = i.value("frame", std::size_t{0}), frames = i.value("frames", std::size_t{1});
        const fs::path source = folder / actual;
        auto image = render::read_png(source.string());
        if (!image) return error("--from " + results + ": " + image.error().message);
        auto bytes = read_text(source);
        if (!bytes) return bytes.error();
        const std::string golden = (root / golden_file_name(scenario, frame, frames, *backend)).string();
        std::error_code ec;
        fs::create_directories(fs::path(golden).parent_path(), ec);
        if (auto w = write_file_atomically(golden, *bytes); !w) return w.error();
        done.written.push_back(golden + " (" + std::to_string(image->width) + "x" + std::to_string(image->height) +
                               ", from " + source.string() + ")");
        records.insert({scenario, backend_id});
    }
    for (const auto& [scenario, backend_id] : records) {
        const auto device = devices.find(backend_id);
        if (device == devices.end()) continue;
        const json record = {{"scenario", scenario + ".json"},
                             {"backend", backend_id},
                             {"blessed_by", std::string("attitude ") + ATTITUDE_GOLDEN_VERSION + " (from " +
                                                fs::absolute(folder).lexically_normal().string() + ")"},
                             {"driver", device->second}};
        const auto backend = render::parse_backend(backend_id);
        const std::string path = (root / driver_file_name(scenario, *backend)).string();
        if (auto w = write_file_atomically(path, record.dump(2) + "\n"); !w) return w.error();
        done.written.push_back(path);
    }
    return done;
}

}  // namespace attitude::golden
