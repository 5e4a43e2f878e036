// The half of animated output that needs no FFmpeg: the kinds, the checks,
// and loading the module that encodes (media/ffmpeg_writer.cpp).
#include "media/animation.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

#include "core/ascii.hpp"

namespace attitude::media {

const std::vector<std::string>& animation_extensions() {
    static const std::vector<std::string> known = {".mp4", ".webm", ".gif", ".apng"};
    return known;
}

std::optional<AnimationKind> animation_kind(const std::string& extension) {
    const std::string e = ascii_lower(extension);
    if (e == ".mp4") return AnimationKind::Mp4;
    if (e == ".webm") return AnimationKind::WebM;
    if (e == ".gif") return AnimationKind::Gif;
    if (e == ".apng") return AnimationKind::Apng;
    return std::nullopt;
}

const char* extension_of(AnimationKind kind) {
    switch (kind) {
        case AnimationKind::Mp4:
            return ".mp4";
        case AnimationKind::WebM:
            return ".webm";
        case AnimationKind::Gif:
            return ".gif";
        case AnimationKind::Apng:
            return ".apng";
    }
    return "";
}

Result<bool> check_settings(const AnimationSettings& s) {
    if (s.width < 2 || s.height < 2 || s.width > 8192 || s.height > 8192)
        return error("a clip of " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                     " (each side must be 2 to 8192 pixels)");
    if (!(s.fps > 0) || s.fps > 240)
        return error("a frame rate outside (0, 240] frames per second");
    if (s.transparent && s.kind == AnimationKind::Mp4)
        return error(
            "H.264 video (.mp4) has no transparency; write .webm, .apng or .gif, or give a "
            "background");
    return true;
}

std::vector<std::string> media_module_candidates() {
    std::vector<std::string> found;
    if (const char* env = std::getenv("ATTITUDE_MEDIA_MODULE"); env && *env) return {env};
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec)
        found.push_back(
            (exe.parent_path() / ATTITUDE_MEDIA_MODULE_FROM_BIN).lexically_normal().string());
    found.push_back(ATTITUDE_BUILD_MEDIA_MODULE);
    return found;
}

std::optional<std::string> media_module_path() {
    for (const std::string& path : media_module_candidates()) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(path, ec)) return path;
    }
    return std::nullopt;
}

namespace {

// The module's entry point, loaded once per process (never unloaded: its
// writers' code must outlive them), or nullptr with why in `why`.
MediaEntryPoint entry_point(std::string& why_not) {
    static std::mutex mutex;
    static MediaEntryPoint entry = nullptr;
    static std::string failure;
    std::lock_guard lock(mutex);
    if (entry || !failure.empty()) return why_not = failure, entry;
    std::string tried;
    for (const std::string& path : media_module_candidates()) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            tried += (tried.empty() ? "" : "; ") + path + ": not there";
            continue;
        }
        void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!module) {
            const char* why = ::dlerror();
            tried +=
                (tried.empty() ? "" : "; ") + std::string(why ? why : path + ": cannot be loaded");
            continue;
        }
        entry = reinterpret_cast<MediaEntryPoint>(::dlsym(module, kMediaEntryPoint));
        if (entry) return entry;
        tried += (tried.empty() ? "" : "; ") + path + ": has no " + kMediaEntryPoint;
    }
    failure = "attitude's video writer (attitude-media.so) cannot be loaded (" + tried +
              "); it needs FFmpeg's libraries: apt-get install libavcodec59 libavformat59 "
              "libavfilter8 libswscale6";
    why_not = failure;
    return nullptr;
}

}  // namespace

Result<std::unique_ptr<AnimationWriter>> open_animation(const std::string& path,
                                                        const AnimationSettings& settings) {
    if (auto ok = check_settings(settings); !ok) return error(path + ": " + ok.error().message);
    std::string why_not;
    const MediaEntryPoint entry = entry_point(why_not);
    if (!entry) return error(path + ": " + why_not);
    OpenedWriter opened;
    entry(path.c_str(), &settings, &opened);
    if (!opened.writer) return error(opened.error.empty() ? path + ": cannot write" : opened.error);
    return std::move(opened.writer);
}

}  // namespace attitude::media
