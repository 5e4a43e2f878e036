// Map: driver records, finding the cases, file names, variants, run_backend
// (render, compare or bless), and the BackendReport JSON a worker hands over.
#include "golden/golden.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/orientation_spec.hpp"
#include "render/painter.hpp"
#include "scene/frame.hpp"
#include "scene/shot.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace attitude::golden {

// ---- driver records --------------------------------------------------------------

std::string mesa_version(std::string_view text) {
    const std::size_t at = text.find("Mesa ");
    if (at == std::string_view::npos) return "";
    std::size_t end = at + 5;
    while (end < text.size() && text[end] != ' ' && text[end] != ')' && text[end] != ',')
        ++end;
    return std::string(text.substr(at + 5, end - at - 5));
}

DriverRecord driver_record(const render::DeviceInfo& info) {
    std::string mesa = mesa_version(info.version);
    if (mesa.empty()) mesa = mesa_version(info.renderer);
    return {info.api, info.renderer, info.version, info.context, mesa};
}

std::string describe(const DriverRecord& d) {
    std::string s = d.api + " " + d.renderer + ", " + d.version + ", " + d.context;
    if (!d.mesa.empty() && d.version.find(d.mesa) == std::string::npos) s += ", Mesa " + d.mesa;
    return s;
}

std::string driver_change(const DriverRecord& blessed, const DriverRecord& now) {
    if (blessed == now) return "";
    return "driver changed since the golden was blessed: " + describe(blessed) + " -> " +
           describe(now);
}

namespace {

json driver_json(const DriverRecord& d) {
    return {{"api", d.api},
            {"renderer", d.renderer},
            {"version", d.version},
            {"context", d.context},
            {"mesa", d.mesa}};
}

}  // namespace

std::string driver_record_text(const std::string& scenario, Backend backend, std::size_t frames,
                               const std::string& blessed_by, const DriverRecord& device) {
    const json record = {{"scenario", scenario + ".json"},
                         {"backend", render::backend_id(backend)},
                         {"frames", frames},
                         {"blessed_by", blessed_by},
                         {"driver", driver_json(device)}};
    return record.dump(2) + "\n";
}

namespace {

DriverRecord driver_from(const json& j) {
    const auto str = [&](const char* k) {
        return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : "";
    };
    return {str("api"), str("renderer"), str("version"), str("context"), str("mesa")};
}

std::optional<DriverRecord> read_driver_record(const std::string& path) {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    const json j = json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return std::nullopt;
    return driver_from(j.contains("driver") ? j["driver"] : j);
}

}  // namespace

// ---- cases and file names -----------------------------------------------------------

std::string golden_file_name(const std::string& name, std::size_t frame, std::size_t frames,
                             Backend b) {
    std::string base = name;
    if (frames > 1) {
        char number[16];
        std::snprintf(number, sizeof number, "-%04zu", frame);
        base += number;
    }
    return base + "." + std::string(render::backend_id(b)) + ".png";
}

std::string driver_file_name(const std::string& name, Backend b) {
    return name + "." + std::string(render::backend_id(b)) + ".driver.json";
}

bool is_plain_relative(const std::string& path) {
    if (path.empty()) return false;
    const fs::path p(path);
    if (p.is_absolute() || p.has_root_name()) return false;
    for (const auto& part : p)
        if (part == ".." || part == "." || part.empty()) return false;
    return true;
}

namespace {

// The files of a goldens folder, its subfolders included, as paths relative
// to it with '/' between folders. Left out: hidden folders (.git), the golden
// sets of other drivers (drivers/ at the top, read apart) and results folders
// (a folder with both a results.json and an index.html: a run's --results
// inside the goldens).
std::vector<std::string> golden_folder_files(const fs::path& dir, std::error_code& ec) {
    std::vector<std::string> files;
    fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec),
        end;
    for (; !ec && it != end; it.increment(ec)) {
        const fs::directory_entry& entry = *it;
        const std::string leaf = entry.path().filename().string();
        std::error_code type_ec;
        if (entry.is_directory(type_ec)) {
            const bool results = fs::exists(entry.path() / "results.json", type_ec) &&
                                 fs::exists(entry.path() / "index.html", type_ec);
            if (leaf.starts_with('.') || (it.depth() == 0 && leaf == kDriverSetsFolder) || results)
                it.disable_recursion_pending();
            continue;
        }
        if (entry.is_regular_file(type_ec))
            files.push_back(entry.path().lexically_relative(dir).generic_string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

std::vector<std::string> driver_sets(const std::string& dir) {
    std::vector<std::string> sets;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(fs::path(dir) / kDriverSetsFolder, ec))
        if (entry.is_directory(ec) && is_set_name(entry.path().filename().string()))
            sets.push_back(entry.path().filename().string());
    std::sort(sets.begin(), sets.end());
    return sets;
}

bool is_set_name(const std::string& name) {
    return !name.empty() && name.size() <= 64 && name.front() != '.' &&
           std::all_of(name.begin(), name.end(), [](char ch) {
               return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                      (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' || ch == '.';
           });
}

std::string golden_root(const std::string& dir, const std::string& name, Backend b,
                        const DriverRecord& device, std::string* set) {
    for (const std::string& candidate : driver_sets(dir)) {
        const fs::path root = fs::path(dir) / kDriverSetsFolder / candidate;
        const auto record = read_driver_record((root / driver_file_name(name, b)).string());
        if (record && record->api == device.api && record->renderer == device.renderer) {
            if (set) *set = candidate;
            return root.string();
        }
    }
    if (set) set->clear();
    return dir;
}

Result<std::vector<Case>> find_cases(const std::string& dir, const std::vector<std::string>& only,
                                     const std::string& data_folder) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return error(dir + ": not a folder of golden scenarios");
    std::vector<std::string> names;
    for (const std::string& file : golden_folder_files(dir, ec)) {
        if (!file.ends_with(".json") || file.ends_with(".driver.json")) continue;
        names.push_back(file.substr(0, file.size() - 5));
    }
    if (ec) return error(dir + ": cannot list the folder (" + ec.message() + ")");
    std::sort(names.begin(), names.end());
    for (const auto& wanted : only)
        if (std::find(names.begin(), names.end(), wanted) == names.end())
            return error("--only " + wanted + ": no scenario " + wanted + ".json in " + dir);
    std::vector<Case> cases;
    // Each model is loaded (to check it) once, however many scenarios draw
    // it: a large suite of the bundled aircraft loads it once, not per case.
    std::map<std::string, std::string> model_errors;  // model key -> "" or the loader's message
    for (const auto& name : names) {
        if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
        Case c;
        c.name = name;
        c.scenario_path = (fs::path(dir) / (name + ".json")).string();
        auto s = load_scenario_file(c.scenario_path);
        if (s) {
            if (auto keys = scene::read_animation_keys(s.value()); !keys)
                s = error(c.scenario_path + ": " + keys.error().message);
        }
        if (!s) {
            c.error = s.error().message;
        } else {
            c.scenario = std::move(s).value();
            const std::string key = c.scenario.model.path + "|" +
                                    std::to_string(int(c.scenario.model.placement)) + "|" +
                                    std::to_string(c.scenario.model.scene.value_or(-1));
            auto known = model_errors.find(key);
            if (known == model_errors.end()) {
                auto model = scene::load_scenario_model(c.scenario, data_folder);
                known =
                    model_errors.emplace(key, model ? std::string() : model.error().message).first;
            }
            if (!known->second.empty())
                c.error = c.scenario_path + ": $.model.path: " + known->second;
            else
                c.frames = scene::image_count(c.scenario);
        }
        cases.push_back(std::move(c));
    }
    if (cases.empty()) return error(dir + ": no scenario files (NAME.json) to test");
    return cases;
}

std::string alternate_golden(const std::string& golden, int k) {
    // NAME[-NNNN].BACKEND.png -> NAME[-NNNN].BACKEND.K.png
    return golden.substr(0, golden.size() - 4) + "." + std::to_string(k) + ".png";
}

std::vector<std::string> orphaned_goldens(const std::string& dir, const std::vector<Case>& cases) {
    std::map<std::string, std::size_t>
        frames;  // scenario -> its frame count (0: not usable, any golden goes)
    for (const Case& c : cases)
        frames[c.name] = c.error.empty() ? c.frames : 0;
    std::vector<std::string> orphans;
    std::error_code ec;
    // DIR itself, then each golden set of DIR/drivers/: the same names.
    std::vector<fs::path> roots{fs::path(dir)};
    for (const std::string& set : driver_sets(dir))
        roots.push_back(fs::path(dir) / kDriverSetsFolder / set);
    for (const fs::path& root : roots)
        for (const std::string& file : golden_folder_files(root, ec)) {
            // NAME.BACKEND.driver.json or NAME[-NNNN].BACKEND.png, BACKEND any registered one's id.
            std::string stem;
            bool record = false;
            // An accepted alternate, NAME[-NNNN].BACKEND.K.png, counts as its golden.
            std::string base = file;
            if (const std::size_t dot =
                    file.size() >= 6 ? file.rfind('.', file.size() - 5) : std::string::npos;
                dot != std::string::npos && file.ends_with(".png") && dot + 1 < file.size() - 4 &&
                std::all_of(file.begin() + static_cast<std::ptrdiff_t>(dot) + 1, file.end() - 4,
                            [](char ch) { return ch >= '0' && ch <= '9'; }))
                base = file.substr(0, dot) + ".png";
            for (const Backend backend : render::registered_backends()) {
                for (const bool is_record : {true, false}) {
                    const std::string tail = "." + std::string(render::backend_id(backend)) +
                                             (is_record ? ".driver.json" : ".png");
                    if (base.size() > tail.size() && base.ends_with(tail)) {
                        stem = base.substr(0, base.size() - tail.size());
                        record = is_record;
                    }
                }
            }
            if (stem.empty()) continue;
            std::string name = stem;
            std::optional<std::size_t> frame;
            if (!record && stem.size() > 5 && stem[stem.size() - 5] == '-' &&
                std::all_of(stem.end() - 4, stem.end(),
                            [](char ch) { return ch >= '0' && ch <= '9'; })) {
                const std::string number = stem.substr(stem.size() - 4);
                if (!frames.count(stem)) {  // "NAME-0001" could itself be a scenario's name
                    name = stem.substr(0, stem.size() - 5);
                    frame = std::stoul(number);
                }
            }
            const auto it = frames.find(name);
            bool orphan = it == frames.end();
            if (!orphan && !record && it->second > 0)
                orphan = it->second == 1 ? frame.has_value()
                                         : !frame.has_value() || *frame >= it->second;
            if (orphan) orphans.push_back((root / file).string());
        }
    std::sort(orphans.begin(), orphans.end());
    return orphans;
}

// ---- variants ----------------------------------------------------------------------

std::vector<std::string> variant_names() {
    return {"key-off-half-degree", "methods-swapped",      "t-off-0.02",
            "fov-off-1-degree",    "light-changed",        "culling-reversed",
            "key-times-shifted",   "label-colour-changed", "label-size-plus-one",
            "line-width-plus-one"};
}

namespace {

template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// The key turned by `d` in its own authored form, so that the methods that use
// the authored numbers see a key half a degree off and nothing else.
Orientation nudged(const Orientation& o, Radians d) {
    const Mat3 turn = rotation_about(Axis::X, d);
    const auto form = [](Orientation::Form f) { return Orientation(std::move(f)); };
    return std::visit(Overloaded{
                          [&](FixedAngles f) {
                              f.a = f.a + d;
                              return form(f);
                          },
                          [&](EulerAngles e) {
                              e.a = e.a + d;
                              return form(e);
                          },
                          [&](AxisAngle aa) {
                              aa.angle = aa.angle + d;
                              return form(aa);
                          },
                          [&](Quat q) {
                              return form(to_quat(AxisAngle{{1, 0, 0}, d}) * q);
                          },
                          [&](ExpMap e) {
                              const double n = length(e.v);
                              if (n < 1e-12) return form(ExpMap{{d.value, 0, 0}});
                              return form(ExpMap{((n + d.value) / n) * e.v});
                          },
                          [&](const Mat3& m) { return form(turn * m); },
                          [&](const DirectionCosines& dc) { return form(turn * dc.matrix); },
                      },
                      o.form());
}

}  // namespace

Result<bool> apply_variant(const std::string& variant, Scenario& s, model::Model& m) {
    if (variant == "key-off-half-degree") {
        s.keys.to = nudged(*s.keys.to, Radians(Degrees(0.5)));
        if (!s.keys.sequence.empty())
            s.keys.sequence.back().key = *s.keys.to;  // the last key of a sequence
    } else if (variant == "methods-swapped") {
        // The first two methods trade places, else the first two curves.
        if (s.methods.size() >= 2)
            std::swap(s.methods[0], s.methods[1]);
        else if (s.curves.size() >= 2)
            std::swap(s.curves[0], s.curves[1]);
        else
            return error(
                "--variant methods-swapped: the scenario shows fewer than two methods or two "
                "curves");
    } else if (variant == "t-off-0.02") {
        std::vector<double> ts = t_values(s);
        for (double& t : ts)
            t = t + 0.02 <= 1.0 ? t + 0.02 : t - 0.02;
        s.t = ts;
        s.frames.reset();
    } else if (variant == "fov-off-1-degree") {
        // Fitted, the angle is computed: the one fit shows, fixed, wider.
        if (s.observer.framing == Scenario::ObserverSettings::Framing::Fit)
            s.observer = scene::observer_at_shown_angle(s, scene::radius_about_origin(m));
        s.observer.fov_deg += 1;
    } else if (variant == "light-changed") {
        // The light turned 10 degrees about world y.
        s.lighting.direction = rotation_about(Axis::Y, Radians(Degrees(10))) * s.lighting.direction;
    } else if (variant == "culling-reversed") {
        // What reversed culling would show, without touching the devices:
        // every triangle wound the other way, so the back faces are drawn.
        for (auto& p : m.primitives)
            for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3)
                std::swap(p.indices[i + 1], p.indices[i + 2]);
    } else if (variant == "label-colour-changed") {
        // The labels in a light grey that is neither ink (what a contrast
        // rule gone wrong would draw).
        if (!s.overlays.labels)
            return error("--variant label-colour-changed: the scenario draws no labels");
        s.overlays.label_color = Rgba{0.75, 0.75, 0.75, 1};
    } else if (variant == "label-size-plus-one") {
        // The type one pixel larger than the frame chose for itself.
        if (!s.overlays.labels)
            return error("--variant label-size-plus-one: the scenario draws no labels");
        if (s.roundoff)
            return error(
                "--variant label-size-plus-one: not for a round-off scenario (its run is the "
                "cost)");
        auto shot = scene::Shot::create(s, scene::share_model(m));
        if (!shot) return shot.error();
        const scene::Plan plan = shot->plan(0);
        if (plan.labels.empty())
            return error("--variant label-size-plus-one: the scenario draws no labels");
        s.overlays.label_size = double(plan.labels.front().size) + 1;
        s.overlays.label_size_unit = SizeUnit::Pixels;
    } else if (variant == "line-width-plus-one") {
        // The overlay lines one pixel wider than the image's default.
        s.overlays.line_width = scene::line_width(overlays_in_pixels(s), s.image.height) + 1;
        s.overlays.line_width_unit = SizeUnit::Pixels;
    } else if (variant == "key-times-shifted") {
        // Each interior key of a sequence a tenth of its shorter neighbouring
        // segment later: the same keys, drawn at the wrong times.
        auto& keys = s.keys.sequence;
        if (keys.size() < 3)
            return error(
                "--variant key-times-shifted: the scenario has no interior keys (it needs a "
                "sequence of three or more)");
        std::vector<Keyframe> shifted = keys;
        for (std::size_t i = 1; i + 1 < keys.size(); ++i)
            shifted[i].time +=
                0.1 * std::min(keys[i].time - keys[i - 1].time, keys[i + 1].time - keys[i].time);
        set_sequence(s, std::move(shifted));
    } else {
        std::string names;
        for (const auto& n : variant_names())
            names += (names.empty() ? "" : ", ") + n;
        return error("--variant '" + variant + "': unknown (valid: " + names + ")");
    }
    return true;
}

// ---- run_backend ---------------------------------------------------------------------

std::string_view status_name(Status s) {
    switch (s) {
        case Status::Passed:
            return "passed";
        case Status::Failed:
            return "failed";
        case Status::Missing:
            return "missing";
        case Status::Error:
            return "error";
        case Status::Blessed:
            return "blessed";
        case Status::NotRun:
            return "not-run";
    }
    return "error";
}

namespace {

Tolerance tolerance_of(const Scenario& s) {
    return {s.golden.per_pixel_threshold, s.golden.max_differing_fraction, s.golden.min_ssim};
}

// A results-folder file name for one image: NAME[-NNNN].BACKEND.KIND.png.
std::string result_file(const ImageResult& r, const char* kind) {
    std::string g = golden_file_name(r.name, r.frame, r.frames, r.backend);
    return g.substr(0, g.size() - 4) + "." + kind + ".png";
}

}  // namespace

BackendReport run_backend(Backend backend, const std::vector<Case>& cases, const RunOptions& o,
                          std::ostream& progress) {
    const auto started = std::chrono::steady_clock::now();
    const std::string tag = "[" + std::string(render::backend_id(backend)) + "] ";
    BackendReport report;
    report.backend = backend;
    const auto finish = [&] {
        report.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        return report;
    };
    // Golden picks the Vulkan device itself (lavapipe, else the first): only
    // OpenGL's context kind comes from the command line.
    render::HeadlessOptions headless;
    headless.gl_context = o.gl_context;
    auto device = render::create_headless(backend, headless);
    if (!device) {
        report.device_error = device.error().message;
        return finish();
    }
    report.device_ok = true;
    report.device = driver_record((*device)->info());

    // One load and one upload per model: the painter keeps a model's mesh on
    // the device while a shot holds the model. A variant that changes the
    // model (culling-reversed) gets a copy of its own.
    render::Painter painter(**device);
    std::map<std::string, scene::ModelRef> models;
    const auto stopped = [&] { return o.stop && o.stop->load(); };
    for (const Case& c : cases) {
        Scenario s = c.scenario;
        ImageResult base;
        base.name = c.name;
        base.backend = backend;
        base.tolerance = tolerance_of(s);
        base.description = s.description;
        const auto fail_case = [&](const std::string& message) {
            ImageResult r = base;
            r.frames = c.frames;
            r.status = Status::Error;
            r.message = message;
            r.bad_scenario = !c.error.empty();
            progress << tag << c.name << ": error: " << message << "\n" << std::flush;
            report.images.push_back(r);
        };
        if (!c.error.empty()) {
            fail_case(c.error);
            continue;
        }
        if (stopped()) {  // interrupted: every frame of what is left is not run
            for (std::size_t f = 0; f < c.frames; ++f) {
                ImageResult r = base;
                r.frame = f, r.frames = c.frames;
                r.status = Status::NotRun;
                r.message = "not run: the run was interrupted";
                report.images.push_back(r);
            }
            continue;
        }
        const auto case_started = std::chrono::steady_clock::now();
        const std::string key = s.model.path + "|" + std::to_string(int(s.model.placement)) + "|" +
                                std::to_string(s.model.scene.value_or(-1));
        auto cached = models.find(key);
        if (cached == models.end()) {
            auto model = scene::load_scenario_model(s, o.data_folder);
            if (!model) {
                fail_case(model.error().message);
                continue;
            }
            cached = models.emplace(key, scene::share_model(std::move(model).value())).first;
        }
        scene::ModelRef model = cached->second;
        if (!o.variant.empty()) {
            model::Model changed = *model.model;
            if (auto v = apply_variant(o.variant, s, changed); !v) {
                fail_case(v.error().message);
                continue;
            }
            model = scene::share_model(std::move(changed));
        }
        auto shot = scene::Shot::create(s, model);
        if (!shot) {
            fail_case(shot.error().message);
            continue;
        }
        const std::size_t frames = shot->image_count();
        std::vector<render::Image> images;
        std::vector<double> render_seconds;  // each frame's, the case's set-up in the first
        std::string render_error;
        auto frame_started = case_started;
        for (std::size_t f = 0; f < frames; ++f) {
            auto image = painter.draw_image(shot->plan(f));
            if (!image) {
                render_error = "frame " + std::to_string(f) + ": " + image.error().message;
                break;
            }
            images.push_back(std::move(image).value());
            const auto now = std::chrono::steady_clock::now();
            render_seconds.push_back(std::chrono::duration<double>(now - frame_started).count());
            frame_started = now;
        }
        if (!render_error.empty()) {
            fail_case(render_error);  // and nothing blessed: every frame or none
            continue;
        }

        // Where this case's goldens are: the set named for bless, else the
        // set whose record of the case names this device's renderer, else DIR.
        std::string set = o.set;
        const std::string root =
            o.bless
                ? (o.set.empty() ? o.dir : (fs::path(o.dir) / kDriverSetsFolder / o.set).string())
                : golden_root(o.dir, c.name, backend, report.device, &set);
        base.golden_set = set;
        const std::string record_path =
            (fs::path(root) / driver_file_name(c.name, backend)).string();
        if (o.bless) {
            std::string written;
            bool ok = true;
            for (std::size_t f = 0; f < frames && ok; ++f) {
                ImageResult r = base;
                r.frame = f, r.frames = frames;
                r.golden = (fs::path(root) / golden_file_name(c.name, f, frames, backend)).string();
                std::error_code ec;
                fs::create_directories(fs::path(r.golden).parent_path(), ec);
                if (auto w = render::write_png(images[f], r.golden); !w) {
                    r.status = Status::Error;
                    r.message = w.error().message;
                    ok = false;
                } else {
                    r.status = Status::Blessed;
                    r.message = "wrote " + r.golden + " (" + std::to_string(images[f].width) + "x" +
                                std::to_string(images[f].height) + ")";
                }
                if (!o.quiet || !ok) progress << tag << r.message << "\n" << std::flush;
                report.images.push_back(r);
            }
            if (ok) {
                const std::string record = driver_record_text(
                    c.name, backend, frames, std::string("attitude ") + ATTITUDE_GOLDEN_VERSION,
                    report.device);
                if (auto w = write_file_atomically(record_path, record); !w) {
                    report.images.back().status = Status::Error;
                    report.images.back().message = w.error().message;
                    progress << tag << w.error().message << "\n" << std::flush;
                } else if (!o.quiet) {
                    progress << tag << "wrote " << record_path << "\n" << std::flush;
                }
                // A scenario that now has fewer frames leaves no stale goldens behind.
                std::error_code ec;
                for (std::size_t f = frames > 1 ? frames : 0;; ++f) {
                    const fs::path stale = fs::path(root) / golden_file_name(c.name, f, 2, backend);
                    if (!fs::remove(stale, ec)) break;
                }
                if (frames > 1)
                    fs::remove(fs::path(root) / golden_file_name(c.name, 0, 1, backend), ec);
            }
            continue;
        }

        const std::optional<DriverRecord> blessed = read_driver_record(record_path);
        for (std::size_t f = 0; f < frames; ++f) {
            const auto compare_started = std::chrono::steady_clock::now();
            ImageResult r = base;
            r.frame = f, r.frames = frames;
            r.golden = (fs::path(root) / golden_file_name(c.name, f, frames, backend)).string();
            r.blessed_with = blessed;
            const render::Image& actual = images[f];
            std::error_code ec;
            const auto write_result = [&](const char* kind, const render::Image& image,
                                          std::string& field) {
                const std::string file = result_file(r, kind);
                // A scenario in a subfolder of the goldens has its results in
                // the same subfolder of the results.
                fs::create_directories((fs::path(o.results) / file).parent_path(), ec);
                if (auto w = render::write_png(image, (fs::path(o.results) / file).string()); w)
                    field = file;
                else
                    r.message += "; " + w.error().message;
            };
            if (!fs::exists(r.golden, ec)) {
                r.status = Status::Missing;
                r.message = "no golden " + r.golden + " (look at the actual image, then bless it)";
                write_result("actual", actual, r.actual);
            } else if (auto expected = render::read_png(r.golden); !expected) {
                r.status = Status::Error;
                r.message = expected.error().message;
                write_result("actual", actual, r.actual);
            } else {
                r.comparison = compare_images(*expected, actual, r.tolerance);
                r.status = r.comparison->passed ? Status::Passed : Status::Failed;
                r.message = r.comparison->summary;
                // Other accepted renders (NAME.BACKEND.2.png, .3.png, ...: a
                // second driver's, say): any one that matches passes. The
                // report keeps the primary golden's figures on a failure.
                for (int k = 2; !r.comparison->passed; ++k) {
                    const std::string alternate = alternate_golden(r.golden, k);
                    if (!fs::exists(alternate, ec)) break;
                    auto other = render::read_png(alternate);
                    if (!other) continue;
                    const Comparison matched = compare_images(*other, actual, r.tolerance);
                    if (!matched.passed) continue;
                    r.comparison = matched;
                    r.status = Status::Passed;
                    r.message = matched.summary + " (against accepted render " + std::to_string(k) +
                                ", " + fs::path(alternate).filename().string() + ")";
                    break;
                }
                if (!r.comparison->passed || o.write_all) write_result("actual", actual, r.actual);
                if (!r.comparison->passed) {
                    write_result("expected", *expected, r.expected);
                    if (r.comparison->same_size)
                        write_result(
                            "diff",
                            diff_heat_map(*expected, actual, r.tolerance.per_pixel_threshold),
                            r.diff);
                }
            }
            // Said on a pass too: a driver that changed and still matches
            // is worth knowing before it stops matching.
            // (On a pass, a change of context alone, EGL for OSMesa, is no
            // news: the same driver drew.)
            if (blessed && r.status == Status::Passed) {
                DriverRecord same_context = *blessed;
                same_context.context = report.device.context;
                r.driver_note = driver_change(same_context, report.device);
            } else if (blessed) {
                r.driver_note = driver_change(*blessed, report.device);
            } else if (r.status != Status::Passed) {
                r.driver_note = "no driver record " + record_path;
            }
            if (!set.empty())
                r.message += " (golden set " + set + ", whose driver record names this renderer)";
            r.seconds = render_seconds[f] + std::chrono::duration<double>(
                                                std::chrono::steady_clock::now() - compare_started)
                                                .count();
            if (!o.quiet || r.status != Status::Passed) {
                progress << tag << golden_file_name(c.name, f, frames, backend) << ": "
                         << status_name(r.status) << ": " << r.message;
                if (!r.driver_note.empty()) progress << "; " << r.driver_note;
                progress << "\n" << std::flush;
            }
            report.images.push_back(std::move(r));
        }
    }
    return finish();
}

// ---- JSON ------------------------------------------------------------------------------

namespace {

json comparison_json(const Comparison& c) {
    return {{"same_size", c.same_size},
            {"expected_size", {c.expected_width, c.expected_height}},
            {"actual_size", {c.actual_width, c.actual_height}},
            {"differing_pixels", c.differing_pixels},
            {"differing_fraction", c.differing_fraction},
            {"max_channel_difference", c.max_channel_difference},
            {"ssim", c.ssim},
            {"passed", c.passed},
            {"summary", c.summary}};
}

}  // namespace

std::string to_json(const BackendReport& report) {
    json images = json::array();
    for (const auto& r : report.images) {
        json j = {{"scenario", r.name},
                  {"backend", render::backend_id(r.backend)},
                  {"frame", r.frame},
                  {"frames", r.frames},
                  {"status", status_name(r.status)},
                  {"message", r.message},
                  {"tolerance",
                   {{"per_pixel_threshold", r.tolerance.per_pixel_threshold},
                    {"max_differing_fraction", r.tolerance.max_differing_fraction},
                    {"min_ssim", r.tolerance.min_ssim}}},
                  {"comparison", r.comparison ? comparison_json(*r.comparison) : json(nullptr)},
                  {"golden", r.golden},
                  {"files", {{"expected", r.expected}, {"actual", r.actual}, {"diff", r.diff}}},
                  {"blessed_with", r.blessed_with ? driver_json(*r.blessed_with) : json(nullptr)},
                  {"driver_note", r.driver_note},
                  {"bad_scenario", r.bad_scenario},
                  {"description", r.description},
                  {"golden_set", r.golden_set},
                  {"seconds", r.seconds}};
        images.push_back(std::move(j));
    }
    const json j = {{"backend", render::backend_id(report.backend)},
                    {"device_ok", report.device_ok},
                    {"device_error", report.device_error},
                    {"device", driver_json(report.device)},
                    {"seconds", report.seconds},
                    {"images", images}};
    return j.dump(2);
}

Result<BackendReport> backend_report_from_json(const std::string& text) {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return error("not a golden backend report");
    const auto backend_of = [](const json& value) -> std::optional<Backend> {
        return value.is_string() ? render::parse_backend(value.get<std::string>()) : std::nullopt;
    };
    try {
        BackendReport r;
        const auto backend = backend_of(j.at("backend"));
        if (!backend)
            return error("a golden backend report names no backend (" + render::backend_id_list() +
                         ")");
        r.backend = *backend;
        r.device_ok = j.at("device_ok").get<bool>();
        r.device_error = j.at("device_error").get<std::string>();
        r.device = driver_from(j.at("device"));
        r.seconds = j.at("seconds").get<double>();
        for (const json& i : j.at("images")) {
            ImageResult x;
            x.name = i.at("scenario").get<std::string>();
            x.backend = backend_of(i.at("backend")).value_or(r.backend);
            x.frame = i.at("frame").get<std::size_t>();
            x.frames = i.at("frames").get<std::size_t>();
            const std::string status = i.at("status").get<std::string>();
            for (Status s : {Status::Passed, Status::Failed, Status::Missing, Status::Error,
                             Status::Blessed, Status::NotRun})
                if (status_name(s) == status) x.status = s;
            x.message = i.at("message").get<std::string>();
            const json& t = i.at("tolerance");
            x.tolerance = {t.at("per_pixel_threshold").get<int>(),
                           t.at("max_differing_fraction").get<double>(),
                           t.at("min_ssim").get<double>()};
            if (const json& c = i.at("comparison"); !c.is_null()) {
                Comparison k;
                k.same_size = c.at("same_size").get<bool>();
                k.expected_width = c.at("expected_size").at(0).get<int>();
                k.expected_height = c.at("expected_size").at(1).get<int>();
                k.actual_width = c.at("actual_size").at(0).get<int>();
                k.actual_height = c.at("actual_size").at(1).get<int>();
                k.differing_pixels = c.at("differing_pixels").get<std::size_t>();
                k.differing_fraction = c.at("differing_fraction").get<double>();
                k.max_channel_difference = c.at("max_channel_difference").get<int>();
                k.ssim = c.at("ssim").get<double>();
                k.passed = c.at("passed").get<bool>();
                k.summary = c.at("summary").get<std::string>();
                x.comparison = k;
            }
            x.golden = i.at("golden").get<std::string>();
            x.expected = i.at("files").at("expected").get<std::string>();
            x.actual = i.at("files").at("actual").get<std::string>();
            x.diff = i.at("files").at("diff").get<std::string>();
            if (const json& b = i.at("blessed_with"); !b.is_null()) x.blessed_with = driver_from(b);
            x.driver_note = i.at("driver_note").get<std::string>();
            x.bad_scenario = i.at("bad_scenario").get<bool>();
            x.description = i.at("description").get<std::string>();
            x.golden_set = i.value("golden_set", std::string());
            x.seconds = i.at("seconds").get<double>();
            r.images.push_back(std::move(x));
        }
        return r;
    } catch (const json::exception& e) {
        return error(std::string("golden backend report: ") + e.what());
    }
}

}  // namespace attitude::golden
