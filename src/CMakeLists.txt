# The math library is a leaf: the standard library only, no GPU header, no
# third-party include path. Everything it does is testable on the CPU.
add_library(attitude_math STATIC
  math/rotation.cpp
  math/orientation.cpp
  math/interpolate.cpp
  math/sequence.cpp
  math/pipeline.cpp
  math/decompose.cpp
  math/arcball.cpp)
# Its own sources see an include root that holds math/ alone (a link to
# src/math in the build tree), so that an #include of any other module of
# ours fails to compile; what links it sees all of src/.
# tools/check-module-deps.py (ctest module_boundaries) checks every module.
set(ATTITUDE_MATH_ROOT ${CMAKE_CURRENT_BINARY_DIR}/include-roots/math)
file(MAKE_DIRECTORY ${ATTITUDE_MATH_ROOT})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/math ${ATTITUDE_MATH_ROOT}/math SYMBOLIC)
target_include_directories(attitude_math PRIVATE ${ATTITUDE_MATH_ROOT} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(attitude_math PRIVATE attitude_warnings)

# Application logic that needs no GPU: the orientation spec language, number
# parsing, and (later) scenario files.
add_library(attitude_core STATIC
  core/atomic_file.cpp
  core/numbers.cpp
  core/orientation_spec.cpp
  core/scenario.cpp)
# fast_float parses numbers (core/numbers.cpp): the browser build's libc++ has
# no floating-point std::from_chars.
find_package(FastFloat CONFIG REQUIRED)
target_link_libraries(attitude_core PUBLIC attitude_math PRIVATE nlohmann_json::nlohmann_json FastFloat::fast_float
  attitude_warnings)

# The frame plan (issue 11): what each image of a scenario shows, decided on
# the CPU once for shot, golden and the viewer: layouts, stage matrices,
# uniforms, overlays, labels as text runs, the round-off experiment. No GPU,
# no graphics API: scene/plan.hpp is plain data.
add_library(attitude_scene STATIC
  scene/frame.cpp
  scene/gimbal_rings.cpp
  scene/roundoff.cpp
  scene/shot.cpp)
target_link_libraries(attitude_scene PUBLIC attitude_core attitude_model attitude_math PRIVATE attitude_warnings)

# The teaching viewer's state and commands (issue 6): keys, time, methods,
# readouts, observer, picking, presets, scenario import and export. No GPU, no
# window, no UI library: the viewer's window code drives it, and
# tests/viewer/ tests it on the CPU. Its viewports and stages are the plan's.
add_library(attitude_viewer_state STATIC
  viewer/viewer_state.cpp
  viewer/input_queue.cpp
  viewer/presets.cpp)
target_link_libraries(attitude_viewer_state PUBLIC attitude_scene attitude_core attitude_math PRIVATE attitude_warnings)

# The device interface and what draws through it without a GPU: the painter
# (a plan onto any device, its labels set in FreeType's rendering of the
# embedded face), the recording device of the CPU tests, and the
# images devices return (PNG with zlib's deflate, render/image.cpp).
# attitude's TrueType face, embedded (render/font_face.hpp): the figures'
# labels (render/label_font.cpp, FreeType) and the viewer's panels (ImGui).
set(ATTITUDE_UI_FONT /usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf CACHE FILEPATH
    "attitude's face, embedded at build time (Debian: fonts-dejavu-core)")
if(NOT EXISTS ${ATTITUDE_UI_FONT})
  message(FATAL_ERROR "The font ${ATTITUDE_UI_FONT} is missing: install fonts-dejavu-core "
                      "(tools/setup.sh does), or point -DATTITUDE_UI_FONT at DejaVuSansMono.ttf")
endif()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/font_face.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${ATTITUDE_UI_FONT} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/font_face.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_font.cmake
  DEPENDS ${ATTITUDE_UI_FONT} ${PROJECT_SOURCE_DIR}/cmake/embed_font.cmake
  COMMENT "Embedding the font")
find_package(ZLIB REQUIRED)
find_package(Freetype REQUIRED)
add_library(attitude_device STATIC
  render/painter.cpp
  render/drawn_area.cpp
  render/label_font.cpp
  render/recording_device.cpp
  render/image.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/font_face.cpp)
target_link_libraries(attitude_device PUBLIC attitude_scene PRIVATE attitude_tinygltf attitude_warnings ZLIB::ZLIB
  Freetype::Freetype)

# The backends: OpenGL and Vulkan, headless and in windows. No GL library is
# linked: contexts come from libEGL or libOSMesa opened at run time, and the
# Vulkan loader too. The viewer's windows come from GLFW (linked: Debian's
# libglfw3), which opens its own GL and Vulkan libraries at run time as well.
include(${PROJECT_SOURCE_DIR}/cmake/shaders.cmake)
find_package(glfw3 3.3 REQUIRED)
add_library(attitude_render STATIC
  render/backend.cpp
  render/gl_api.cpp
  render/gl_context_egl.cpp
  render/gl_context_glfw.cpp
  render/gl_context_osmesa.cpp
  render/gl_device.cpp
  render/vk_context.cpp
  render/vk_device.cpp
  render/vk_loader.cpp
  render/vk_passes.cpp
  render/vk_pipeline_builder.cpp
  render/vk_pipelines.cpp
  render/vk_resources.cpp
  render/vk_swapchain.cpp
  render/x11_shm_present.cpp
  render/window.cpp
  render/heap_tuning.cpp)
# Xlib and its MIT-SHM extension (libXext): the Vulkan window device's
# shared-memory presentation (render/x11_shm_present.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(X11_SHM REQUIRED IMPORTED_TARGET x11 xext)
target_link_libraries(attitude_render PUBLIC attitude_device PRIVATE glfw PkgConfig::X11_SHM attitude_warnings ${CMAKE_DL_LIBS})
attitude_embed_shaders(attitude_render aircraft.vert aircraft.frag overlay.vert overlay.frag wide_line.geom wide_line.frag capture.vert ui.vert ui.frag resolve.vert resolve.frag)

# Animated output (.mp4 .webm .gif .apng) through Debian's FFmpeg libraries,
# in process (media/animation.hpp). The encoders are a module of their own,
# attitude-media.so, which the program opens with dlopen only when a shot
# writes a clip: linked into the program, FFmpeg's libraries would load over
# a hundred shared objects (the Vulkan loader among them, through
# libavfilter's libplacebo) into every command. The module compiles
# core/atomic_file.cpp again: the static libraries are not built
# position-independent.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavfilter libswscale libavutil)
add_library(attitude_media_module MODULE media/ffmpeg_writer.cpp core/atomic_file.cpp)
target_include_directories(attitude_media_module PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(attitude_media_module PRIVATE PkgConfig::FFMPEG attitude_warnings)
set_target_properties(attitude_media_module PROPERTIES OUTPUT_NAME attitude-media PREFIX ""
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/attitude)
add_library(attitude_media STATIC media/animation.cpp)
target_link_libraries(attitude_media PUBLIC attitude_device attitude_core PRIVATE attitude_warnings ${CMAKE_DL_LIBS})
target_compile_definitions(attitude_media PRIVATE
  ATTITUDE_MEDIA_MODULE_FROM_BIN="${ATTITUDE_MEDIA_MODULE_FROM_BIN}/attitude-media.so"
  ATTITUDE_BUILD_MEDIA_MODULE="$<TARGET_FILE:attitude_media_module>")
add_dependencies(attitude_media attitude_media_module)

find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# glTF loading into the project's own mesh data. tinygltf and stb_image are
# Debian's headers, compiled here once (tinygltf_impl.cpp, without our warning
# set: it is their code) so that the sanitizer and fuzzer builds instrument
# them too.
add_library(attitude_tinygltf STATIC model/tinygltf_impl.cpp)
target_link_libraries(attitude_tinygltf PUBLIC nlohmann_json::nlohmann_json)
target_include_directories(attitude_tinygltf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_library(attitude_model STATIC model/gltf_loader.cpp model/gltf_loader_extract.cpp model/gltf_animations.cpp
  model/png_guard.cpp model/rotation_channel.cpp)
target_link_libraries(attitude_model PUBLIC attitude_core PRIVATE attitude_tinygltf attitude_warnings)

add_library(attitude_cli STATIC
  cli/interp_command.cpp
  cli/interp_sequence.cpp
  cli/export_command.cpp
  cli/pipeline_command.cpp
  cli/info_command.cpp
  cli/shot_command.cpp
  cli/format.cpp
  cli/device_options.cpp
  cli/data_folder.cpp
  cli/output_path.cpp)
target_link_libraries(attitude_cli
  PUBLIC attitude_core attitude_model attitude_scene attitude_render attitude_media CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE attitude_warnings)
target_compile_definitions(attitude_cli PUBLIC ATTITUDE_VERSION="${PROJECT_VERSION}"
  ATTITUDE_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/assets" ATTITUDE_DATA_FROM_BIN="${ATTITUDE_DATA_FROM_BIN}")

add_executable(attitude cli/main.cpp)
target_link_libraries(attitude PRIVATE attitude_cli attitude_warnings)
# build/attitude, where the README says it is.
set_target_properties(attitude PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# ---- the viewer's window and panels (attitude view) ----
# Dear ImGui is Debian's libimgui (static, pkg-config imgui); its GLFW platform
# backend ships only as source under /usr/share/doc, so it is compiled here
# from there, without our warning set (it is their code). No ImGui renderer
# backend: viewer/imgui_draw.cpp turns ImDrawData into render::UiDrawList, which
# either device draws.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(ATTITUDE_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Where Debian's libimgui-dev ships imgui_impl_glfw.cpp")
find_path(ATTITUDE_IMGUI_BACKEND_HEADERS imgui_impl_glfw.h PATH_SUFFIXES imgui/backends REQUIRED)
add_library(attitude_imgui_glfw STATIC ${ATTITUDE_IMGUI_BACKENDS}/imgui_impl_glfw.cpp)
target_include_directories(attitude_imgui_glfw SYSTEM PUBLIC ${IMGUI_INCLUDE_DIRS} ${ATTITUDE_IMGUI_BACKEND_HEADERS})
target_link_libraries(attitude_imgui_glfw PUBLIC PkgConfig::IMGUI glfw)

add_library(attitude_viewer STATIC
  viewer/imgui_draw.cpp
  viewer/screen_text.cpp
  viewer/ui_platform.cpp
  viewer/viewer_app.cpp
)
target_link_libraries(attitude_viewer
  PUBLIC attitude_viewer_state attitude_core attitude_model attitude_scene attitude_render
  PRIVATE attitude_imgui_glfw glfw attitude_warnings)
target_compile_definitions(attitude_viewer PRIVATE ATTITUDE_VERSION_TEXT="${PROJECT_VERSION}")
target_sources(attitude_cli PRIVATE cli/view_command.cpp)
target_link_libraries(attitude_cli PRIVATE attitude_viewer)

# ---- golden-image tests (attitude golden, issue 5) ----
# The comparison (golden/compare.cpp) is CPU only; the harness renders through
# attitude_render and writes the report.
add_library(attitude_golden STATIC
  golden/compare.cpp
  golden/golden.cpp
  golden/bless_from.cpp
  golden/shards.cpp
  golden/report.cpp)
target_link_libraries(attitude_golden
  PUBLIC attitude_core attitude_model attitude_scene attitude_render
  PRIVATE nlohmann_json::nlohmann_json attitude_warnings)
target_compile_definitions(attitude_golden PRIVATE ATTITUDE_GOLDEN_VERSION="${PROJECT_VERSION}")
target_sources(attitude_cli PRIVATE cli/golden_command.cpp cli/golden_merge_command.cpp)
target_link_libraries(attitude_cli PRIVATE attitude_golden)
