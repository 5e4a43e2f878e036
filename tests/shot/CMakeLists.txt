# attitude shot end to end (label gl). Empty stand-ins for libEGL.so.1,
# libOSMesa.so.8 and libvulkan.so.1 let a test see what a machine without a GL
# driver or a Vulkan loader gets.
enable_language(C)
foreach(lib EGL OSMesa vulkan)
  add_library(fake_${lib} SHARED empty.c)
  set_target_properties(fake_${lib} PROPERTIES OUTPUT_NAME ${lib}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake-gl)
endforeach()
set_target_properties(fake_EGL PROPERTIES SOVERSION 1)
set_target_properties(fake_OSMesa PROPERTIES SOVERSION 8)
set_target_properties(fake_vulkan PROPERTIES SOVERSION 1)
add_test(NAME shot_command
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_shot.py
          --attitude $<TARGET_FILE:attitude> --fake-gl-dir ${CMAKE_CURRENT_BINARY_DIR}/fake-gl)
set_tests_properties(shot_command PROPERTIES LABELS "gl;vulkan")
# The fakes must exist before the test runs.
add_custom_target(fake_gl_libraries ALL DEPENDS fake_EGL fake_OSMesa fake_vulkan)

# The PNG writer and reader on synthetic images with every byte value (no GPU).
# zlib: the test inflates the IDAT stream itself (zlib checks its Adler-32).
find_package(ZLIB REQUIRED)
add_executable(attitude_png_tests test_png_writer.cpp test_png_reader.cpp)
target_link_libraries(attitude_png_tests PRIVATE attitude_render GTest::gtest_main attitude_warnings ZLIB::ZLIB)
target_compile_definitions(attitude_png_tests PRIVATE ATTITUDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(attitude_png_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)

# Animated output (.mp4 .webm .gif .apng) decoded by FFmpeg's own programs.
add_test(NAME shot_animation
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_animation.py --attitude $<TARGET_FILE:attitude>)
set_tests_properties(shot_animation PROPERTIES LABELS "gl")

# The figures' labels measured per size and background (contrast, anti-aliasing, size).
add_test(NAME shot_labels
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_labels.py --attitude $<TARGET_FILE:attitude>)
set_tests_properties(shot_labels PROPERTIES LABELS "gl")
