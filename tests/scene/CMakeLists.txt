# The frame plan (src/scene) and render::Painter, on the CPU with the
# recording device: no driver, no GPU (label cpu).
add_executable(attitude_scene_tests
  test_frame_plan.cpp
  test_plan_marks.cpp
  test_sequence_plan.cpp
  test_roundoff_plan.cpp
  test_painter.cpp
  test_drawn_area.cpp
  test_frame_checks.cpp)
target_link_libraries(attitude_scene_tests PRIVATE attitude_device attitude_scene GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_scene_tests PRIVATE ATTITUDE_DATA_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(attitude_scene_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)
