// attitude golden run|bless|merge [DIR]: render the scenarios of a goldens
// folder and compare them with their committed images, bless new ones, or
// join the results of shards (docs/golden.md). With more than one job the
// command runs itself again as workers (--worker FILE, hidden): at least one
// per backend, more with --jobs N (each then draws a cost-balanced part of
// the cases, golden/shards.hpp), and this process joins their reports into
// the results folder.
//
// Map of this file:
//   options            add_shared_options, add_golden_command
//   interruption       SIGINT and SIGTERM stop after the case being drawn
//   results folders    prepare_results, check_junit_path (what may be written)
//   workers            start_worker, finish_worker
//   run_golden         run and bless (merge: golden_merge_command.cpp)
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/golden_folders.hpp"
#include "core/atomic_file.hpp"
#include "golden/golden.hpp"
#include "golden/report.hpp"
#include "golden/shards.hpp"
#include "render/heap_tuning.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace attitude::cli {

namespace {

void add_shared_options(CLI::App* sub, GoldenArgs& a) {
    sub->add_option(
        "DIR", a.dir,
        "the folder of scenarios (NAME.json) and their goldens (default: the current folder)");
    add_device_options(sub, a.device, kGoldenDevices);
    sub->add_option("--only", a.only, "just this scenario, by name (repeat for more)");
    sub->add_option_function<int>(
        "--jobs",
        [&a](int n) {
            a.jobs = n;
            a.jobs_given = true;
        },
        "worker processes at once, at least 1: one per backend, and with more than the backends "
        "the cases of "
        "each backend are split among its workers by cost (default: one per backend, at most one "
        "per core)");
    sub->add_flag("--quiet", a.quiet, "print only failures and the summary");
    // Test-only: render a deliberately wrong variant (docs/golden.md).
    sub->add_option("--variant", a.variant, "test-only: render a deliberately wrong variant")
        ->group("");
    // Internal: run one backend in this process and write its report to FILE.
    sub->add_option("--worker", a.worker, "internal")->group("");
}

// ---- interruption ----
// SIGINT and SIGTERM stop the run after the case being drawn: the cases not
// begun are reported as not run, and the report is written. A worker stops
// the same way; the parent passes a SIGTERM on to its workers (a terminal's
// SIGINT reaches them itself, being sent to the whole process group).
std::atomic<bool> g_stop{false};
volatile sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int signo) {
    g_signal = signo;
    g_stop.store(true);
}

void catch_stop_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: waitpid returns, and the parent passes the signal on
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

std::string signal_name(int signo) {
    return signo == SIGINT    ? "SIGINT"
           : signo == SIGTERM ? "SIGTERM"
                              : "signal " + std::to_string(signo);
}

}  // namespace

// The results folder is ours when it is new, empty, or holds a results.json
// from an earlier run (finished, interrupted or killed: the run writes one
// before it starts): then the files of that run go. Anything else is the
// user's, and untouched.
Result<bool> prepare_results(const std::string& results, bool explicitly_given,
                             const std::string& dir) {
    std::error_code ec;
    const fs::path r = fs::absolute(results).lexically_normal();
    const fs::path d = fs::absolute(dir).lexically_normal();
    if (!explicitly_given) {
        const auto [end, _] = std::mismatch(d.begin(), d.end(), r.begin(), r.end());
        if (end == d.end())
            return error("the default results folder " + r.string() + " is inside " + d.string() +
                         "; give --results");
    }
    if (fs::exists(r, ec) && !fs::is_directory(r, ec))
        return error("--results " + results + ": not a folder");
    if (fs::is_directory(r, ec) && !fs::is_empty(r, ec) && !fs::exists(r / "results.json", ec))
        return error("--results " + results +
                     ": a folder that is not empty and holds no results.json from an earlier run; "
                     "give another");
    fs::create_directories(r, ec);
    if (ec)
        return error("--results " + results + ": cannot create the folder (" + ec.message() + ")");
    // The earlier run's files, in subfolders too (scenarios in subfolders of
    // the goldens); then the subfolders that this leaves empty.
    std::vector<fs::path> folders;
    for (auto it = fs::recursive_directory_iterator(r, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const std::string f = it->path().filename().string();
        if (it->is_directory(ec)) {
            folders.push_back(it->path());
            continue;
        }
        if ((it.depth() == 0 && (f == "results.json" || f == "index.html")) ||
            f.ends_with(".actual.png") || f.ends_with(".expected.png") || f.ends_with(".diff.png"))
            fs::remove(it->path(), ec);
    }
    ec.clear();
    for (auto f = folders.rbegin(); f != folders.rend(); ++f)
        if (fs::is_empty(*f, ec)) fs::remove(*f, ec);
    return true;
}

// --junit FILE: a file of ours (JUnit written by an earlier run) or a new
// one; never a folder, and never someone else's file.
Result<bool> check_junit_path(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return error("--junit " + path + ": a folder, not a file");
    if (fs::exists(path, ec)) {
        if (!fs::is_regular_file(path, ec))
            return error("--junit " + path + ": not a regular file");
        std::ifstream in(path);
        std::string head(512, '\0');
        in.read(head.data(), static_cast<std::streamsize>(head.size()));
        head.resize(static_cast<std::size_t>(in.gcount()));
        if (head.find("<testsuites name=\"attitude golden\"") == std::string::npos)
            return error(
                "--junit " + path +
                ": the file exists and is not JUnit of an earlier golden run; give another");
    }
    const fs::path parent = fs::absolute(path).parent_path();
    if (!fs::is_directory(parent, ec))
        return error("--junit " + path + ": no folder " + parent.string());
    return true;
}

namespace {

// What --junit holds until the run ends: one error, so that a run killed
// outright fails in CI rather than passing with no tests.
Result<bool> write_unfinished_junit(const std::string& path) {
    return write_file_atomically(
        path,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"attitude golden\" "
        "tests=\"1\" errors=\"1\">\n"
        "  <testsuite name=\"golden.run\" tests=\"1\" errors=\"1\">\n"
        "    <testcase classname=\"golden.run\" name=\"finished\"><error message=\"the golden run "
        "did not finish "
        "(it was killed, or is still running)\"/></testcase>\n  </testsuite>\n</testsuites>\n");
}

std::string self_executable() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("attitude") : p.string();
}

struct Worker {
    render::Backend backend;
    pid_t pid = -1;
    std::string report_file;
};

// One worker: `backend`, the cases named (by --only), `index` to tell the
// workers of one backend apart.
Result<Worker> start_worker(render::Backend backend, const std::vector<std::string>& case_names,
                            std::size_t index, const GoldenArgs& a, const std::string& mode,
                            const std::string& results, int lp_threads) {
    Worker w{backend, -1,
             (fs::temp_directory_path() /
              ("attitude-golden-" + std::to_string(getpid()) + "-" +
               std::string(render::backend_id(backend)) + "-" + std::to_string(index) + ".json"))
                 .string()};
    std::vector<std::string> args = {self_executable(),
                                     "golden",
                                     mode,
                                     a.dir,
                                     "--backend",
                                     std::string(render::backend_id(backend)),
                                     "--worker",
                                     w.report_file};
    if (!results.empty()) args.insert(args.end(), {"--results", results});
    for (const auto& n : case_names)
        args.insert(args.end(), {"--only", n});
    if (!a.variant.empty()) args.insert(args.end(), {"--variant", a.variant});
    if (!a.set.empty()) args.insert(args.end(), {"--set", a.set});
    args.insert(args.end(), {"--gl-context", a.device.gl_context});
    if (a.quiet) args.emplace_back("--quiet");
    std::vector<char*> argv;
    for (auto& s : args)
        argv.push_back(s.data());
    argv.push_back(nullptr);

    // Two workers on a small machine: llvmpipe and lavapipe each start one
    // rasteriser thread per core unless told otherwise (LP_NUM_THREADS, read
    // at start-up), so split the cores between them unless the user chose.
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e)
        env.emplace_back(*e);
    if (lp_threads > 0) env.push_back("LP_NUM_THREADS=" + std::to_string(lp_threads));
    std::vector<char*> envp;
    for (auto& s : env)
        envp.push_back(s.data());
    envp.push_back(nullptr);

    if (const int rc = posix_spawn(&w.pid, argv[0], nullptr, nullptr, argv.data(), envp.data());
        rc != 0)
        return error("cannot start a worker for " + std::string(render::backend_id(backend)) +
                     ": " + std::strerror(rc));
    return w;
}

golden::BackendReport finish_worker(const Worker& w) {
    // Polled, so that a signal that comes just before a blocking wait is
    // still passed on: the worker stops after its case and reports.
    int status = 0;
    bool passed_on = false;
    for (;;) {
        if (g_stop.load() && !passed_on) {
            kill(w.pid, g_signal ? int(g_signal) : SIGTERM);
            passed_on = true;
        }
        const pid_t done = waitpid(w.pid, &status, WNOHANG);
        if (done == w.pid || (done < 0 && errno != EINTR)) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    golden::BackendReport failed;
    failed.backend = w.backend;
    std::ifstream in(w.report_file);
    std::stringstream text;
    text << in.rdbuf();
    std::error_code ec;
    fs::remove(w.report_file, ec);
    if (in) {
        auto r = golden::backend_report_from_json(text.str());
        if (r) return std::move(r).value();
    }
    failed.device_error =
        "the worker process for " + std::string(render::backend_id(w.backend)) +
        (WIFSIGNALED(status) ? " was killed by signal " + std::to_string(WTERMSIG(status))
                             : " exited with status " + std::to_string(WEXITSTATUS(status))) +
        " without a report";
    return failed;
}

}  // namespace

CLI::App* add_golden_command(CLI::App& app, GoldenArgs& a) {
    CLI::App* sub = app.add_subcommand(
        "golden", "Golden-image tests: render scenarios and compare them with committed images.");
    sub->require_subcommand(1);
    CLI::App* run =
        sub->add_subcommand("run",
                            "Render every scenario in DIR on each backend and compare with its "
                            "goldens (exit 0 all pass, 1 any "
                            "mismatch, missing golden or render failure, 2 bad input or a scenario "
                            "file that is not usable; "
                            "interrupted: 128 + the signal, with the report of what ran).");
    add_shared_options(run, a);
    run->add_option(
        "--results", a.results,
        "where the report goes: index.html, results.json and the images of failures (default: "
        "DIR/../golden-results)");
    run->add_flag("--keep-passing", a.keep_passing,
                  "write the actual image of passing comparisons too");
    run->add_flag(
        "--strict", a.strict,
        "fail when a golden file has no scenario, or is a frame its scenario no longer has (always "
        "reported)");
    run->add_option("--junit", a.junit,
                    "also write JUnit XML to FILE: a testcase per image and backend, failures with "
                    "their figures, "
                    "the images as attachments");
    run->add_option("--shard", a.shard,
                    "run only shard K of N (K/N, 1 <= K <= N): the cases split by cost, the same "
                    "split on every "
                    "machine; join the shards' results with golden merge");
    run->callback([&a] { a.mode = "run"; });
    CLI::App* bless = sub->add_subcommand(
        "bless", "Render the scenarios in DIR and write their goldens and driver records.");
    add_shared_options(bless, a);
    bless->add_option(
        "--from", a.from,
        "take the actual images of a run's results folder (the failed and missing ones, as CI kept "
        "them) instead of rendering again");
    bless->add_option(
        "--set", a.set,
        "write into DIR/drivers/SET/, the golden set for another driver or platform; a run takes a "
        "case's goldens from the set whose driver record names its device's renderer");
    bless->callback([&a] { a.mode = "bless"; });
    CLI::App* merge = sub->add_subcommand("merge",
                                          "Join the results folders of golden runs (the shards of "
                                          "one suite, or runs on other machines) into "
                                          "one report and one exit status (0 all pass, 1 any "
                                          "failure or a shard missing, 2 bad input).");
    merge->add_option("RESULTS", a.inputs, "the results folders to join")->required();
    merge
        ->add_option("--results", a.results,
                     "where the joined report goes (index.html, results.json, the images)")
        ->required();
    merge->add_option("--junit", a.junit, "also write JUnit XML of the joined run to FILE");
    merge->add_flag("--strict", a.strict,
                    "fail on golden files no scenario accounts for (as golden run --strict)");
    merge->add_flag("--quiet", a.quiet, "print only problems and the summary");
    merge->callback([&a] { a.mode = "merge"; });
    return sub;
}

int run_golden(const GoldenArgs& a, std::ostream& out, std::ostream& err) {
    if (a.mode == "merge") return run_golden_merge(a, out, err);
    const auto started = std::chrono::steady_clock::now();
    render::tune_heap_for_rendering();  // render/heap_tuning.hpp: fewer page faults per frame
    const auto bad = [&](const std::string& m) { return print_error(err, m), kExitBadInput; };
    const bool bless = a.mode == "bless";
    const auto devices = parse_device_args(a.device, kGoldenDevices);
    if (!devices) return bad(devices.error().message);
    const std::vector<render::Backend>& backends = devices->backends;
    if (a.jobs_given && a.jobs < 1)
        return bad("--jobs " + std::to_string(a.jobs) + ": must be at least 1");
    if (!a.worker.empty() && backends.size() != 1) return bad("--worker: needs one --backend");
    if (!a.variant.empty()) {
        const auto names = golden::variant_names();
        if (std::find(names.begin(), names.end(), a.variant) == names.end()) {
            std::string list;
            for (const auto& n : names)
                list += (list.empty() ? "" : ", ") + n;
            return bad("--variant '" + a.variant + "': unknown (valid: " + list + ")");
        }
        if (bless) return bad("--variant: only with golden run; a wrong variant is never blessed");
    }

    if (!a.set.empty() && !golden::is_set_name(a.set))
        return bad("--set " + a.set +
                   ": a set name is letters, digits, '-', '_' and '.', at most 64, not starting "
                   "with '.'");
    std::optional<golden::ShardSpec> shard;
    if (!a.shard.empty()) {
        if (bless) return bad("--shard: only with golden run");
        auto spec = golden::parse_shard(a.shard);
        if (!spec) return bad(spec.error().message);
        shard = *spec;
    }

    auto all_cases = golden::find_cases(a.dir, a.only, data_folder());
    if (!all_cases) return bad(all_cases.error().message);
    // The cases this process (and its workers) draw: all, or the shard's.
    std::vector<golden::Case> cases;
    if (shard) {
        for (std::size_t i : golden::shard_of(*all_cases, *shard))
            cases.push_back((*all_cases)[i]);
    } else {
        cases = *all_cases;
    }

    if (bless && !a.from.empty()) {
        // What a run wrote, byte for byte: nothing renders.
        auto blessed = golden::bless_from_results(a.from, a.dir, cases, backends, a.set);
        if (!blessed)
            return print_error(err, blessed.error().message),
                   blessed.error().message.starts_with("--from") ? kExitBadInput : kExitFailure;
        for (const auto& w : blessed->written)
            out << "wrote " << w << "\n";
        for (const auto& s : blessed->skipped)
            out << "skipped " << s << "\n";
        out << "golden bless --from " << a.from << ": " << blessed->written.size()
            << " files written, " << blessed->skipped.size()
            << " images skipped; look at each before committing\n";
        return kExitOk;
    }

    std::string results;
    if (!bless) {
        results = !a.results.empty()
                      ? a.results
                      : (fs::absolute(a.dir).lexically_normal().parent_path() / "golden-results")
                            .string();
        if (!a.junit.empty() && a.worker.empty())
            if (auto j = check_junit_path(a.junit); !j) return bad(j.error().message);
        if (a.worker.empty()) {
            if (auto p = prepare_results(results, !a.results.empty(), a.dir); !p)
                return bad(p.error().message);
            // A report before anything runs: a run killed outright still
            // leaves a results folder that says so (and that the next run
            // may reuse), and JUnit that fails.
            golden::RunState stub;
            stub.finished = false;
            if (auto w = golden::write_report({}, a.dir, results, stub); !w)
                return print_error(err, w.error().message), kExitFailure;
            if (!a.junit.empty())
                if (auto w = write_unfinished_junit(a.junit); !w)
                    return print_error(err, w.error().message), kExitFailure;
        }
    }
    catch_stop_signals();

    golden::RunOptions options;
    options.dir = a.dir;
    options.results = results;
    options.data_folder = data_folder();
    options.variant = a.variant;
    options.gl_context = devices->headless.gl_context;
    options.bless = bless;
    options.set = a.set;
    options.write_all = a.keep_passing;
    options.quiet = a.quiet;
    options.stop = &g_stop;

    if (!a.worker.empty()) {
        // A worker: one backend, its report to the file the parent named.
        const auto report = golden::run_backend(backends.front(), cases, options, out);
        // Whole or not at all: the parent reads it once this process ends.
        if (auto written = write_file_atomically(a.worker, golden::to_json(report)); !written)
            return print_error(err, written.error().message), kExitFailure;
        return kExitOk;
    }

    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t jobs = a.jobs > 0 ? static_cast<std::size_t>(a.jobs)
                                        : std::min<std::size_t>(backends.size(), cores);
    std::vector<golden::BackendReport> reports;
    if (jobs <= 1) {
        for (const auto b : backends)
            reports.push_back(golden::run_backend(b, cases, options, out));
    } else {
        // The workers, all at once: each backend gets jobs / backends of them
        // (the first ones one more when it does not divide), and its cases
        // are split among them by cost as shards are. A worker with no case
        // is not started; with fewer jobs than backends, one each.
        struct Plan {
            render::Backend backend;
            std::vector<std::string> names;
        };
        std::vector<Plan> plans;
        for (std::size_t b = 0; b < backends.size(); ++b) {
            const std::size_t per_backend = std::max<std::size_t>(
                1, jobs / backends.size() + (b < jobs % backends.size() ? 1 : 0));
            for (std::size_t k = 0; k < per_backend; ++k) {
                Plan plan{backends[b], {}};
                const golden::ShardSpec part{static_cast<int>(k + 1),
                                             static_cast<int>(per_backend)};
                for (std::size_t i : golden::shard_of(cases, part))
                    plan.names.push_back(cases[i].name);
                if (!plan.names.empty() || k == 0) plans.push_back(std::move(plan));
            }
        }
        const bool user_threads = std::getenv("LP_NUM_THREADS") != nullptr;
        const int lp_threads =
            user_threads ? 0 : static_cast<int>(std::max<std::size_t>(1, cores / plans.size()));
        std::vector<Worker> workers;
        std::vector<golden::BackendReport> parts;
        for (std::size_t i = 0; i < plans.size(); ++i) {
            golden::BackendReport failed;
            failed.backend = plans[i].backend;
            if (g_stop.load()) {  // interrupted before this worker began
                failed.device_error = "not started: the run was interrupted";
                parts.push_back(failed);
                continue;
            }
            if (plans[i].names.empty()) {  // no case at all (a shard can be empty): an empty report
                failed.device_ok = true;
                parts.push_back(failed);
                continue;
            }
            auto w =
                start_worker(plans[i].backend, plans[i].names, i, a, a.mode, results, lp_threads);
            if (!w) {
                failed.device_error = w.error().message;
                parts.push_back(failed);
                continue;
            }
            workers.push_back(*w);
        }
        for (const auto& w : workers)
            parts.push_back(finish_worker(w));
        reports = golden::join_reports(std::move(parts));
    }

    bool device_failed = false;
    for (const auto& r : reports)
        if (!r.device_ok) {
            print_error(err, std::string(render::backend_id(r.backend)) + ": " + r.device_error);
            device_failed = true;
        }
    const golden::Totals t = golden::totals(reports);
    // Orphans only over the whole folder: with --only, the others' goldens
    // are not this run's to judge.
    const std::vector<std::string> orphans = bless || !a.only.empty()
                                                 ? std::vector<std::string>{}
                                                 : golden::orphaned_goldens(a.dir, *all_cases);
    const std::string interrupted = g_stop.load() ? signal_name(g_signal) : "";
    const int status = !interrupted.empty() ? 128 + int(g_signal)
                       : t.bad_scenarios    ? kExitBadInput
                       : device_failed || t.failed || t.missing || t.errors || t.not_run ||
                               (a.strict && !orphans.empty())
                           ? kExitFailure
                           : kExitOk;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (bless) {
        out << "golden bless: " << t.passed << " images written, " << t.errors << " not (";
        for (std::size_t i = 0; i < reports.size(); ++i)
            out << (i ? ", " : "") << render::backend_id(reports[i].backend) << " "
                << (reports[i].device_ok ? golden::describe(reports[i].device) : "no device");
        out << "); look at each before committing\n";
        return status;
    }
    const std::string index = (fs::path(results) / "index.html").string();
    golden::RunState state;
    state.seconds = seconds;
    state.exit_status = status;
    state.interrupted = interrupted;
    state.orphans = orphans;
    state.strict = a.strict;
    state.shard = shard;
    state.shard_cases = cases.size();
    state.all_cases = all_cases->size();
    if (auto w = golden::write_report(reports, a.dir, results, state); !w) {
        print_error(err, w.error().message);
        return kExitFailure;
    }
    if (!a.junit.empty())
        if (auto w = golden::write_junit(reports, a.dir, results, a.junit, state); !w) {
            print_error(err, w.error().message);
            return kExitFailure;
        }
    out << golden::summary_line(reports, seconds, index) << "\n";
    if (shard)
        out << "golden: shard " << shard->index << "/" << shard->count << ": " << cases.size()
            << " of " << all_cases->size()
            << " scenarios; golden merge joins the shards' results\n";
    if (!orphans.empty()) {
        (a.strict ? err : out)
            << (a.strict ? "attitude: error: " : "golden: warning: ") << orphans.size()
            << " golden file(s) that no scenario accounts for (its scenario is gone, or a frame it "
               "no longer has)"
            << (a.strict ? "" : "; --strict fails on them") << ":\n";
        for (const auto& o : orphans)
            (a.strict ? err : out) << "  " << o << "\n";
    }
    if (!interrupted.empty())
        print_error(err, "interrupted by " + interrupted +
                             ": the cases not begun were not run (see the report)");
    if (t.bad_scenarios)
        print_error(err, std::to_string(t.bad_scenarios) +
                             " image(s) of scenario files that are not usable (the messages above "
                             "name each file and field)");
    return status;
}

}  // namespace attitude::cli
