// attitude golden merge RESULTS... --results DIR [--junit FILE] [--strict]:
// joins the results folders of shards or per-backend runs into one report,
// JUnit file and exit status (docs/golden.md, "Shards"). A missing,
// unfinished or interrupted shard is a named failure; mixed splits, repeated
// shards, different goldens folders or --results among the inputs are bad
// input.
#include <filesystem>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/golden_folders.hpp"
#include "golden/golden.hpp"
#include "golden/report.hpp"
#include "golden/shards.hpp"

namespace fs = std::filesystem;

namespace attitude::cli {

int run_golden_merge(const GoldenArgs& a, std::ostream& out, std::ostream& err) {
    const auto bad = [&](const std::string& m) { return print_error(err, m), kExitBadInput; };
    std::vector<golden::ResultsFolder> inputs;
    const fs::path target = fs::absolute(a.results).lexically_normal();
    for (const auto& folder : a.inputs) {
        auto r = golden::read_results(folder);
        if (!r) return bad("golden merge: " + r.error().message);
        if (fs::absolute(folder).lexically_normal() == target)
            return bad("--results " + a.results + ": is one of the folders to join; give another");
        inputs.push_back(std::move(r).value());
    }
    // One suite: the same goldens folder; shards of one split, each once.
    const std::string goldens = inputs.front().goldens;
    for (const auto& r : inputs)
        if (r.goldens != goldens)
            return bad("golden merge: " + r.folder + " compared against " + r.goldens + ", " +
                       inputs.front().folder + " against " + goldens +
                       "; join runs of one goldens folder");
    std::vector<std::string> problems;
    const bool sharded = inputs.front().shard.has_value();
    for (const auto& r : inputs)
        if (r.shard.has_value() != sharded)
            return bad("golden merge: " + r.folder + (r.shard ? " is" : " is not") +
                       " a shard and " + inputs.front().folder + (sharded ? " is" : " is not") +
                       "; join the shards of one run");
    if (sharded) {
        const int count = inputs.front().shard->count;
        std::vector<std::string> seen(static_cast<std::size_t>(count));
        for (const auto& r : inputs) {
            if (r.shard->count != count)
                return bad("golden merge: " + r.folder + " is shard " +
                           std::to_string(r.shard->index) + "/" + std::to_string(r.shard->count) +
                           ", " + inputs.front().folder + " one of " + std::to_string(count));
            auto& slot = seen[static_cast<std::size_t>(r.shard->index - 1)];
            if (!slot.empty())
                return bad("golden merge: " + slot + " and " + r.folder + " are both shard " +
                           std::to_string(r.shard->index) + "/" + std::to_string(count));
            slot = r.folder;
        }
        for (int k = 1; k <= count; ++k)
            if (seen[static_cast<std::size_t>(k - 1)].empty())
                problems.push_back("shard " + std::to_string(k) + "/" + std::to_string(count) +
                                   ": no results given, so its cases are not in this report");
    }
    std::set<std::string> images;  // (scenario, backend, frame): each once
    for (const auto& r : inputs)
        for (const auto& b : r.reports)
            for (const auto& i : b.images) {
                const std::string key = i.name + " frame " + std::to_string(i.frame) + " on " +
                                        std::string(render::backend_id(i.backend));
                if (!images.insert(key).second)
                    return bad("golden merge: " + key +
                               " is in more than one of the folders; join runs of "
                               "different cases (shards) or backends");
            }
    for (const auto& r : inputs) {
        if (!r.finished)
            problems.push_back(r.folder +
                               ": the run did not finish (it was killed, or is still running)");
        else if (!r.interrupted.empty())
            problems.push_back(r.folder + ": the run was interrupted by " + r.interrupted);
    }

    if (!a.junit.empty())
        if (auto j = check_junit_path(a.junit); !j) return bad(j.error().message);
    if (auto p = prepare_results(a.results, true, goldens); !p) return bad(p.error().message);

    // The images each run kept, copied beside the joined report (their names
    // are unique: one scenario, frame and backend each).
    std::vector<golden::BackendReport> parts;
    std::set<std::string> orphans;
    bool strict = a.strict;
    double seconds = 0;
    std::vector<std::string> merged_from;
    for (auto& r : inputs) {
        for (const auto& b : r.reports)
            for (const auto& i : b.images)
                for (const std::string* file : {&i.expected, &i.actual, &i.diff}) {
                    if (file->empty() || !golden::is_plain_relative(*file)) continue;
                    std::error_code ec;
                    fs::create_directories((target / *file).parent_path(), ec);
                    fs::copy_file(fs::path(r.folder) / *file, target / *file,
                                  fs::copy_options::overwrite_existing, ec);
                    if (ec)
                        return print_error(err, "golden merge: cannot copy " +
                                                    (fs::path(r.folder) / *file).string() + " (" +
                                                    ec.message() + ")"),
                               kExitFailure;
                }
        orphans.insert(r.orphans.begin(), r.orphans.end());
        strict = strict || r.strict;
        seconds = std::max(seconds, r.seconds);
        merged_from.push_back(fs::absolute(r.folder).lexically_normal().string());
        for (auto& b : r.reports)
            parts.push_back(std::move(b));
    }
    const auto reports = golden::join_reports(std::move(parts));
    const golden::Totals t = golden::totals(reports);
    bool device_failed = false;
    for (const auto& r : reports)
        if (!r.device_ok) {
            print_error(err, std::string(render::backend_id(r.backend)) + ": " + r.device_error);
            device_failed = true;
        }
    golden::RunState state;
    state.seconds = seconds;
    state.orphans.assign(orphans.begin(), orphans.end());
    state.strict = strict;
    state.problems = problems;
    state.merged_from = merged_from;
    state.exit_status = t.bad_scenarios ? kExitBadInput
                        : device_failed || t.failed || t.missing || t.errors || t.not_run ||
                                !problems.empty() || (strict && !orphans.empty())
                            ? kExitFailure
                            : kExitOk;
    if (auto w = golden::write_report(reports, goldens, a.results, state); !w)
        return print_error(err, w.error().message), kExitFailure;
    if (!a.junit.empty())
        if (auto w = golden::write_junit(reports, goldens, a.results, a.junit, state); !w)
            return print_error(err, w.error().message), kExitFailure;
    out << golden::summary_line(reports, seconds, (target / "index.html").string())
        << " (merged from " << inputs.size() << " results folders)\n";
    for (const auto& p : problems)
        print_error(err, "golden merge: " + p);
    if (!orphans.empty())
        (strict ? err : out) << (strict ? "attitude: error: " : "golden: warning: ")
                             << orphans.size()
                             << " golden file(s) that no scenario accounts for; see the report\n";
    return state.exit_status;
}

}  // namespace attitude::cli
