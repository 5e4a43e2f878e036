#include "golden/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "core/atomic_file.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace attitude::golden {

namespace {

void count(Totals& t, const ImageResult& r) {
    switch (r.status) {
        case Status::Passed:
        case Status::Blessed:
            ++t.passed;
            break;
        case Status::Failed:
            ++t.failed;
            break;
        case Status::Missing:
            ++t.missing;
            break;
        case Status::Error:
            ++t.errors;
            break;
        case Status::NotRun:
            ++t.not_run;
            break;
    }
    if (r.bad_scenario) ++t.bad_scenarios;
    if (r.driver_note.starts_with("driver changed")) ++t.driver_changed;
}

// For HTML text and attributes and for XML alike.
std::string xml_escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                // XML 1.0 allows no control characters but tab and newlines.
                if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
                    out += ' ';
                else
                    out += c;
        }
    }
    return out;
}

// An image that opens alone, at its own size, when clicked.
std::string linked_image(const std::string& file, const char* alt) {
    return "<a href=\"" + xml_escaped(file) + "\"><img src=\"" + xml_escaped(file) + "\" alt=\"" +
           alt + "\"></a>";
}

std::string image_name(const ImageResult& r) {
    if (r.frames <= 1) return r.name;
    char number[16];
    std::snprintf(number, sizeof number, "-%04zu", r.frame);
    return r.name + number;
}

// v with `decimals` digits after the point.
std::string number(int decimals, double v) {
    char s[64];
    std::snprintf(s, sizeof s, "%.*f", decimals, v);
    return s;
}

const char* kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; background: #f4f5f7; color: #1d2125; }
h1 { font-size: 1.4em; margin: 0 0 0.3em; }
.summary { font-size: 1.1em; margin-bottom: 1em; }
.case { background: #fff; border-left: 6px solid #aaa; margin: 0.8em 0; padding: 0.6em 0.9em; }
.case.failed, .case.error { border-color: #d1242f; }
.case.missing { border-color: #bf8700; }
.case.passed { border-color: #1a7f37; }
.status { font-weight: 700; text-transform: uppercase; }
.failed .status, .error .status { color: #d1242f; }
.missing .status { color: #bf8700; }
.passed .status { color: #1a7f37; }
.numbers, .driver { font-family: ui-monospace, monospace; font-size: 12px; }
.driver { color: #8250df; }
.description { color: #57606a; font-size: 13px; margin: 0.2em 0; max-width: 60em; }
.images { display: flex; gap: 12px; flex-wrap: wrap; margin-top: 0.5em; }
figure { margin: 0; }
figcaption { font-size: 12px; color: #57606a; }
img { display: block; max-width: 420px; border: 1px solid #d0d7de;
      background: repeating-conic-gradient(#ccc 0% 25%, #fff 0% 50%) 50% / 16px 16px; }
.flick { position: relative; }
.flick img.actual { position: absolute; top: 0; left: 0; visibility: hidden; }
.flick:hover img.actual { visibility: visible; }
#one-to-one:checked ~ main img { max-width: none; }
.toggle { display: inline-block; margin: 0.3em 0 0.6em; font-size: 13px; }
table.passed-list img { max-width: 160px; }
#one-to-one:checked ~ main table.passed-list img { max-width: none; }
#zoom-4:checked ~ main .images img { max-width: none; zoom: 4; image-rendering: pixelated; }
table.passed-list { border-collapse: collapse; background: #fff; }
table.passed-list td, table.passed-list th { padding: 2px 8px; border-bottom: 1px solid #eee; text-align: left; font-size: 12px; }
)";

}  // namespace

Totals totals(const BackendReport& report) {
    Totals t;
    for (const auto& r : report.images)
        count(t, r);
    return t;
}

Totals totals(const std::vector<BackendReport>& reports) {
    Totals t;
    for (const auto& b : reports)
        for (const auto& r : b.images)
            count(t, r);
    return t;
}

std::string summary_line(const std::vector<BackendReport>& reports, double seconds,
                         const std::string& report_path) {
    const Totals t = totals(reports);
    std::string s = "golden: " + std::to_string(t.passed) + " passed, " + std::to_string(t.failed) +
                    " failed, " + std::to_string(t.missing) + " missing";
    if (t.errors) s += ", " + std::to_string(t.errors) + " errors";
    if (t.bad_scenarios)
        s += ", " + std::to_string(t.bad_scenarios) +
             " of them from scenario files that are not usable";
    if (t.not_run) s += ", " + std::to_string(t.not_run) + " not run";
    s += " (";
    for (std::size_t i = 0; i < reports.size(); ++i) {
        const Totals b = totals(reports[i]);
        s += (i ? ", " : "") + std::string(render::backend_id(reports[i].backend)) + " ";
        s += reports[i].device_ok ? std::to_string(b.passed) + "/" + std::to_string(b.images())
                                  : "no device";
    }
    s += ") in " + number(1, seconds) + " s";
    if (t.driver_changed)
        s += "; warning: " + std::to_string(t.driver_changed) + " image" +
             (t.driver_changed == 1 ? "" : "s") + " blessed with another driver (see the report)";
    if (!report_path.empty()) s += "; report: " + report_path;
    return s;
}

std::string bless_command(const ImageResult& r, const std::string& goldens) {
    return "attitude golden bless " + fs::absolute(goldens).lexically_normal().string() +
           " --backend " + std::string(render::backend_id(r.backend)) + " --only " + r.name +
           (r.golden_set.empty() ? "" : " --set " + r.golden_set);
}

Result<bool> write_report(const std::vector<BackendReport>& reports, const std::string& goldens,
                          const std::string& results, const RunState& state) {
    const double seconds = state.seconds;
    // results.json: the summary, then every image as the workers reported it.
    const Totals t = totals(reports);
    json backends = json::array(), images = json::array();
    for (const auto& b : reports) {
        json j = json::parse(to_json(b));
        const Totals bt = totals(b);
        backends.push_back({{"backend", j["backend"]},
                            {"device_ok", b.device_ok},
                            {"device_error", b.device_error},
                            {"device", j["device"]},
                            {"passed", bt.passed},
                            {"images", bt.images()},
                            {"seconds", b.seconds}});
        for (auto& i : j["images"])
            images.push_back(std::move(i));
    }
    const json summary = {
        {"goldens", fs::absolute(goldens).lexically_normal().string()},
        {"results", fs::absolute(results).lexically_normal().string()},
        {"finished", state.finished},
        {"interrupted", state.interrupted.empty() ? json(nullptr) : json(state.interrupted)},
        {"exit_status", state.finished ? json(state.exit_status) : json(nullptr)},
        {"passed", t.passed},
        {"failed", t.failed},
        {"missing", t.missing},
        {"errors", t.errors},
        {"bad_scenarios", t.bad_scenarios},
        {"not_run", t.not_run},
        {"driver_changed", t.driver_changed},
        {"orphans", state.orphans},
        {"strict", state.strict},
        {"shard", state.shard ? json{{"index", state.shard->index},
                                     {"count", state.shard->count},
                                     {"cases", state.shard_cases},
                                     {"all_cases", state.all_cases}}
                              : json(nullptr)},
        {"problems", state.problems},
        {"merged_from", state.merged_from},
        {"seconds", seconds},
        {"summary", summary_line(reports, seconds, "")},
        {"backends", backends},
        {"images", images}};
    if (auto w = write_file_atomically((fs::path(results) / "results.json").string(),
                                       summary.dump(2) + "\n");
        !w)
        return w;

    // index.html: failures first, in full; then one table of what passed.
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>attitude golden "
         "report</title><style>"
      << kStyle << "</style></head><body>\n<h1>attitude golden report</h1>\n<p class=\"summary\">"
      << xml_escaped(summary_line(reports, seconds, "")) << "</p>\n";
    if (!state.finished)
        h << "<p class=\"summary\"><b>This run has not finished</b> (or was killed): what follows "
             "is all it had "
             "done.</p>\n";
    if (!state.interrupted.empty())
        h << "<p class=\"summary\"><b>Interrupted by " << xml_escaped(state.interrupted)
          << "</b>: the images not run are listed at the end.</p>\n";
    if (state.shard)
        h << "<p class=\"summary\">Shard " << state.shard->index << " of " << state.shard->count
          << ": " << state.shard_cases << " of the folder's " << state.all_cases
          << " scenarios (attitude golden merge joins the shards' results).</p>\n";
    if (!state.merged_from.empty()) {
        h << "<p class=\"summary\">Merged from " << state.merged_from.size() << " results folders:";
        for (const auto& f : state.merged_from)
            h << " <code>" << xml_escaped(f) << "</code>";
        h << "</p>\n";
    }
    for (const auto& problem : state.problems)
        h << "<div class=\"case failed\"><div><span class=\"status\">failed</span> "
          << xml_escaped(problem) << "</div></div>\n";
    if (!state.orphans.empty()) {
        h << "<div class=\"case " << (state.strict ? "failed" : "missing")
          << "\"><div><span class=\"status\">" << (state.strict ? "failed" : "warning")
          << "</span> " << state.orphans.size()
          << " golden file(s) that no scenario accounts for (its scenario is gone, or a frame it "
             "no longer has)"
          << (state.strict ? "; --strict fails the run" : "") << ":</div>\n<div class=\"numbers\">";
        for (const auto& o : state.orphans)
            h << xml_escaped(o) << "<br>\n";
        h << "</div></div>\n";
    }
    h << "<p>Goldens: <code>" << xml_escaped(fs::absolute(goldens).lexically_normal().string())
      << "</code>. Hover over an expected image to see the actual one in its place; click an image "
         "to open "
         "it alone.</p>\n"
      // Pure CSS, no script: one box shows every image at its own size,
      // the other the failures' at 4:1 with pixels kept square.
      << "<input type=\"checkbox\" id=\"one-to-one\"><label class=\"toggle\" for=\"one-to-one\"> "
         "images at 1:1 "
         "(their own pixels, not scaled to fit)</label>\n"
      << "<input type=\"checkbox\" id=\"zoom-4\"><label class=\"toggle\" for=\"zoom-4\"> the "
         "failures' images "
         "magnified 4 times, each pixel a square (to see a difference of a few "
         "pixels)</label>\n<main>\n";
    for (const auto& b : reports) {
        h << "<p class=\"driver\">" << render::backend_id(b.backend) << ": "
          << xml_escaped(b.device_ok ? describe(b.device) : "no device: " + b.device_error)
          << "</p>\n";
    }
    std::vector<const ImageResult*> passed, not_run;
    for (const auto& b : reports)
        for (const auto& r : b.images) {
            if (r.status == Status::Passed || r.status == Status::Blessed) {
                passed.push_back(&r);
                continue;
            }
            if (r.status == Status::NotRun) {
                not_run.push_back(&r);
                continue;
            }
            const std::string frame = r.frames > 1 ? " frame " + std::to_string(r.frame) + " of " +
                                                         std::to_string(r.frames)
                                                   : "";
            h << "<div class=\"case " << status_name(r.status)
              << "\">\n<div><span class=\"status\">" << status_name(r.status) << "</span> <b>"
              << xml_escaped(r.name) << "</b>" << frame << " on " << render::backend_id(r.backend)
              << "</div>\n";
            if (!r.description.empty())
                h << "<div class=\"description\">" << xml_escaped(r.description) << "</div>\n";
            h << "<div class=\"numbers\">" << xml_escaped(r.message) << "</div>\n";
            if (r.comparison)
                h << "<div class=\"numbers\">tolerance: per-pixel threshold "
                  << r.tolerance.per_pixel_threshold << ", at most "
                  << number(3, 100 * r.tolerance.max_differing_fraction)
                  << "% differing, SSIM at least " << number(4, r.tolerance.min_ssim) << "</div>\n";
            if (!r.driver_note.empty())
                h << "<div class=\"driver\">" << xml_escaped(r.driver_note) << "</div>\n";
            if (!r.golden.empty())
                h << "<div class=\"numbers\">golden: " << xml_escaped(r.golden) << "</div>\n";
            // What accepting the render takes (a scenario that does not load
            // has nothing to accept).
            if (!r.bad_scenario && !r.actual.empty())
                h << "<div class=\"numbers\">to accept (after looking): <code>"
                  << xml_escaped(bless_command(r, goldens)) << "</code></div>\n";
            h << "<div class=\"images\">\n";
            if (!r.expected.empty()) {
                h << "<figure><a href=\"" << xml_escaped(r.expected)
                  << "\"><div class=\"flick\"><img class=\"expected\" src=\""
                  << xml_escaped(r.expected) << "\" alt=\"expected\">";
                if (!r.actual.empty())
                    h << "<img class=\"actual\" src=\"" << xml_escaped(r.actual)
                      << "\" alt=\"actual\">";
                h << "</div></a><figcaption>expected (hover: actual)</figcaption></figure>\n";
            }
            if (!r.actual.empty())
                h << "<figure>" << linked_image(r.actual, "actual")
                  << "<figcaption>actual</figcaption></figure>\n";
            if (!r.diff.empty())
                h << "<figure>" << linked_image(r.diff, "difference")
                  << "<figcaption>difference: blue within the threshold, yellow to red past "
                     "it</figcaption></figure>\n";
            h << "</div></div>\n";
        }
    if (!passed.empty()) {
        // The actual images are there with --keep-passing: then a column of them.
        const bool kept = std::any_of(passed.begin(), passed.end(),
                                      [](const ImageResult* r) { return !r->actual.empty(); });
        h << "<h2>Passed</h2>\n<table "
             "class=\"passed-list\"><tr><th>scenario</th><th>frame</th><th>backend</"
             "th><th>numbers</th><th>seconds</th>"
          << (kept ? "<th>actual</th>" : "") << "</tr>\n";
        for (const ImageResult* r : passed) {
            h << "<tr><td>" << xml_escaped(r->name) << "</td><td>"
              << (r->frames > 1 ? std::to_string(r->frame) : "") << "</td><td>"
              << render::backend_id(r->backend) << "</td><td>" << xml_escaped(r->message);
            if (!r->driver_note.empty())
                h << "<div class=\"driver\">" << xml_escaped(r->driver_note) << "</div>";
            h << "</td><td>" << number(3, r->seconds) << "</td>";
            if (kept)
                h << "<td>" << (r->actual.empty() ? "" : linked_image(r->actual, "actual"))
                  << "</td>";
            h << "</tr>\n";
        }
        h << "</table>\n";
    }
    if (!not_run.empty()) {
        h << "<h2>Not run</h2>\n<table "
             "class=\"passed-list\"><tr><th>scenario</th><th>frame</th><th>backend</th></tr>\n";
        for (const ImageResult* r : not_run)
            h << "<tr><td>" << xml_escaped(r->name) << "</td><td>"
              << (r->frames > 1 ? std::to_string(r->frame) : "") << "</td><td>"
              << render::backend_id(r->backend) << "</td></tr>\n";
        h << "</table>\n";
    }
    h << "</main></body></html>\n";
    return write_file_atomically((fs::path(results) / "index.html").string(), h.str());
}

Result<bool> write_junit(const std::vector<BackendReport>& reports, const std::string& goldens,
                         const std::string& results, const std::string& path,
                         const RunState& state) {
    const Totals t = totals(reports);
    const std::string folder = fs::absolute(results).lexically_normal().string();
    std::ostringstream x;
    // The merge's problems and --strict's orphans are testcases of their own.
    const std::size_t extra =
        state.problems.size() + (state.strict && !state.orphans.empty() ? 1 : 0);
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"attitude golden\" tests=\""
      << t.images() + extra << "\" failures=\"" << t.failed + t.missing + extra << "\" errors=\""
      << t.errors << "\" skipped=\"" << t.not_run << "\" time=\"" << number(3, state.seconds)
      << "\">\n";
    for (const auto& b : reports) {
        const Totals bt = totals(b);
        const std::string backend(render::backend_id(b.backend));
        x << "  <testsuite name=\"golden." << backend << "\" tests=\""
          << bt.images() + (b.device_ok ? 0 : 1) << "\" failures=\"" << bt.failed + bt.missing
          << "\" errors=\"" << bt.errors + (b.device_ok ? 0 : 1) << "\" skipped=\"" << bt.not_run
          << "\" time=\"" << number(3, b.seconds) << "\">\n";
        x << "    <properties><property name=\"device\" value=\""
          << xml_escaped(b.device_ok ? describe(b.device) : "no device: " + b.device_error)
          << "\"/></properties>\n";
        if (!b.device_ok)  // one testcase says why nothing ran on this backend
            x << "    <testcase classname=\"golden." << backend
              << "\" name=\"device\" time=\"0\"><error message=\"" << xml_escaped(b.device_error)
              << "\"/></testcase>\n";
        for (const auto& r : b.images) {
            x << "    <testcase classname=\"golden." << backend << "\" name=\""
              << xml_escaped(image_name(r)) << "\" file=\""
              << xml_escaped(fs::absolute(fs::path(goldens) / (r.name + ".json"))
                                 .lexically_normal()
                                 .string())
              << "\" time=\"" << number(3, r.seconds) << "\">\n";
            std::string message = r.message;
            if (!r.driver_note.empty()) message += "; " + r.driver_note;
            switch (r.status) {
                case Status::Passed:
                case Status::Blessed:
                    break;
                case Status::Failed:
                case Status::Missing:
                    x << "      <failure type=\"" << status_name(r.status) << "\" message=\""
                      << xml_escaped(message) << "\">"
                      << xml_escaped(message +
                                     "\nto accept (after looking): " + bless_command(r, goldens))
                      << "</failure>\n";
                    break;
                case Status::Error:
                    x << "      <error type=\"" << (r.bad_scenario ? "scenario" : "render")
                      << "\" message=\"" << xml_escaped(message) << "\"/>\n";
                    break;
                case Status::NotRun:
                    x << "      <skipped message=\"" << xml_escaped(message) << "\"/>\n";
                    break;
            }
            std::string out;
            if (r.status == Status::Passed && !r.driver_note.empty())
                out += "warning: " + r.driver_note + "\n";
            for (const std::string* file : {&r.expected, &r.actual, &r.diff})
                if (!file->empty())
                    out += "[[ATTACHMENT|" + (fs::path(folder) / *file).string() + "]]\n";
            if (!out.empty()) x << "      <system-out>" << xml_escaped(out) << "</system-out>\n";
            x << "    </testcase>\n";
        }
        x << "  </testsuite>\n";
    }
    if (!state.problems.empty()) {
        x << "  <testsuite name=\"golden.merge\" tests=\"" << state.problems.size()
          << "\" failures=\"" << state.problems.size() << "\">\n";
        for (std::size_t i = 0; i < state.problems.size(); ++i)
            x << "    <testcase classname=\"golden.merge\" name=\"input " << i + 1
              << "\" time=\"0\"><failure type=\"merge\" message=\""
              << xml_escaped(state.problems[i]) << "\"/></testcase>\n";
        x << "  </testsuite>\n";
    }
    if (state.strict && !state.orphans.empty()) {
        std::string list;
        for (const auto& o : state.orphans)
            list += o + "\n";
        x << "  <testsuite name=\"golden.files\" tests=\"1\" failures=\"1\">\n    <testcase "
             "classname=\"golden.files\" "
             "name=\"orphaned goldens\" time=\"0\"><failure type=\"orphans\" message=\""
          << state.orphans.size() << " golden file(s) that no scenario accounts for\">"
          << xml_escaped(list) << "</failure></testcase>\n  </testsuite>\n";
    }
    x << "</testsuites>\n";
    return write_file_atomically(path, x.str());
}

}  // namespace attitude::golden
