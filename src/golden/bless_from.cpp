// golden bless --from RESULTS: accept exactly the images a run wrote (the
// actual image of each failed or missing golden in its results folder, as CI
// keeps it), not a new render, so what was looked at in the report is what
// becomes the golden. The folder is read by read_results, as golden merge
// reads it.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "core/atomic_file.hpp"
#include "golden/golden.hpp"
#include "golden/shards.hpp"
#include "render/image.hpp"

namespace fs = std::filesystem;

namespace attitude::golden {

namespace {

Result<std::string> read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return error(path.string() + ": cannot read");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

Result<BlessedFrom> bless_from_results(const std::string& results, const std::string& dir,
                                       const std::vector<Case>& cases,
                                       const std::vector<Backend>& backends,
                                       const std::string& set) {
    const fs::path folder = results;
    const fs::path root = set.empty() ? fs::path(dir) : fs::path(dir) / kDriverSetsFolder / set;
    auto run = read_results(results);
    if (!run) return error("--from " + run.error().message);

    std::set<std::string> names;  // the scenarios this bless may touch (DIR's, or --only's)
    for (const Case& c : cases)
        if (c.error.empty()) names.insert(c.name);

    BlessedFrom done;
    struct Record {
        std::size_t frames = 1;
        const DriverRecord* device = nullptr;
    };
    std::map<std::pair<std::string, Backend>, Record>
        records;  // (scenario, backend) whose record to write
    for (const BackendReport& report : run->reports) {
        if (std::find(backends.begin(), backends.end(), report.backend) == backends.end()) continue;
        const std::string backend_id(render::backend_id(report.backend));
        for (const ImageResult& i : report.images) {
            if (i.status != Status::Failed && i.status != Status::Missing) continue;
            if (!names.count(i.name)) {
                done.skipped.push_back(i.name + " on " + backend_id + ": no such scenario in " +
                                       dir);
                continue;
            }
            if (i.actual.empty() ||
                !is_plain_relative(i.actual)) {  // nothing kept, or a path out of the folder
                done.skipped.push_back(i.name + " on " + backend_id +
                                       ": the run kept no actual image");
                continue;
            }
            const fs::path source = folder / i.actual;
            auto image = render::read_png(source.string());
            if (!image) return error("--from " + results + ": " + image.error().message);
            auto bytes = read_bytes(source);
            if (!bytes) return bytes.error();
            const std::string golden =
                (root / golden_file_name(i.name, i.frame, i.frames, report.backend)).string();
            std::error_code ec;
            fs::create_directories(fs::path(golden).parent_path(), ec);
            if (auto w = write_file_atomically(golden, *bytes); !w) return w.error();
            done.written.push_back(golden + " (" + std::to_string(image->width) + "x" +
                                   std::to_string(image->height) + ", from " + source.string() +
                                   ")");
            if (report.device_ok) records[{i.name, report.backend}] = {i.frames, &report.device};
        }
    }
    const std::string blessed_by = std::string("attitude ") + ATTITUDE_GOLDEN_VERSION + " (from " +
                                   fs::absolute(folder).lexically_normal().string() + ")";
    for (const auto& [key, record] : records) {
        const auto& [scenario, backend] = key;
        const std::string path = (root / driver_file_name(scenario, backend)).string();
        if (auto w = write_file_atomically(
                path,
                driver_record_text(scenario, backend, record.frames, blessed_by, *record.device));
            !w)
            return w.error();
        done.written.push_back(path);
    }
    return done;
}

}  // namespace attitude::golden
