# The math library is a leaf: the standard library only, no GPU header, no
# third-party include path. Everything it does is testable on the CPU.
add_library(attitude_math STATIC
  math/rotation.cpp
  math/orientation.cpp
  math/interpolate.cpp
  math/pipeline.cpp
  math/decompose.cpp)
target_include_directories(attitude_math PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(attitude_math PRIVATE attitude_warnings)

# Application logic that needs no GPU: the orientation spec language, number
# parsing, and (later) scenario files.
add_library(attitude_core STATIC
  core/numbers.cpp
  core/orientation_spec.cpp
  core/scenario.cpp)
target_link_libraries(attitude_core PUBLIC attitude_math PRIVATE nlohmann_json::nlohmann_json attitude_warnings)

# Rendering: one small device interface (render/device.hpp), the OpenGL
# backend, and the backend-free frame code. No GL library is linked: contexts
# come from libEGL or libOSMesa opened at run time.
# The viewer's windows come from GLFW (linked: Debian's libglfw3), which opens
# its own GL and Vulkan libraries at run time as well.
include(${PROJECT_SOURCE_DIR}/cmake/shaders.cmake)
find_package(glfw3 3.3 REQUIRED)
add_library(attitude_render STATIC
  render/gl_api.cpp
  render/gl_device.cpp
  render/vk_device.cpp
  render/image.cpp
  render/frame.cpp
  render/window.cpp
  render/scenario_frame.cpp)
target_link_libraries(attitude_render PUBLIC attitude_model PRIVATE glfw attitude_tinygltf attitude_warnings ${CMAKE_DL_LIBS})
attitude_embed_shaders(attitude_render aircraft.vert aircraft.frag overlay.vert overlay.frag capture.vert ui.vert ui.frag)

find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# glTF loading into the project's own mesh data. tinygltf and stb_image are
# Debian's headers, compiled here once (tinygltf_impl.cpp, without our warning
# set: it is their code) so that the sanitizer and fuzzer builds instrument
# them too.
add_library(attitude_tinygltf STATIC model/tinygltf_impl.cpp)
target_link_libraries(attitude_tinygltf PUBLIC nlohmann_json::nlohmann_json)
target_include_directories(attitude_tinygltf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_library(attitude_model STATIC model/gltf_loader.cpp)
target_link_libraries(attitude_model PUBLIC attitude_core PRIVATE attitude_tinygltf attitude_warnings)

add_library(attitude_cli STATIC
  cli/interp_command.cpp
  cli/pipeline_command.cpp
  cli/info_command.cpp
  cli/shot_command.cpp
  cli/format.cpp)
target_link_libraries(attitude_cli
  PUBLIC attitude_core attitude_model attitude_render CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE attitude_warnings)
target_compile_definitions(attitude_cli PUBLIC ATTITUDE_VERSION="${PROJECT_VERSION}"
  ATTITUDE_DATA_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(attitude cli/main.cpp)
target_link_libraries(attitude PRIVATE attitude_cli attitude_warnings)
# build/attitude, where the README says it is.
set_target_properties(attitude PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
