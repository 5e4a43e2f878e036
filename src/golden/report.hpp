// What a golden run leaves in its results folder (docs/golden.md): index.html
// for people (expected, actual and diff side by side; hovering over the
// expected image shows the actual one) and results.json for machines.
#pragma once

#include <string>
#include <vector>

#include "core/result.hpp"
#include "golden/golden.hpp"
#include "golden/shards.hpp"

namespace attitude::golden {

struct Totals {
    int passed = 0, failed = 0, missing = 0, errors = 0, not_run = 0;
    int bad_scenarios = 0;   // of the errors: scenario files that are not usable
    int driver_changed = 0;  // images whose golden was blessed with another driver
    int images() const { return passed + failed + missing + errors + not_run; }
};
Totals totals(const std::vector<BackendReport>& reports);
Totals totals(const BackendReport& report);

// "golden: 38 passed, 2 failed, 0 missing (gl 19/20, vulkan 19/20) in 41.3 s; report:
// R/index.html", with the errors, the images not run and a driver warning when there are any.
std::string summary_line(const std::vector<BackendReport>& reports, double seconds,
                         const std::string& report_path);

// How a run ended, for the report.
struct RunState {
    double seconds = 0;
    int exit_status = 0;
    bool finished = true;              // false: the run is still going (the stub written first)
    std::string interrupted;           // "SIGINT" or "SIGTERM" when a signal stopped it, else ""
    std::vector<std::string> orphans;  // golden files no scenario accounts for (orphaned_goldens)
    bool strict = false;               // --strict: the orphans fail the run
    // --shard K/N: this run drew `shard_cases` of the folder's `all_cases`.
    std::optional<ShardSpec> shard;
    std::size_t shard_cases = 0, all_cases = 0;
    // What golden merge found wrong with its inputs (a shard missing, one
    // that did not finish); each fails the run.
    std::vector<std::string> problems;
    std::vector<std::string> merged_from;  // golden merge: the results folders joined
};

// Writes results.json and index.html into `results`, each atomically.
Result<bool> write_report(const std::vector<BackendReport>& reports, const std::string& goldens,
                          const std::string& results, const RunState& state);

// JUnit XML: one testsuite per backend, one testcase per image (classname
// golden.BACKEND, name NAME or NAME-NNNN), a <failure> with the figures, an
// <error> for what could not render, <skipped> for what was not run, and the
// images as [[ATTACHMENT|path]] lines in <system-out>. Written atomically.
Result<bool> write_junit(const std::vector<BackendReport>& reports, const std::string& goldens,
                         const std::string& results, const std::string& path,
                         const RunState& state);

// The command that accepts an image's render as its golden.
std::string bless_command(const ImageResult& r, const std::string& goldens);

}  // namespace attitude::golden
