#include "golden/shards.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace attitude::golden {

double case_cost(const Case& c) {
    if (!c.error.empty()) return 0.1;  // reported, never rendered
    const Scenario& s = c.scenario;
    // Per image, fitted to results.json of tools/bench/golden_suite.py (200
    // images, llvmpipe and lavapipe, 2 cores): about 10 ms fixed, 42 ns per
    // pixel-sample and 1.7 ms per viewport (its draws and overlays).
    const double pixel_samples =
        double(s.image.width) * double(s.image.height) * double(std::max(1, s.image.samples));
    const double shown = double(s.methods.size() + s.curves.size());
    const double viewports = s.roundoff                   ? double(s.roundoff->approaches.size())
                             : s.layout == Layout::Single ? 1.0
                             : s.layout == Layout::Grid   ? shown * double(t_values(s).size())
                                                          : shown;
    double per_image =
        1.0 + pixel_samples / 240'000.0 + 0.17 * viewports;  // in units of about 10 ms
    if (s.roundoff)
        per_image += double(s.roundoff->frames) * double(s.roundoff->approaches.size()) / 20'000.0;
    return double(c.frames) * per_image;
}

Result<ShardSpec> parse_shard(const std::string& text) {
    const auto bad = [&](const std::string& why) { return error("--shard " + text + ": " + why); };
    const auto slash = text.find('/');
    if (slash == std::string::npos) return bad("expected K/N, shard K of N (for example 2/4)");
    const auto number = [](std::string_view s, int& out) {
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
        return ec == std::errc{} && end == s.data() + s.size() && !s.empty();
    };
    ShardSpec spec;
    if (!number(std::string_view(text).substr(0, slash), spec.index) ||
        !number(std::string_view(text).substr(slash + 1), spec.count))
        return bad("expected K/N with whole numbers, shard K of N (for example 2/4)");
    if (spec.count < 1 || spec.count > 10000) return bad("N must be in 1..10000");
    if (spec.index < 1 || spec.index > spec.count)
        return bad("K must be in 1.." + std::to_string(spec.count));
    return spec;
}

std::vector<std::size_t> shard_of(const std::vector<Case>& cases, ShardSpec shard) {
    std::vector<std::size_t> order(cases.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::vector<double> cost(cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i)
        cost[i] = case_cost(cases[i]);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (cost[a] != cost[b]) return cost[a] > cost[b];
        return cases[a].name < cases[b].name;
    });
    std::vector<double> load(static_cast<std::size_t>(shard.count), 0.0);
    std::vector<std::size_t> mine;
    for (std::size_t i : order) {
        const auto least =
            static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
        load[least] += cost[i];
        if (least == static_cast<std::size_t>(shard.index - 1)) mine.push_back(i);
    }
    std::sort(mine.begin(), mine.end());
    return mine;
}

std::vector<BackendReport> join_reports(std::vector<BackendReport> parts) {
    std::map<Backend, BackendReport> by_backend;  // in the registry's order
    for (auto& part : parts) {
        auto [it, first] = by_backend.try_emplace(part.backend);
        BackendReport& joined = it->second;
        if (first) {
            joined = std::move(part);
            continue;
        }
        // A part that drew nothing (an empty share of the cases) names no device.
        if (joined.device.renderer.empty() || (!joined.device_ok && part.device_ok))
            std::swap(joined.device, part.device);
        else if (part.device_ok && !part.device.renderer.empty() && !(part.device == joined.device))
            joined.device_error +=
                std::string(joined.device_error.empty() ? "" : "; ") +
                "a part of the run drew with another device: " + describe(part.device);
        if (!part.device_ok)
            joined.device_error += (joined.device_error.empty() ? "" : "; ") + part.device_error;
        joined.device_ok = joined.device_ok && part.device_ok;
        joined.seconds = std::max(joined.seconds, part.seconds);
        for (auto& image : part.images)
            joined.images.push_back(std::move(image));
    }
    std::vector<BackendReport> out;
    for (auto& [_, r] : by_backend) {
        std::stable_sort(r.images.begin(), r.images.end(),
                         [](const ImageResult& a, const ImageResult& b) {
                             return a.name != b.name ? a.name < b.name : a.frame < b.frame;
                         });
        out.push_back(std::move(r));
    }
    return out;
}

Result<ResultsFolder> read_results(const std::string& folder) {
    const fs::path path = fs::path(folder) / "results.json";
    std::ifstream in(path, std::ios::binary);
    if (!in) return error(folder + ": no results.json of a golden run there");
    std::stringstream text;
    text << in.rdbuf();
    const json j = json::parse(text.str(), nullptr, false);
    const auto bad = [&](const std::string& why) { return error(path.string() + ": " + why); };
    if (j.is_discarded() || !j.is_object()) return bad("not JSON");
    try {
        ResultsFolder r;
        r.folder = folder;
        r.goldens = j.at("goldens").get<std::string>();
        r.finished = j.at("finished").get<bool>();
        r.interrupted = j.at("interrupted").is_null() ? "" : j.at("interrupted").get<std::string>();
        r.orphans = j.at("orphans").get<std::vector<std::string>>();
        r.strict = j.at("strict").get<bool>();
        r.seconds = j.at("seconds").get<double>();
        if (j.contains("shard") && !j.at("shard").is_null())
            r.shard = ShardSpec{j.at("shard").at("index").get<int>(),
                                j.at("shard").at("count").get<int>()};
        // results.json lists the backends and, apart, every image: put each
        // image back under its backend, in the form a worker reports.
        std::map<std::string, json> reports;
        for (const json& b : j.at("backends")) {
            const std::string id = b.at("backend").get<std::string>();
            reports[id] = {{"backend", id},
                           {"device_ok", b.at("device_ok")},
                           {"device_error", b.at("device_error")},
                           {"device", b.at("device")},
                           {"seconds", b.at("seconds")},
                           {"images", json::array()}};
        }
        for (const json& i : j.at("images")) {
            const auto it = reports.find(i.at("backend").get<std::string>());
            if (it == reports.end())
                return bad("an image of backend " + i.at("backend").dump() +
                           ", which the run does not list");
            it->second["images"].push_back(i);
        }
        for (const auto& [id, report] : reports) {
            auto back = backend_report_from_json(report.dump());
            if (!back) return bad(back.error().message);
            r.reports.push_back(std::move(back).value());
        }
        return r;
    } catch (const json::exception& e) {
        return bad(std::string("not a golden run's report (") + e.what() + ")");
    }
}

}  // namespace attitude::golden
