# Golden-image tests (label golden, docs/golden.md). The comparison's unit
# tests need no GPU; the rest run attitude golden on Mesa's llvmpipe and
# lavapipe against the goldens in this folder.
add_executable(attitude_golden_unit_tests test_compare.cpp test_shards.cpp)
target_link_libraries(attitude_golden_unit_tests PRIVATE attitude_golden GTest::gtest_main attitude_warnings)
gtest_discover_tests(attitude_golden_unit_tests PROPERTIES LABELS "golden;cpu" DISCOVERY_TIMEOUT 60)

set(golden_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(golden_results ${CMAKE_CURRENT_BINARY_DIR}/results)
foreach(backend gl vulkan)
  add_test(NAME golden_run_${backend}
    COMMAND $<TARGET_FILE:attitude> golden run ${golden_dir} --backend ${backend} --quiet --strict
            --results ${golden_results}-${backend})
  add_test(NAME golden_must_fail_${backend}
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.py must-fail-${backend}
            --attitude $<TARGET_FILE:attitude>)
endforeach()
# The GL goldens through EGL surfaceless as well: OSMesa is the default
# context where Mesa ships it, EGL the one that lasts (Mesa 25.1 removed
# OSMesa); on llvmpipe both must pass against the same goldens (here they
# draw the same bytes).
add_test(NAME golden_run_gl_egl
  COMMAND $<TARGET_FILE:attitude> golden run ${golden_dir} --backend gl --gl-context egl --quiet
          --results ${golden_results}-gl-egl)
add_test(NAME golden_deterministic
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.py deterministic --attitude $<TARGET_FILE:attitude>)
add_test(NAME golden_report_in_chromium
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.py report --attitude $<TARGET_FILE:attitude>
          --screenshot ${CMAKE_CURRENT_BINARY_DIR}/report-screenshot.png)
add_test(NAME golden_cli
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.py cli --attitude $<TARGET_FILE:attitude>
          --fake-gl-dir ${CMAKE_BINARY_DIR}/tests/shot/fake-gl)
add_test(NAME golden_interrupted
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.py interrupt --attitude $<TARGET_FILE:attitude>)
add_test(NAME golden_shards
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.py shards --attitude $<TARGET_FILE:attitude>)
add_test(NAME golden_folders
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.py folders --attitude $<TARGET_FILE:attitude>)
set_tests_properties(golden_run_gl golden_run_vulkan golden_must_fail_gl golden_must_fail_vulkan golden_deterministic
  golden_report_in_chromium golden_cli golden_interrupted golden_shards golden_folders PROPERTIES LABELS golden)
set_tests_properties(golden_run_gl golden_run_gl_egl PROPERTIES LABELS "golden;gl")
set_tests_properties(golden_run_vulkan PROPERTIES LABELS "golden;vulkan")
