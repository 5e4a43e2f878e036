// How the viewer starts Dear ImGui's GLFW platform backend on a backend's
// window: from what the backend's registry entry says the window is
// (render::WindowApi, render/backend.hpp), so that a backend is added in one
// place, and one that is neither OpenGL nor Vulkan is started as "other",
// never as Vulkan.
#pragma once

#include "render/backend.hpp"

struct GLFWwindow;

namespace attitude::viewer {

// ImGui_ImplGlfw_InitForOpenGL, ...ForVulkan or ...ForOther.
using ImGuiGlfwInit = bool (*)(GLFWwindow* window, bool install_callbacks);
ImGuiGlfwInit imgui_glfw_init(render::Backend backend);

}  // namespace attitude::viewer
