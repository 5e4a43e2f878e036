// attitude shot: a scenario (a file, a preset, or defaults) plus command-line
// overrides, rendered headless to one PNG, or to a numbered sequence when the
// scenario has several frames (SPEC sections 6 and 7), or to one video or
// animated image of them (media/animation.hpp). A scenario with a
// roundoff section is the moon-orbit experiment (scene/roundoff.hpp).
// In a sequence, frame i is encoded and written on a worker thread while
// frame i + 1 renders.
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <ostream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/format.hpp"
#include "cli/output_path.hpp"
#include "core/numbers.hpp"
#include "core/scenario.hpp"
#include "media/animation.hpp"
#include "model/gltf_loader.hpp"
#include "render/backend.hpp"
#include "render/heap_tuning.hpp"
#include "render/painter.hpp"
#include "scene/shot.hpp"

namespace attitude::cli {

namespace {

// One PNG to standard output, whole (a pipe may take it in pieces).
Result<bool> write_to_standard_output(const render::Image& image, const render::PngInfo& info) {
    auto png = render::encode_png(image, 2, info);
    if (!png) return png.error();
    std::size_t done = 0;
    while (done < png->size()) {
        const ssize_t n = ::write(STDOUT_FILENO, png->data() + done, png->size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
            return error(std::string("standard output: cannot write (") + std::strerror(errno) +
                         ")");
        done += static_cast<std::size_t>(n);
    }
    return true;
}

// Writes frames on a thread of its own, in the order given: each to a PNG
// of its own, or into one animated file. At most kDepth frames wait, so
// memory stays flat however long the sequence; the first error stops the
// writer, and the next push or finish returns it. Each PNG is written whole
// or not at all (render::write_png), and so is an animated file
// (media::AnimationWriter).
class FrameWriter {
  public:
    using Write = std::function<Result<bool>(const render::Image&, std::size_t index)>;
    explicit FrameWriter(Write write) : write_(std::move(write)), thread_([this] { work(); }) {}
    ~FrameWriter() { (void)finish(); }
    FrameWriter(const FrameWriter&) = delete;
    FrameWriter& operator=(const FrameWriter&) = delete;

    Result<bool> push(render::Image image, std::size_t index) {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return queue_.size() < kDepth || failure_; });
        if (failure_) return error(*failure_);
        queue_.push_back({std::move(image), index});
        changed_.notify_all();
        return true;
    }

    // Waits for every frame, then says whether all were written.
    Result<bool> finish() {
        {
            std::lock_guard lock(mutex_);
            closed_ = true;
            changed_.notify_all();
        }
        if (thread_.joinable()) thread_.join();
        if (failure_) return error(*failure_);
        return true;
    }

  private:
    static constexpr std::size_t kDepth = 2;
    struct Job {
        render::Image image;
        std::size_t index = 0;
    };
    void work() {
        for (;;) {
            Job job;
            {
                std::unique_lock lock(mutex_);
                changed_.wait(lock, [&] { return !queue_.empty() || closed_; });
                if (queue_.empty()) return;
                job = std::move(queue_.front());
            }
            auto written = write_(job.image, job.index);
            std::lock_guard lock(mutex_);
            queue_.pop_front();
            if (!written) {
                failure_ = written.error().message;
                queue_.clear();
            }
            changed_.notify_all();
            if (failure_) return;
        }
    }

    const Write write_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<Job> queue_;  // the front is being written while it is in the queue
    bool closed_ = false;
    std::optional<std::string> failure_;
    std::thread thread_;  // last: starts once the members above exist
};

std::string seconds_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f s", seconds);
    return text;
}

}  // namespace

Result<EmbeddedFigure> scenario_from_png(const std::string& path) {
    // The PNG reader's rules for the file (regular, at most its size limit).
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return error(path + ": not a regular file (--scenario-from takes a PNG)");
    const auto size = std::filesystem::file_size(path, ec);
    if (ec || size > render::PngLimits{}.max_file_bytes)
        return error(path + ": cannot be read, or too large for a PNG");
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes(size);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
        return error(path + ": cannot be read");
    constexpr std::size_t kMaxScenario = std::size_t{1} << 20;  // a scenario file's own limit
    auto text =
        render::png_text(bytes.data(), bytes.size(), render::kScenarioKeyword, path, kMaxScenario);
    if (!text) return text.error();
    if (!*text)
        return error(
            path +
            ": holds no scenario (attitude shot embeds one in every PNG it writes, unless told "
            "--no-embedded-scenario; this one was not written by attitude shot)");
    const std::string folder = std::filesystem::absolute(path).parent_path().string();
    auto scenario = parse_scenario(**text, path + " (its embedded scenario)", folder);
    if (!scenario) return scenario.error();
    EmbeddedFigure figure{std::move(scenario).value(), std::nullopt};
    auto crop = render::png_text(bytes.data(), bytes.size(), render::kCropKeyword, path, 64);
    if (!crop) return crop.error();
    if (*crop) {
        auto numbers = parse_number_list(**crop, 4);
        const auto& im = figure.scenario.image;
        bool ok = numbers.ok();
        std::array<int, 4> r{};
        for (std::size_t i = 0; ok && i < 4; ++i) {
            const double v = (*numbers)[i];
            ok = v >= 0 && v <= 8192 && v == std::floor(v);
            if (ok) r[i] = static_cast<int>(v);
        }
        ok = ok && r[2] > 0 && r[3] > 0 && r[0] + r[2] <= im.width && r[1] + r[3] <= im.height;
        if (!ok)
            return error(path + ": its attitude-crop '" + **crop +
                         "' is not x,y,width,height inside its " + std::to_string(im.width) + "x" +
                         std::to_string(im.height) + " image");
        figure.crop = r;
    }
    return figure;
}

Result<Scenario> starting_scenario(const std::string& scenario_file, const std::string& preset,
                                   const std::string& scenario_png) {
    if (int(!scenario_file.empty()) + int(!preset.empty()) + int(!scenario_png.empty()) > 1)
        return error(scenario_png.empty()
                         ? "SCENARIO and --preset: give one or the other"
                         : "SCENARIO, --preset and --scenario-from: give one of them");
    if (!scenario_file.empty()) return load_scenario_file(scenario_file);
    if (!scenario_png.empty()) {
        auto figure = scenario_from_png(scenario_png);
        if (!figure) return figure.error();
        return std::move(figure).value().scenario;
    }
    if (!preset.empty()) {
        auto loaded = load_preset(preset, data_folder() + "/scenarios");
        if (!loaded) return error("--preset " + preset + ": " + loaded.error().message);
        return loaded;
    }
    return bundled_comparison();
}

std::string preset_list_text() {
    std::string names;
    for (const auto& n : preset_names())
        names += (names.empty() ? "" : ", ") + n;
    return names;
}

CLI::App* add_shot_command(CLI::App& app, ShotArgs& a) {
    CLI::App* sub =
        app.add_subcommand("shot",
                           "Render a scenario headless to a PNG, a numbered PNG sequence, or one "
                           "video or animated image (.mp4, .webm, .gif, .apng).");
    sub->add_option("SCENARIO,--scenario", a.scenario,
                    "a scenario file (docs/scenarios.md), by position or after --scenario as "
                    "interp and export take "
                    "it; default: the built-in defaults");
    sub->add_option("--preset", a.preset, "one of the chapter's presets: " + preset_list_text());
    sub->add_option("-o,--output", a.output,
                    "what to write, a new name or a regular file: a PNG (several frames: "
                    "OUT-0000.png, ..., or a "
                    "pattern such as frame-%04d.png), every frame as one .mp4, .webm, .gif or "
                    ".apng, or - for one "
                    "PNG to standard output")
        ->required();
    sub->add_option(
        "--set", a.sets,
        "override a scenario field, KEY=VALUE (repeat), e.g. --set observer.eye=0,1,-5");
    sub->add_option("--from", a.from, "key K0 (same as --set keys.from=SPEC)");
    sub->add_option("--to", a.to, "key K1 (same as --set keys.to=SPEC)");
    sub->add_option("--methods", a.methods,
                    "comma-separated method ids (same as --set methods=...)");
    sub->add_option("--t", a.t, "comma-separated t values (same as --set t=...)");
    sub->add_option("--frames", a.frames,
                    "a sequence of N frames, t = i / (N - 1) (same as --set frames=N)");
    sub->add_option("--layout", a.layout, "single, row or grid (same as --set layout=...)");
    sub->add_option("--size", a.size, "image size WIDTHxHEIGHT (same as --set size=...)");
    sub->add_option("--model", a.model, "a .gltf or .glb to draw instead of the bundled aircraft");
    sub->add_option("--background", a.background,
                    "#rrggbb or #rrggbbaa (same as --set background=...)");
    sub->add_flag("--transparent", a.transparent, "transparent background (PNG alpha)");
    add_device_options(sub, a.device, kShotDevices);
    sub->add_option("--scenario-from", a.scenario_from,
                    "the scenario embedded in a PNG that attitude shot wrote: re-render that "
                    "figure (overrides apply "
                    "on top)");
    sub->add_option("--dpi", a.dpi,
                    "the print resolution the PNG records (pHYs), in dots per inch, e.g. 300");
    sub->add_flag("--no-embedded-scenario", a.no_embedded_scenario,
                  "leave the scenario out of the PNG (it names the model's path)");
    sub->add_flag("--crop", a.crop,
                  "trim the image to what was drawn plus a margin (a sequence: to what any frame "
                  "drew, so that "
                  "every frame has one size; it is rendered twice)");
    sub->add_option("--crop-margin", a.crop_margin,
                    "the margin --crop leaves, in pixels (default: the image height / 45)");
    sub->add_option(
        "--fps", a.fps,
        "an animated output's frame rate, frames per second in (0, 240] (default 30; a .gif keeps "
        "delays in hundredths of a second, so 25 or 50 play evenly)");
    sub->add_flag("--quiet", a.quiet, "print nothing but errors");
    return sub;
}

namespace {

// --dpi, --fps and --crop-margin as numbers, each checked against the output
// asked for; messages name the option as typed.
struct ShotNumbers {
    std::optional<double> dpi;
    double fps = 30;
    std::optional<int> crop_margin;
};
Result<ShotNumbers> read_shot_numbers(const ShotArgs& a, const OutputTarget& target) {
    ShotNumbers n;
    if (!a.dpi.empty()) {
        auto value = parse_number(a.dpi);
        if (!value || !(*value > 0) || *value > 100000)
            return error("--dpi " + a.dpi + ": expected dots per inch, a number in (0, 100000]");
        n.dpi = *value;
    }
    if (!a.fps.empty()) {
        auto value = parse_number(a.fps);
        if (!target.animation) {
            std::string list;
            for (const auto& e : media::animation_extensions())
                list += (list.empty() ? "" : ", ") + e;
            return error("--fps " + a.fps + ": only for an animated output (-o NAME with " + list +
                         ")");
        }
        if (!value || !(*value > 0) || *value > 240)
            return error("--fps " + a.fps + ": expected frames per second, a number in (0, 240]");
        n.fps = *value;
    }
    if (!a.crop_margin.empty()) {
        auto value = parse_number(a.crop_margin);
        if (!a.crop) return error("--crop-margin: only with --crop");
        if (!value || !(*value >= 0) || *value > 8192 || *value != std::floor(*value))
            return error("--crop-margin " + a.crop_margin +
                         ": expected a whole number of pixels in [0, 8192]");
        n.crop_margin = static_cast<int>(*value);
    }
    return n;
}

// The scenario to draw: the file, preset, figure or defaults, then the
// shorthand options and the --sets as one batch (the rules between fields
// once everything is in, so "--layout single --set methods=slerp" works),
// its animation keys read, complete. An error names the option and the
// value as typed ("--size 100000x100000: width: ..."), not the --set KEY it
// stands for.
Result<Scenario> shot_scenario(const ShotArgs& a, std::optional<double> dpi) {
    auto start = starting_scenario(a.scenario, a.preset, a.scenario_from);
    if (!start) return start.error();
    Scenario s = std::move(start).value();
    struct Shorthand {
        const char* option;
        const char* key;
        const std::string& value;
    };
    const Shorthand shorthands[] = {{"--from", "keys.from", a.from},
                                    {"--to", "keys.to", a.to},
                                    {"--methods", "methods", a.methods},
                                    {"--t", "t", a.t},
                                    {"--frames", "frames", a.frames},
                                    {"--layout", "layout", a.layout},
                                    {"--size", "size", a.size},
                                    {"--model", "model.path", a.model},
                                    {"--background", "background", a.background}};
    std::vector<Override> overrides;
    for (const Shorthand& o : shorthands)
        if (!o.value.empty())
            overrides.push_back({o.key, o.value, std::string(o.option) + " " + o.value});
    if (a.transparent) overrides.push_back({"image.transparent", "true", "--transparent"});
    for (const std::string& assignment : a.sets) {
        auto o = parse_override(assignment);
        if (!o) return o.error();
        overrides.push_back(std::move(o).value());
    }
    // --dpi is image.dpi: the pHYs chunk, and what sizes in points are drawn at.
    if (dpi) s.image.dpi = dpi;
    if (auto r = apply_overrides(s, overrides); !r) return r.error();
    // A scenario's keys may be a rotation channel of its model's (the file does not hold them).
    if (auto keys = scene::read_animation_keys(s); !keys) return keys.error();
    if (auto complete = check_complete(s); !complete) return complete.error();
    return s;
}

// --crop: the content of every frame, found in a first pass, the margin
// added: one rectangle every frame is cut to. A single image drawn for it is
// handed back in `kept`, not drawn again.
Result<render::PixelRect> content_crop(render::Painter& painter, const scene::Shot& shot,
                                       const Scenario& s, std::optional<int> margin_asked,
                                       std::optional<render::Image>& kept) {
    const auto channel = [](double v) {
        return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
    };
    const std::uint8_t background[3] = {channel(s.image.background.r),
                                        channel(s.image.background.g),
                                        channel(s.image.background.b)};
    const std::size_t count = shot.image_count();
    std::optional<render::PixelRect> drawn;
    for (std::size_t i = 0; i < count; ++i) {
        auto image = painter.draw_image(shot.plan(i));
        if (!image) return image.error();
        if (const auto b = render::content_bounds(*image, background, s.image.transparent)) {
            if (!drawn) drawn = *b;
            const int x1 = std::max(drawn->x + drawn->width, b->x + b->width);
            const int y1 = std::max(drawn->y + drawn->height, b->y + b->height);
            drawn->x = std::min(drawn->x, b->x), drawn->y = std::min(drawn->y, b->y);
            drawn->width = x1 - drawn->x, drawn->height = y1 - drawn->y;
        }
        if (count == 1) kept = std::move(image).value();
    }
    const int margin =
        margin_asked.value_or(std::max(2, static_cast<int>(std::lround(s.image.height / 45.0))));
    return drawn ? render::with_margin(*drawn, margin, s.image.width, s.image.height)
                 : render::PixelRect{0, 0, s.image.width, s.image.height};
}

// Every image of the shot drawn, cropped and handed to the PNG writer's or
// the animation's thread (or to standard output); false with the message
// written when any step fails.
Result<bool> draw_and_write(render::Painter& painter, const scene::Shot& shot,
                            const OutputTarget& target,
                            const std::optional<render::PixelRect>& crop,
                            std::optional<render::Image> kept, media::AnimationWriter* animation,
                            const render::PngInfo& png_info, bool progress, std::ostream& err) {
    const std::size_t count = shot.image_count();
    // One image: nothing else runs while it is compressed, so both halves at
    // once. A sequence: the next frame renders meanwhile, on the other cores.
    const int png_threads = count == 1 ? 2 : 1;
    FrameWriter writer([&](const render::Image& image, std::size_t index) -> Result<bool> {
        if (animation) return animation->add(image);
        return render::write_png(image, output_file(target, index, count), png_threads, png_info);
    });
    for (std::size_t i = 0; i < count; ++i) {
        auto image =
            kept ? Result<render::Image>(std::move(*kept)) : painter.draw_image(shot.plan(i));
        kept.reset();
        if (!image) return image.error();
        if (crop) image = render::cropped(*image, *crop);
        if (target.standard_output) {  // one image (check_output)
            if (auto written = write_to_standard_output(*image, png_info); !written)
                return written.error();
            continue;
        }
        if (auto queued = writer.push(std::move(image).value(), i); !queued) return queued.error();
        if (progress) err << "\rattitude shot: frame " << (i + 1) << "/" << count << std::flush;
    }
    auto written = writer.finish();
    if (written && animation) written = animation->finish();
    if (progress) err << "\n";
    return written;
}

}  // namespace

int run_shot(const ShotArgs& a, std::ostream& out, std::ostream& err) {
    // Before anything large is allocated: the frame's buffers and LLVM's
    // allocations then come from a huge-page heap (render/heap_tuning.hpp).
    render::tune_heap_for_rendering();
    const auto bad = [&](const std::string& m) { return print_error(err, m), kExitBadInput; };
    const auto failed = [&](const std::string& m) { return print_error(err, m), kExitFailure; };
    auto target = parse_output(a.output);
    if (!target) return bad(target.error().message);
    const auto numbers = read_shot_numbers(a, *target);
    if (!numbers) return bad(numbers.error().message);
    // A figure's own crop, when it is rendered again from its PNG as it was
    // (no --crop, and the image size not overridden: checked below).
    std::optional<std::array<int, 4>> embedded_crop;
    std::optional<Scenario::Image> embedded_image;
    if (!a.scenario_from.empty() && a.scenario.empty() && a.preset.empty()) {
        auto figure = scenario_from_png(a.scenario_from);
        if (!figure) return bad(figure.error().message);
        embedded_crop = figure->crop;
        embedded_image = figure->scenario.image;
    }
    auto scenario = shot_scenario(a, numbers->dpi);
    if (!scenario) return bad(scenario.error().message);
    const Scenario& s = *scenario;
    const auto devices = parse_device_args(a.device, kShotDevices);
    if (!devices) return bad(devices.error().message);

    auto model = scene::load_scenario_model(s, data_folder());
    if (!model) return bad(model.error().message);
    // The shot (and a round-off experiment's run) before any device exists:
    // a run too large for its model is bad input, and the run's cost is the
    // CPU's alone.
    auto shot = scene::Shot::create(s, scene::share_model(std::move(model).value()));
    if (!shot) return bad(shot.error().message);
    const std::size_t count = shot->image_count();
    if (auto ok = check_output(*target, count, isatty(STDOUT_FILENO) != 0); !ok)
        return bad(ok.error().message);

    auto device = render::create_headless(devices->backends.front(), devices->headless);
    if (!device) return failed(device.error().message);
    render::Painter painter(**device);

    // What every PNG says beside its pixels: sRGB (the frame is drawn in
    // sRGB), the print size, the program, and the scenario as it stands
    // after the overrides, so that --scenario-from re-renders it.
    render::PngInfo png_info;
    png_info.srgb = true;
    png_info.dpi = s.image.dpi;
    png_info.software = std::string("attitude ") + ATTITUDE_VERSION;
    if (!a.no_embedded_scenario) png_info.scenario = to_json(s);

    // A figure rendered again from its PNG gets the crop it had, as long as
    // its image size is the same.
    std::optional<render::PixelRect> crop;
    std::optional<render::Image> kept;
    if (a.crop) {
        auto found = content_crop(painter, *shot, s, numbers->crop_margin, kept);
        if (!found) return failed(found.error().message);
        crop = *found;
    } else if (embedded_crop && embedded_image && s.image.width == embedded_image->width &&
               s.image.height == embedded_image->height) {
        crop = render::PixelRect{(*embedded_crop)[0], (*embedded_crop)[1], (*embedded_crop)[2],
                                 (*embedded_crop)[3]};
    }
    if (crop)
        png_info.crop = std::to_string(crop->x) + "," + std::to_string(crop->y) + "," +
                        std::to_string(crop->width) + "," + std::to_string(crop->height);

    const int width = crop ? crop->width : s.image.width,
              height = crop ? crop->height : s.image.height;
    // An animated file: opened (and its settings checked) before the first
    // frame renders; written on the writer's thread.
    std::unique_ptr<media::AnimationWriter> animation;
    if (target->animation) {
        media::AnimationSettings settings;
        settings.kind = *target->animation;
        settings.width = width, settings.height = height;
        settings.fps = numbers->fps;
        settings.transparent = s.image.transparent;
        settings.software = png_info.software;
        if (auto ok = media::check_settings(settings); !ok)
            return bad("-o " + target->typed + ": " + ok.error().message);
        auto opened = media::open_animation(output_file(*target, 0, 1), settings);
        if (!opened) return failed(opened.error().message);
        animation = std::move(opened).value();
    }
    const bool progress = !a.quiet && count > 1 && isatty(STDERR_FILENO);
    if (auto written = draw_and_write(painter, *shot, *target, crop, std::move(kept),
                                      animation.get(), png_info, progress, err);
        !written)
        return failed(written.error().message);
    // What the validation layer said (with --validation, or in a debug build).
    const auto messages = render::vulkan_validation_messages(**device);
    for (const auto& m : messages)
        err << "attitude: vulkan validation: " << m << "\n";
    if (a.device.validation && !messages.empty())
        return failed("--validation: the Vulkan validation layer reported " +
                      std::to_string(messages.size()) + " message(s)");
    if (!a.quiet) {
        // With the PNG on standard output, what is said goes to standard error.
        std::ostream& said = target->standard_output ? err : out;
        const auto& info = (*device)->info();
        said << "wrote "
             << (target->standard_output           ? std::string("standard output")
                 : count == 1 || target->animation ? output_file(*target, 0, 1)
                                                   : output_file(*target, 0, count) + " .. " +
                                                         output_file(*target, count - 1, count))
             << " (" << width << "x" << height
             << (animation ? ", " + std::to_string(count) + " frames at " + shortest(numbers->fps) +
                                 " fps, " + seconds_text(static_cast<double>(count) / numbers->fps)
                           : std::string())
             << (crop ? " cropped from " + std::to_string(s.image.width) + "x" +
                            std::to_string(s.image.height)
                      : "")
             << ", " << info.api << " on " << info.renderer << ", " << info.context << ")\n";
        for (const std::string& line : shot->report_lines())
            said << line << "\n";
    }
    return kExitOk;
}

}  // namespace attitude::cli
