// The Vulkan context's creation: the loader's global entry points, the
// instance (with the validation layer and its debug messenger when asked),
// the window's surface, the choice of physical device, the logical device
// with its queue and entry points, the formats it must offer, the command
// pool, buffers and fences. Also the validation log.
#include "render/vk_context.hpp"

// After vulkan.h: GLFW then declares glfwCreateWindowSurface.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <tuple>
#include <utility>

#include "core/ascii.hpp"

namespace attitude::render::vk {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::string version_string(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

// ---- validation messages ----------------------------------------------------------

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
    auto* m = static_cast<Messages*>(user);
    std::string text =
        severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ";
    if (data && data->pMessageIdName) text += std::string(data->pMessageIdName) + ": ";
    if (data && data->pMessage) text += data->pMessage;
    const std::lock_guard lock(m->mutex);
    m->list.push_back(std::move(text));
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Messages* m) {
    VkDebugUtilsMessengerCreateInfoEXT i{};
    i.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    // Every warning and error; info and verbose are the loader's chatter.
    i.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    i.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    i.pfnUserCallback = &debug_callback;
    i.pUserData = m;
    return i;
}

// ---- physical devices -------------------------------------------------------------

std::string device_names(const Context& c) {
    std::uint32_t n = 0;
    c.vk.vkEnumeratePhysicalDevices(c.instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    if (n) c.vk.vkEnumeratePhysicalDevices(c.instance, &n, devices.data());
    std::string names;
    for (std::uint32_t i = 0; i < n; ++i) {
        VkPhysicalDeviceProperties p{};
        c.vk.vkGetPhysicalDeviceProperties(devices[i], &p);
        names += std::string(names.empty() ? "" : ", ") + "'" + p.deviceName + "'";
    }
    return names.empty() ? "none" : names;
}

// Whether a device has a graphics queue family that presents to the
// window's surface, and the swapchain extension.
bool can_show_window(const Context& c, VkPhysicalDevice device) {
    std::uint32_t n = 0;
    c.vk.vkEnumerateDeviceExtensionProperties(device, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    if (n) c.vk.vkEnumerateDeviceExtensionProperties(device, nullptr, &n, exts.data());
    exts.resize(n);
    if (std::none_of(exts.begin(), exts.end(), [](const VkExtensionProperties& e) {
            return std::strcmp(e.extensionName, VK_KHR_SWAPCHAIN_EXTENSION_NAME) == 0;
        }))
        return false;
    std::uint32_t nq = 0;
    c.vk.vkGetPhysicalDeviceQueueFamilyProperties(device, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> families(nq);
    c.vk.vkGetPhysicalDeviceQueueFamilyProperties(device, &nq, families.data());
    for (std::uint32_t i = 0; i < nq; ++i) {
        VkBool32 ok = VK_FALSE;
        if ((families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) &&
            c.vk.vkGetPhysicalDeviceSurfaceSupportKHR(device, i, c.surface, &ok) == VK_SUCCESS &&
            ok)
            return true;
    }
    return false;
}

Result<VkPhysicalDevice> pick_physical_device(const Context& c, const std::string& wanted) {
    std::uint32_t n = 0;
    VkResult r = c.vk.vkEnumeratePhysicalDevices(c.instance, &n, nullptr);
    if (r != VK_SUCCESS && r != VK_INCOMPLETE) return vk_error("vkEnumeratePhysicalDevices", r);
    std::vector<VkPhysicalDevice> devices(n);
    if (n) c.vk.vkEnumeratePhysicalDevices(c.instance, &n, devices.data());
    devices.resize(n);
    if (devices.empty()) return no_device();
    std::vector<VkPhysicalDeviceProperties> props(devices.size());
    for (std::size_t i = 0; i < devices.size(); ++i)
        c.vk.vkGetPhysicalDeviceProperties(devices[i], &props[i]);
    if (!wanted.empty()) {
        for (std::size_t i = 0; i < devices.size(); ++i)
            if (ascii_lower(props[i].deviceName).find(ascii_lower(wanted)) != std::string::npos)
                return devices[i];
        std::string names;
        for (const auto& p : props)
            names += std::string(names.empty() ? "" : ", ") + "'" + p.deviceName + "'";
        return error("no Vulkan device matches '" + wanted + "'; available: " + names);
    }
    if (c.window) {
        // A window: the first device that can show it (a graphics queue
        // that presents to the surface, and VK_KHR_swapchain), GPUs
        // before CPU devices: a desktop user wants the GPU.
        std::vector<std::size_t> order;
        for (bool cpu : {false, true})
            for (std::size_t i = 0; i < devices.size(); ++i)
                if ((props[i].deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) == cpu) order.push_back(i);
        for (std::size_t i : order)
            if (can_show_window(c, devices[i])) return devices[i];
        return error("Vulkan: no device can present to this window; devices: " + device_names(c) +
                     " (install mesa-vulkan-drivers, or try --backend gl)");
    }
    // Lavapipe, the CPU device, by default: the same pixels on every machine.
    for (std::size_t i = 0; i < devices.size(); ++i)
        if (props[i].deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ||
            ascii_lower(props[i].deviceName).find("llvmpipe") != std::string::npos)
            return devices[i];
    return devices.front();
}

std::string driver_description(const Context& c, const VkPhysicalDeviceProperties& props) {
    std::uint32_t n = 0;
    c.vk.vkEnumerateDeviceExtensionProperties(c.physical, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    c.vk.vkEnumerateDeviceExtensionProperties(c.physical, nullptr, &n, exts.data());
    const bool has_driver_props =
        std::any_of(exts.begin(), exts.end(), [](const VkExtensionProperties& e) {
            return std::strcmp(e.extensionName, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME) == 0;
        });
    if (has_driver_props) {
        VkPhysicalDeviceDriverProperties driver{};
        driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
        VkPhysicalDeviceProperties2 p2{};
        p2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
        p2.pNext = &driver;
        c.vk.vkGetPhysicalDeviceProperties2(c.physical, &p2);
        if (driver.driverInfo[0]) return std::string(driver.driverName) + " " + driver.driverInfo;
    }
    return "driver " + version_string(props.driverVersion);
}

}  // namespace

// ---- the validation log -------------------------------------------------------------

ValidationLog::~ValidationLog() {
    // What the layer says while the device goes (objects left alive) has
    // no one left to read it from vulkan_validation_messages: say it here.
    const std::lock_guard lock(messages_.mutex);
    for (std::size_t i = reported_before_teardown_; i < messages_.list.size(); ++i)
        std::fprintf(stderr, "attitude: Vulkan validation at shutdown: %s\n",
                     messages_.list[i].c_str());
}

std::vector<std::string> ValidationLog::messages() const {
    const std::lock_guard lock(messages_.mutex);
    return messages_.list;
}

void ValidationLog::mark_teardown() {
    reported_before_teardown_ = messages().size();
}

// ---- set-up -----------------------------------------------------------------------

// Each step below is one of init's, in init's order: a step reads what the
// ones before it made, and the first error stops the rest (what was made
// goes with the Context). The order decides which error a user sees first.
Result<bool> Context::init(const VulkanOptions& options) {
    if (auto loaded = load_global_entry_points(); !loaded) return loaded.error();
    auto validation = validation_wanted(options);
    if (!validation) return validation.error();
    if (auto made = create_instance(*validation); !made) return made.error();
    if (*validation)
        if (auto made = create_messenger(); !made) return made.error();
    if (window)
        if (auto made = create_surface(); !made) return made.error();
    if (auto chosen = choose_physical_device(options, *validation); !chosen) return chosen.error();
    auto family = queue_family();
    if (!family) return family.error();
    if (auto made = create_device(*family); !made) return made.error();
    if (auto checked = check_formats(); !checked) return checked.error();
    return create_commands(*family);
}

// What the loader offers before there is an instance, and its version:
// everything after it is asked for as Vulkan 1.1.
Result<bool> Context::load_global_entry_points() {
#define ATTITUDE_VK_LOAD_GLOBAL(name) \
    vk.name = reinterpret_cast<PFN_##name>(vk.vkGetInstanceProcAddr(nullptr, #name));
    ATTITUDE_VK_GLOBAL(ATTITUDE_VK_LOAD_GLOBAL)
#undef ATTITUDE_VK_LOAD_GLOBAL
    if (!vk.vkCreateInstance || !vk.vkEnumerateInstanceLayerProperties ||
        !vk.vkEnumerateInstanceExtensionProperties)
        return error(std::string(kNoLoader) + " (libvulkan.so.1 lacks vkCreateInstance)");
    std::uint32_t loader_version = VK_API_VERSION_1_0;
    if (vk.vkEnumerateInstanceVersion) vk.vkEnumerateInstanceVersion(&loader_version);
    if (loader_version < VK_API_VERSION_1_1)
        return error("Vulkan 1.1 is needed; the loader offers " + version_string(loader_version) +
                     " (install a newer libvulkan1, or try --backend gl)");
    return true;
}

// Whether the validation layer goes on: when asked (an error if it is not
// installed) or, in debug builds, whenever it is installed.
Result<bool> Context::validation_wanted(const VulkanOptions& options) const {
    bool validation = options.validation;
    bool required = options.validation;
#ifndef NDEBUG
    validation = true;  // debug builds validate whenever the layer is installed
#endif
    if (validation) {
        std::uint32_t n = 0;
        vk.vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> layers(n);
        vk.vkEnumerateInstanceLayerProperties(&n, layers.data());
        const bool present =
            std::any_of(layers.begin(), layers.end(), [](const VkLayerProperties& l) {
                return std::strcmp(l.layerName, kValidationLayer) == 0;
            });
        if (!present && required)
            return error(std::string("Vulkan: validation asked for, but ") + kValidationLayer +
                         " is not installed (install vulkan-validationlayers)");
        validation = present;
    }
    return validation;
}

// The instance, with the window's surface extensions and, validating, the
// layer and debug utils; then the instance-level entry points.
Result<bool> Context::create_instance(bool validation) {
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "attitude";
    app.pEngineName = "attitude";
    app.apiVersion = VK_API_VERSION_1_1;
    VkInstanceCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    ci.pApplicationInfo = &app;
    const char* layer = kValidationLayer;
    std::vector<const char*> extensions;
    if (window) {
        // VK_KHR_surface and the platform's surface extension (xcb, xlib, wayland).
        std::uint32_t n = 0;
        const char** names = glfwGetRequiredInstanceExtensions(&n);
        if (!names || n == 0)
            return error(
                "Vulkan: GLFW cannot make Vulkan surfaces here (no surface extensions: install "
                "libvulkan1 and mesa-vulkan-drivers, or try --backend gl)");
        extensions.assign(names, names + n);
    }
    if (validation) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    ci.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    ci.ppEnabledExtensionNames = extensions.data();
    // Also catches what instance creation and destruction report (the
    // messenger, create_messenger, catches the rest).
    VkDebugUtilsMessengerCreateInfoEXT mi = messenger_info(log.sink());
    if (validation) {
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = &layer;
        ci.pNext = &mi;
    }
    VkInstance made_instance = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateInstance(&ci, nullptr, &made_instance); r != VK_SUCCESS) {
        if (r == VK_ERROR_INCOMPATIBLE_DRIVER) return no_device();
        if (r == VK_ERROR_EXTENSION_NOT_PRESENT) {
            std::string names;
            for (const char* e : extensions)
                names += std::string(names.empty() ? "" : ", ") + e;
            return error("Vulkan: the loader lacks an instance extension among " + names +
                         " (install libvulkan1 and mesa-vulkan-drivers, or try --backend gl)");
        }
        return vk_error("vkCreateInstance", r);
    }
    instance = OwnedInstance(vk, made_instance);
#define ATTITUDE_VK_LOAD_INSTANCE(name)                                                \
    vk.name = reinterpret_cast<PFN_##name>(vk.vkGetInstanceProcAddr(instance, #name)); \
    if (!vk.name) return error("Vulkan: the loader lacks " #name);
    ATTITUDE_VK_INSTANCE(ATTITUDE_VK_LOAD_INSTANCE)
#undef ATTITUDE_VK_LOAD_INSTANCE
    return true;
}

// Validating: the debug messenger, which puts what the layer reports in
// the log (vulkan_validation_messages reads it).
Result<bool> Context::create_messenger() {
    vk.vkCreateDebugUtilsMessengerEXT = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vk.vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    vk.vkDestroyDebugUtilsMessengerEXT = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vk.vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (!vk.vkCreateDebugUtilsMessengerEXT || !vk.vkDestroyDebugUtilsMessengerEXT)
        return error("Vulkan: VK_EXT_debug_utils is missing from the validation layer");
    const VkDebugUtilsMessengerCreateInfoEXT mi = messenger_info(log.sink());
    VkDebugUtilsMessengerEXT made = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateDebugUtilsMessengerEXT(instance, &mi, nullptr, &made);
        r != VK_SUCCESS)
        return vk_error("vkCreateDebugUtilsMessengerEXT", r);
    messenger = OwnedMessenger(vk, instance, made);
    return true;
}

// The window's surface, before the device is chosen: the choice asks which
// devices present to it.
Result<bool> Context::create_surface() {
#define ATTITUDE_VK_LOAD_SURFACE(name)                                                 \
    vk.name = reinterpret_cast<PFN_##name>(vk.vkGetInstanceProcAddr(instance, #name)); \
    if (!vk.name) return error("Vulkan: the loader lacks " #name);
    ATTITUDE_VK_SURFACE(ATTITUDE_VK_LOAD_SURFACE)
#undef ATTITUDE_VK_LOAD_SURFACE
    VkSurfaceKHR made = VK_NULL_HANDLE;
    if (VkResult r = glfwCreateWindowSurface(instance, window, nullptr, &made); r != VK_SUCCESS) {
        std::string m = "Vulkan: cannot make a surface for the window (" + result_name(r) + ")";
        if (r == VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
            m += ": it was opened for OpenGL; open it with Backend::Vulkan";
        return error(m);
    }
    surface = OwnedSurface(vk, instance, made);
    return true;
}

// The physical device (pick_physical_device), what it offers (its limits
// and memory types, read by every later part), and the DeviceInfo that
// names it (in shot's output, golden's driver records, the viewer).
Result<bool> Context::choose_physical_device(const VulkanOptions& options, bool validation) {
    auto picked = pick_physical_device(*this, options.device_name);
    if (!picked) return picked.error();
    physical = *picked;
    VkPhysicalDeviceProperties props{};
    vk.vkGetPhysicalDeviceProperties(physical, &props);
    limits = props.limits;
    cpu_device = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
    vk.vkGetPhysicalDeviceMemoryProperties(physical, &memory);
    if (props.apiVersion < VK_API_VERSION_1_1)
        return error(std::string("Vulkan 1.1 is needed; ") + props.deviceName + " offers " +
                     version_string(props.apiVersion));
    info.api = "Vulkan";
    info.renderer = props.deviceName;
    info.version =
        "Vulkan " + version_string(props.apiVersion) + ", " + driver_description(*this, props);
    // A window device says how its device was chosen (a GPU may win over lavapipe).
    const std::string how = options.device_name.empty()
                                ? "the first device that presents to it"
                                : "device '" + options.device_name + "' as asked";
    info.context = window       ? "GLFW window, " + how + (validation ? ", validation on" : "")
                   : validation ? "headless, validation on"
                                : "headless";
    return true;
}

// The queue family of the one queue, which draws, copies and (with a
// window) presents: the first graphics family that presents.
Result<std::uint32_t> Context::queue_family() const {
    std::uint32_t nq = 0;
    vk.vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> families(nq);
    vk.vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, families.data());
    const auto presents = [&](std::uint32_t i) {
        VkBool32 ok = VK_FALSE;
        return !window ||
               (vk.vkGetPhysicalDeviceSurfaceSupportKHR(physical, i, surface, &ok) == VK_SUCCESS &&
                ok);
    };
    std::uint32_t family = nq;
    bool draws = false;
    for (std::uint32_t i = 0; i < nq && family == nq; ++i)
        if (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
            draws = true;
            if (presents(i)) family = i;
        }
    if (!draws) return error("Vulkan: " + info.renderer + " has no graphics queue");
    if (family == nq)
        return error("Vulkan: " + info.renderer +
                     " cannot present to this window (no graphics queue family supports "
                     "the surface); devices: " +
                     device_names(*this) + " (choose one by name, or try --backend gl)");
    return family;
}

// The logical device, with its one queue, the swapchain extension for a
// window and the features attitude uses (refused here, with the devices
// to choose from, where one is missing); then every device-level entry point.
Result<bool> Context::create_device(std::uint32_t family) {
    const char* swapchain_ext = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    if (window) {
        std::uint32_t n = 0;
        vk.vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, nullptr);
        std::vector<VkExtensionProperties> exts(n);
        vk.vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, exts.data());
        if (std::none_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
                return std::strcmp(e.extensionName, swapchain_ext) == 0;
            }))
            return error("Vulkan: " + info.renderer +
                         " lacks VK_KHR_swapchain and cannot show a window; devices: " +
                         device_names(*this));
    }

    VkPhysicalDeviceFeatures available{};
    vk.vkGetPhysicalDeviceFeatures(physical, &available);
    // Overlay lines of a set width are made by a geometry shader
    // (shaders/wide_line.geom).
    if (!available.geometryShader)
        return error("Vulkan: " + info.renderer +
                     " has no geometry shaders, which attitude's lines need; devices: " +
                     device_names(*this));
    VkPhysicalDeviceFeatures enabled{};
    enabled.geometryShader = VK_TRUE;
    enabled.vertexPipelineStoresAndAtomics = available.vertexPipelineStoresAndAtomics;
    vertex_stores = enabled.vertexPipelineStoresAndAtomics != VK_FALSE;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{};
    qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    qi.queueFamilyIndex = family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkDeviceCreateInfo di{};
    di.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.pEnabledFeatures = &enabled;
    if (window) {
        di.enabledExtensionCount = 1;
        di.ppEnabledExtensionNames = &swapchain_ext;
    }
    VkDevice made_device = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateDevice(physical, &di, nullptr, &made_device); r != VK_SUCCESS)
        return vk_error("vkCreateDevice", r);
    // Destroyed, if vkDestroyDevice loads, when a later entry point is missing.
    device = OwnedDevice(vk, made_device);
#define ATTITUDE_VK_LOAD_DEVICE(name)                                              \
    vk.name = reinterpret_cast<PFN_##name>(vk.vkGetDeviceProcAddr(device, #name)); \
    if (!vk.name) return error("Vulkan: the driver lacks " #name);
    ATTITUDE_VK_DEVICE(ATTITUDE_VK_LOAD_DEVICE)
    if (window) {
        ATTITUDE_VK_SWAPCHAIN(ATTITUDE_VK_LOAD_DEVICE)
    }
#undef ATTITUDE_VK_LOAD_DEVICE
    device_loaded = true;
    vk.vkGetDeviceQueue(device, family, 0, &queue);
    return true;
}

// The formats every frame needs (refused without them), and what the
// colour format allows: mipmaps made by blits, and a window's blit.
Result<bool> Context::check_formats() {
    for (const auto& [format, features, what] :
         {std::tuple{kColorFormat,
                     VkFormatFeatureFlags{VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT |
                                          VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT |
                                          VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT},
                     "R8G8B8A8_SRGB as a blended colour target and a texture"},
          std::tuple{kDepthFormat,
                     VkFormatFeatureFlags{VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT},
                     "D32_SFLOAT depth"}}) {
        VkFormatProperties fp{};
        vk.vkGetPhysicalDeviceFormatProperties(physical, format, &fp);
        if ((fp.optimalTilingFeatures & features) != features)
            return error("Vulkan: " + info.renderer + " lacks " + what);
    }
    VkFormatProperties srgb{};
    vk.vkGetPhysicalDeviceFormatProperties(physical, kColorFormat, &srgb);
    const VkFormatFeatureFlags mip_features = VK_FORMAT_FEATURE_BLIT_SRC_BIT |
                                              VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                              VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    can_mipmap = (srgb.optimalTilingFeatures & mip_features) == mip_features;
    can_blit_linear =
        (srgb.optimalTilingFeatures &
         (VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT)) ==
        (VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
    if (window && !(srgb.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT))
        return error("Vulkan: " + info.renderer +
                     " cannot blit from R8G8B8A8_SRGB, so cannot show frames in a window");
    return true;
}

// The command pool on the queue's family, and two command buffers with a
// fence each: the frame's, recorded from begin_frame to end_frame, and the
// one-off commands' (once: uploads, read-backs), so that those can be
// submitted and waited for whatever state the frame's buffer is in.
Result<bool> Context::create_commands(std::uint32_t family) {
    VkCommandPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = family;
    VkCommandPool made_pool = VK_NULL_HANDLE;
    if (VkResult r = vk.vkCreateCommandPool(device, &pool, nullptr, &made_pool); r != VK_SUCCESS)
        return vk_error("vkCreateCommandPool", r);
    command_pool = OwnedCommandPool(vk, device, made_pool);
    VkCommandBufferAllocateInfo cba{};
    cba.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    cba.commandPool = command_pool;
    cba.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cba.commandBufferCount = 2;
    VkCommandBuffer cmds[2]{};
    if (VkResult r = vk.vkAllocateCommandBuffers(device, &cba, cmds); r != VK_SUCCESS)
        return vk_error("vkAllocateCommandBuffers", r);
    frame_cmd = cmds[0];
    once_cmd = cmds[1];
    VkFenceCreateInfo fi{};
    fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    for (OwnedFence* fence : {&frame_fence, &once_fence}) {
        VkFence made = VK_NULL_HANDLE;
        if (VkResult r = vk.vkCreateFence(device, &fi, nullptr, &made); r != VK_SUCCESS)
            return vk_error("vkCreateFence", r);
        *fence = OwnedFence(vk, device, made);
    }
    return true;
}

}  // namespace attitude::render::vk
