# Headless rendering on both backends: one GoogleTest suite parameterised
# by the backend (test_render.cpp, backends.hpp), its tests named
# Backends/Render.<check>/gl and Backends/Render.<check>/vulkan. One
# executable, discovered twice: the /gl instances with label "gl", the
# /vulkan ones with label "vulkan" (each test a process of its own, so each
# opens only its own backend's device). NO_PRETTY_VALUES: the names end in
# the name generator's /gl or /vulkan, not in "# GetParam() = ...".
add_executable(attitude_render_tests test_render.cpp)
target_link_libraries(attitude_render_tests PRIVATE attitude_render attitude_core GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_render_tests PRIVATE ATTITUDE_AIRCRAFT="${PROJECT_SOURCE_DIR}/assets/aircraft.glb"
  ATTITUDE_DATA_DIR="${PROJECT_SOURCE_DIR}/assets"
  ATTITUDE_TEXTURED_MODEL="${PROJECT_SOURCE_DIR}/tests/model/fixtures/textured.gltf")
gtest_discover_tests(attitude_render_tests TEST_FILTER "Backends/*/gl" NO_PRETTY_VALUES
  PROPERTIES LABELS gl DISCOVERY_TIMEOUT 60)
gtest_discover_tests(attitude_render_tests TEST_FILTER "Backends/*/vulkan" NO_PRETTY_VALUES
  PROPERTIES LABELS vulkan DISCOVERY_TIMEOUT 60)
# Headless OpenGL tests on Mesa's llvmpipe that only OpenGL has (label "gl").
add_executable(attitude_gl_tests test_gl_render.cpp)
target_link_libraries(attitude_gl_tests PRIVATE attitude_render attitude_core GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_gl_tests PRIVATE ATTITUDE_AIRCRAFT="${PROJECT_SOURCE_DIR}/assets/aircraft.glb")
gtest_discover_tests(attitude_gl_tests PROPERTIES LABELS gl DISCOVERY_TIMEOUT 60)
# OpenGL: the viewer's panels (draw_ui, test_ui.cpp compiled for OpenGL) and
# the EGL device platform, headless (label "gl").
add_executable(attitude_gl_ui_tests test_ui.cpp test_gl_egl_device.cpp)
target_link_libraries(attitude_gl_ui_tests PRIVATE attitude_render attitude_core GTest::gtest_main attitude_warnings ${CMAKE_DL_LIBS})
target_compile_definitions(attitude_gl_ui_tests PRIVATE ATTITUDE_TEST_ON_VULKAN=0
  ATTITUDE_AIRCRAFT="${PROJECT_SOURCE_DIR}/assets/aircraft.glb")
gtest_discover_tests(attitude_gl_ui_tests PROPERTIES LABELS gl DISCOVERY_TIMEOUT 60)
# A device in a GLFW window under Xvfb: test_window.cpp compiled for one
# backend (gl: ATTITUDE_TEST_ON_VULKAN 0, vk: 1) into
# attitude_<backend>_window_tests, run as the ctest test <backend>_window with
# `labels`; further arguments are more test properties. The window shows what
# headless draws. The whole program runs inside one xvfb-run, so one ctest
# test; without xvfb-run (or ImageMagick's import, which grabs the X screen)
# the test fails and says why. -noreset: the test closes GLFW and opens it
# again, and Xvfb would reset when its last client leaves (the window opened
# after that fails at times).
find_package(glfw3 3.3 REQUIRED)
find_program(XVFB_RUN xvfb-run)
find_program(IMAGEMAGICK_IMPORT import)
function(attitude_add_window_test backend on_vulkan vk_shared_memory labels)
  set(target attitude_${backend}_window_tests)
  add_executable(${target} test_window.cpp)
  target_link_libraries(${target} PRIVATE attitude_render attitude_core glfw GTest::gtest_main attitude_warnings)
  target_compile_definitions(${target} PRIVATE ATTITUDE_TEST_ON_VULKAN=${on_vulkan}
    ATTITUDE_TEST_VK_SHARED_MEMORY=${vk_shared_memory} ATTITUDE_TEST_NAME="${backend}"
    ATTITUDE_AIRCRAFT="${PROJECT_SOURCE_DIR}/assets/aircraft.glb"
    ATTITUDE_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}" ATTITUDE_IMPORT="${IMAGEMAGICK_IMPORT}")
  set(test ${backend}_window)
  if(NOT IMAGEMAGICK_IMPORT)
    add_test(NAME ${test} COMMAND sh -c "echo '${test}: ImageMagick import not found (install imagemagick, tools/debian-packages.txt)' >&2; exit 1")
  elseif(XVFB_RUN)
    add_test(NAME ${test} COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24 -noreset" $<TARGET_FILE:${target}>)
  else()
    add_test(NAME ${test} COMMAND sh -c "echo '${test}: xvfb-run not found (install xvfb and xauth, tools/debian-packages.txt)' >&2; exit 1")
  endif()
  set_tests_properties(${test} PROPERTIES LABELS "${labels}" TIMEOUT 300 ${ARGN})
endfunction()
# OpenGL in a GLFW window (labels "gl;viewer").
attitude_add_window_test(gl 0 0 "gl;viewer")
# Headless Vulkan tests on Mesa's lavapipe that only Vulkan has (label
# "vulkan"): device selection, textures, the validation layer run and the
# agreement with the OpenGL backend.
add_executable(attitude_vk_tests test_vk_render.cpp)
target_link_libraries(attitude_vk_tests PRIVATE attitude_render attitude_core GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_vk_tests PRIVATE ATTITUDE_AIRCRAFT="${PROJECT_SOURCE_DIR}/assets/aircraft.glb")
gtest_discover_tests(attitude_vk_tests PROPERTIES LABELS vulkan DISCOVERY_TIMEOUT 60)
# Vulkan: the viewer's panels (draw_ui), headless under the validation layer
# (label "vulkan"): test_ui.cpp compiled for Vulkan, the same tests and
# expected pixels as on OpenGL, and the Vulkan-only ones.
add_executable(attitude_vk_ui_tests test_ui.cpp)
target_link_libraries(attitude_vk_ui_tests PRIVATE attitude_render attitude_core GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_vk_ui_tests PRIVATE ATTITUDE_TEST_ON_VULKAN=1)
gtest_discover_tests(attitude_vk_ui_tests PROPERTIES LABELS vulkan DISCOVERY_TIMEOUT 60)
# Vulkan in a GLFW window (labels "vulkan;viewer"): surface, swapchain,
# resize, the X screen grabbed (attitude_add_window_test above). A validation
# message printed while a device is destroyed fails it too.
attitude_add_window_test(vk 1 0 "vulkan;viewer"
  FAIL_REGULAR_EXPRESSION "Vulkan validation at shutdown")
# The same tests with the frames shown through X11 shared memory
# (render/x11_shm_present.hpp), as the viewer on lavapipe under Xvfb does by
# default; vk_window above keeps the swapchain (--vk-present swapchain).
attitude_add_window_test(vk_shm 1 1 "vulkan;viewer"
  FAIL_REGULAR_EXPRESSION "Vulkan validation at shutdown")
# The heap set up for software rendering (render/heap_tuning.hpp): CPU only,
# a process of its own so that nothing else has shaped the heap first.
add_executable(attitude_heap_tests test_heap_tuning.cpp)
target_link_libraries(attitude_heap_tests PRIVATE attitude_render GTest::gtest_main attitude_warnings)
gtest_discover_tests(attitude_heap_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)
# No shader branches on the Draw block's uniforms: lavapipe would compile the
# shader again for every draw (test_shader_sources.py says why).
add_test(NAME shader_sources_no_uniform_branches
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_shader_sources.py ${PROJECT_SOURCE_DIR}/shaders)
set_tests_properties(shader_sources_no_uniform_branches PROPERTIES LABELS cpu)
# The table of backends (render/backend.hpp) on the CPU (label cpu): a fake
# third backend registered at run time, recording devices for its devices,
# is offered by --backend, its help, its error and "all", by golden and by
# the viewer's ImGui start (test_backend_registry.cpp).
add_executable(attitude_backend_registry_tests test_backend_registry.cpp)
target_link_libraries(attitude_backend_registry_tests PRIVATE attitude_cli attitude_golden attitude_viewer
  attitude_imgui_glfw attitude_render GTest::gtest_main attitude_warnings)
gtest_discover_tests(attitude_backend_registry_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)
