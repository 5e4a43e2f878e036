// The Vulkan loader (libvulkan.so.1) opened with dlopen, so that a machine
// without Vulkan gets a message instead of a loader error; the names of
// Vulkan's results; the driver manifests the loader searches, for the
// factory's choice of lavapipe and the "no device" message.
#include "render/vk_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <set>

namespace attitude::render::vk {

Result<Loader> open_loader() {
    static void* handle = nullptr;
    if (!handle) handle = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!handle) return error(std::string(kNoLoader) + " (libvulkan.so.1 not found)");
    auto gipa = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(handle, "vkGetInstanceProcAddr"));
    if (!gipa)
        return error(std::string(kNoLoader) + " (libvulkan.so.1 has no vkGetInstanceProcAddr)");
    return Loader{gipa};
}

std::string result_name(VkResult r) {
    switch (r) {
        case VK_SUCCESS:
            return "VK_SUCCESS";
        case VK_NOT_READY:
            return "VK_NOT_READY";
        case VK_TIMEOUT:
            return "VK_TIMEOUT";
        case VK_INCOMPLETE:
            return "VK_INCOMPLETE";
        case VK_ERROR_OUT_OF_HOST_MEMORY:
            return "VK_ERROR_OUT_OF_HOST_MEMORY";
        case VK_ERROR_OUT_OF_DEVICE_MEMORY:
            return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
        case VK_ERROR_INITIALIZATION_FAILED:
            return "VK_ERROR_INITIALIZATION_FAILED";
        case VK_ERROR_DEVICE_LOST:
            return "VK_ERROR_DEVICE_LOST";
        case VK_ERROR_MEMORY_MAP_FAILED:
            return "VK_ERROR_MEMORY_MAP_FAILED";
        case VK_ERROR_LAYER_NOT_PRESENT:
            return "VK_ERROR_LAYER_NOT_PRESENT";
        case VK_ERROR_EXTENSION_NOT_PRESENT:
            return "VK_ERROR_EXTENSION_NOT_PRESENT";
        case VK_ERROR_FEATURE_NOT_PRESENT:
            return "VK_ERROR_FEATURE_NOT_PRESENT";
        case VK_ERROR_INCOMPATIBLE_DRIVER:
            return "VK_ERROR_INCOMPATIBLE_DRIVER";
        case VK_ERROR_TOO_MANY_OBJECTS:
            return "VK_ERROR_TOO_MANY_OBJECTS";
        case VK_ERROR_FORMAT_NOT_SUPPORTED:
            return "VK_ERROR_FORMAT_NOT_SUPPORTED";
        case VK_ERROR_OUT_OF_POOL_MEMORY:
            return "VK_ERROR_OUT_OF_POOL_MEMORY";
        case VK_SUBOPTIMAL_KHR:
            return "VK_SUBOPTIMAL_KHR";
        case VK_ERROR_OUT_OF_DATE_KHR:
            return "VK_ERROR_OUT_OF_DATE_KHR";
        case VK_ERROR_SURFACE_LOST_KHR:
            return "VK_ERROR_SURFACE_LOST_KHR";
        case VK_ERROR_NATIVE_WINDOW_IN_USE_KHR:
            return "VK_ERROR_NATIVE_WINDOW_IN_USE_KHR";
        default:
            return "VkResult " + std::to_string(static_cast<int>(r));
    }
}

Error vk_error(const char* call, VkResult r) {
    return error(std::string("Vulkan: ") + call + " failed (" + result_name(r) + ")");
}

std::vector<std::filesystem::path> driver_manifests() {
    std::vector<std::filesystem::path> dirs, found;
    const auto split = [&](const char* list, const char* fallback) {
        const std::string s = list && *list ? list : fallback;
        std::size_t start = 0;
        while (start <= s.size()) {
            const std::size_t end = std::min(s.find(':', start), s.size());
            if (end > start)
                dirs.emplace_back(std::filesystem::path(s.substr(start, end - start)) /
                                  "vulkan/icd.d");
            start = end + 1;
        }
    };
    split(std::getenv("XDG_CONFIG_DIRS"), "/etc/xdg");
    dirs.emplace_back("/etc/vulkan/icd.d");
    split(std::getenv("XDG_DATA_DIRS"), "/usr/local/share:/usr/share");
    if (const char* home = std::getenv("HOME"))
        dirs.emplace_back(std::filesystem::path(home) / ".local/share/vulkan/icd.d");
    for (const auto& d : dirs) {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(d, ec))
            if (e.path().extension() == ".json") found.push_back(e.path());
    }
    return found;
}

std::string installed_drivers() {
    std::set<std::string> found;
    for (const auto& m : driver_manifests())
        found.insert(m.filename().string());
    std::string text;
    if (found.empty()) {
        text = "no Vulkan driver is installed (no manifest in */vulkan/icd.d)";
    } else {
        text = "driver manifests installed: ";
        bool first = true;
        for (const auto& f : found)
            text += (first ? "" : ", ") + f, first = false;
    }
    for (const char* env : {"VK_DRIVER_FILES", "VK_ICD_FILENAMES"})
        if (const char* v = std::getenv(env); v && *v)
            text += std::string("; ") + env + "=" + v + " overrides the search";
    return text;
}

Error no_device() {
    return error("no Vulkan device: the loader found none (" + installed_drivers() +
                 "). Install mesa-vulkan-drivers (lavapipe, the CPU device), or try --backend gl");
}

}  // namespace attitude::render::vk
