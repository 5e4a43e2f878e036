// The graphics API a device draws with: one name for it everywhere (the
// command line's --backend gl|vulkan, golden's results and driver records,
// the viewer's window).
#pragma once

#include <optional>
#include <string_view>

namespace attitude::render {

enum class Backend { Gl, Vulkan };

// "gl", "vulkan": as --backend and the golden files spell them.
constexpr std::string_view backend_id(Backend b) {
    return b == Backend::Gl ? "gl" : "vulkan";
}

constexpr std::optional<Backend> parse_backend(std::string_view id) {
    if (id == "gl") return Backend::Gl;
    if (id == "vulkan") return Backend::Vulkan;
    return std::nullopt;
}

}  // namespace attitude::render
