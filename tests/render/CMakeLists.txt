# Headless OpenGL tests on Mesa's llvmpipe (label "gl").
add_executable(attitude_gl_tests test_gl_render.cpp)
target_link_libraries(attitude_gl_tests PRIVATE attitude_render attitude_core GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_gl_tests PRIVATE ATTITUDE_AIRCRAFT="${PROJECT_SOURCE_DIR}/assets/aircraft.glb")
gtest_discover_tests(attitude_gl_tests PROPERTIES LABELS gl DISCOVERY_TIMEOUT 60)
# Headless Vulkan tests on Mesa's lavapipe (label "vulkan"), including the
# validation layer run and the agreement with the OpenGL backend.
add_executable(attitude_vk_tests test_vk_render.cpp)
target_link_libraries(attitude_vk_tests PRIVATE attitude_render attitude_core GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_vk_tests PRIVATE ATTITUDE_AIRCRAFT="${PROJECT_SOURCE_DIR}/assets/aircraft.glb")
gtest_discover_tests(attitude_vk_tests PROPERTIES LABELS vulkan DISCOVERY_TIMEOUT 60)
