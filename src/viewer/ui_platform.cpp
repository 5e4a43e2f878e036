#include "viewer/ui_platform.hpp"

#include <imgui_impl_glfw.h>

namespace attitude::viewer {

ImGuiGlfwInit imgui_glfw_init(render::Backend backend) {
    // Every WindowApi has its case, and no default: a new one is a warning
    // (an error with ATTITUDE_WERROR) until it has its ImGui call.
    switch (render::backend_info(backend).window_api) {
        case render::WindowApi::OpenGl:
            return &ImGui_ImplGlfw_InitForOpenGL;
        case render::WindowApi::Vulkan:
            return &ImGui_ImplGlfw_InitForVulkan;
        case render::WindowApi::Other:
            return &ImGui_ImplGlfw_InitForOther;
    }
    return &ImGui_ImplGlfw_InitForOther;  // not reached: the switch returns for every WindowApi
}

}  // namespace attitude::viewer
