# The teaching viewer's state and commands (src/viewer/viewer_state.hpp), with
# no window: keys, time, methods, readouts, observer, picking, presets,
# scenario import and export. test_plan_agreement.cpp checks that what the
# viewer picks and shows in its pipeline panel is the frame plan's own
# layout and stages.
add_executable(attitude_viewer_state_tests
  test_arcball.cpp
  test_key_editor.cpp
  test_number_fields.cpp
  test_playback.cpp
  test_readouts.cpp
  test_commands.cpp
  test_observer.cpp
  test_picking.cpp
  test_gimbal_rings.cpp
  test_presets.cpp
  test_scenario_io.cpp
  test_plan_agreement.cpp
  test_sequence_editing.cpp
  test_dock_layout.cpp
  test_input_queue.cpp)
target_link_libraries(attitude_viewer_state_tests PRIVATE
  attitude_viewer_state attitude_scene attitude_model GTest::gtest_main attitude_warnings)
target_include_directories(attitude_viewer_state_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(attitude_viewer_state_tests PRIVATE ATTITUDE_DATA_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(attitude_viewer_state_tests DISCOVERY_TIMEOUT 60)

# LABELS "cpu;viewer" on every discovered test (a second include file, as in
# tests/model/: gtest_discover_tests would split the list).
set(_viewer_labels_script ${CMAKE_CURRENT_BINARY_DIR}/viewer_state_test_labels.cmake)
file(WRITE ${_viewer_labels_script} [=[
if(DEFINED attitude_viewer_state_tests_TESTS AND NOT "${attitude_viewer_state_tests_TESTS}" STREQUAL "")
  set_tests_properties(${attitude_viewer_state_tests_TESTS} PROPERTIES LABELS "cpu;viewer")
endif()
]=])
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_viewer_labels_script})

# ---- the viewer's window: attitude view end to end under Xvfb ----
# One session per backend (start, five viewports, keys sent with xdotool, F12
# screenshots, export rendered by attitude shot, screen grab, Escape and
# window close), and the no-display behaviour (exit 1, --fallback). They need
# xvfb-run, xdotool and ImageMagick (tools/debian-packages.txt); software
# rendering at 1500x860 is slow, hence the long timeouts.
find_program(ATTITUDE_XVFB_RUN xvfb-run)
find_program(ATTITUDE_XDOTOOL xdotool)
# NAME_gl and NAME_vulkan: SCRIPT (in this folder) under its own X server of
# SCREEN (WxH), with the attitude binary, the backend and any further
# arguments; serial, each window test wants both cores.
function(attitude_xvfb_test_per_backend name script screen)
  foreach(backend gl vulkan)
    add_test(NAME ${name}_${backend}
      COMMAND ${ATTITUDE_XVFB_RUN} -a -s "-screen 0 ${screen}x24"
              ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
              --attitude $<TARGET_FILE:attitude> --backend ${backend} ${ARGN})
    set_tests_properties(${name}_${backend} PROPERTIES LABELS "viewer;${backend}" TIMEOUT 900 RUN_SERIAL TRUE)
  endforeach()
endfunction()
if(ATTITUDE_XVFB_RUN AND ATTITUDE_XDOTOOL)
  attitude_xvfb_test_per_backend(viewer_window xvfb_viewer.py 1600x1000 --case session)
  # A vertex picked and the gimbal rings shown: F12 is attitude shot of the
  # export, pixel for pixel (the cross and rings are the plan's).
  attitude_xvfb_test_per_backend(viewer_marks xvfb_viewer.py 1600x1000 --case marks)
  # Mouse (orbit, zoom, Ctrl+click pick), --drop of a good and a bad model,
  # and the round-off preset against attitude shot of its export: OpenGL
  # only, the input paths are the same code on both backends.
  add_test(NAME viewer_interaction_gl
    COMMAND ${ATTITUDE_XVFB_RUN} -a -s "-screen 0 1600x1000x24"
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/xvfb_viewer.py
            --attitude $<TARGET_FILE:attitude> --backend gl --case interaction)
  set_tests_properties(viewer_interaction_gl PROPERTIES LABELS "viewer;gl" TIMEOUT 900 RUN_SERIAL TRUE)
  # Input at five frames a second (--slow-frames 200): quick keys, Tab in
  # multi-field forms, double clicks, digits typed into fields, the start
  # card and the pick cross. Both backends: the queue is shared, but each
  # device's frame pacing decides how events fall into frames.
  attitude_xvfb_test_per_backend(viewer_input xvfb_input.py 1400x1200)
  # The words and places a class reads (xvfb_words.py): labels, notes, ring
  # names, plot titles and ranges, numbers, glyphs, panels beside the frame
  # at several sizes and after a resize. Both backends: the rings' clipping
  # is each device's scissor.
  attitude_xvfb_test_per_backend(viewer_words xvfb_words.py 1700x1000)
else()
  message(STATUS "xvfb-run or xdotool not found: the viewer's window tests are left out")
endif()
add_test(NAME viewer_no_display
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/xvfb_viewer.py --attitude $<TARGET_FILE:attitude> --case fallback)
set_tests_properties(viewer_no_display PROPERTIES LABELS "viewer;gl" TIMEOUT 300)
