// What a golden run leaves in its results folder (docs/golden.md): index.html
// for people (expected, actual and diff side by side; hovering over the
// expected image shows the actual one) and results.json for machines.
#pragma once

#include <string>
#include <vector>

#include "core/result.hpp"
#include "golden/golden.hpp"

namespace attitude::golden {

struct Totals {
    int passed = 0, failed = 0, missing = 0, errors = 0;
    int images() const { return passed + failed + missing + errors; }
};
Totals totals(const std::vector<BackendReport>& reports);
Totals totals(const BackendReport& report);

// "golden: 38 passed, 2 failed, 0 missing (gl 19/20, vulkan 19/20) in 41 s; report: R/index.html".
std::string summary_line(const std::vector<BackendReport>& reports, double seconds, const std::string& report_path);

// Writes results.json and index.html into `results`, each atomically.
Result<bool> write_report(const std::vector<BackendReport>& reports, const std::string& goldens,
                          const std::string& results, double seconds, int exit_status);

}  // namespace attitude::golden
