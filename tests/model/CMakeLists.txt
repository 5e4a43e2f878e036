# The glTF loader: unit tests on hand-made fixtures (fixtures/, written by
# make_fixtures.py), the same refusals through `attitude info`, and a round
# trip through another producer (assimp).
set(ATTITUDE_MODEL_FIXTURES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)

add_executable(attitude_model_tests test_gltf_loader.cpp)
target_link_libraries(attitude_model_tests PRIVATE attitude_model GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_model_tests PRIVATE ATTITUDE_MODEL_FIXTURES="${ATTITUDE_MODEL_FIXTURES}")
gtest_discover_tests(attitude_model_tests DISCOVERY_TIMEOUT 60)

# Counts heap bytes through a replaced operator new, so it is its own binary.
add_executable(attitude_model_memory_tests test_loader_memory.cpp)
target_link_libraries(attitude_model_memory_tests PRIVATE attitude_model GTest::gtest_main attitude_warnings)
target_compile_definitions(attitude_model_memory_tests PRIVATE ATTITUDE_MODEL_FIXTURES="${ATTITUDE_MODEL_FIXTURES}")
gtest_discover_tests(attitude_model_memory_tests DISCOVERY_TIMEOUT 60)

# LABELS "cpu;model" on every discovered test. gtest_discover_tests(PROPERTIES
# LABELS "cpu;model") splits the list (its script writes "LABELS cpu model"),
# so a second ctest include file, read after the discovery's own, sets them on
# the list the discovery leaves in <target>_TESTS.
set(_labels_script ${CMAKE_CURRENT_BINARY_DIR}/model_test_labels.cmake)
file(WRITE ${_labels_script} [=[
foreach(_target attitude_model_tests attitude_model_memory_tests)
  if(DEFINED ${_target}_TESTS AND NOT "${${_target}_TESTS}" STREQUAL "")
    set_tests_properties(${${_target}_TESTS} PROPERTIES LABELS "cpu;model")
  endif()
endforeach()
]=])
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_script})

# The committed fixtures are what the script writes.
add_test(NAME model_fixtures_up_to_date
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/make_fixtures.py --check)

# Every refusal once through the command line: exit 2, one message, no stdout.
add_test(NAME model_info_cli
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_info_cli.py
          --attitude $<TARGET_FILE:attitude> --fixtures ${ATTITUDE_MODEL_FIXTURES})

# Files written by another producer: Debian's assimp (assimp-utils).
find_program(ATTITUDE_ASSIMP assimp)
add_test(NAME model_assimp_interop
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_assimp_interop.py
          --attitude $<TARGET_FILE:attitude> --assimp "${ATTITUDE_ASSIMP}" --fixtures ${ATTITUDE_MODEL_FIXTURES})
set_tests_properties(model_assimp_interop PROPERTIES SKIP_RETURN_CODE 77)

set_tests_properties(model_fixtures_up_to_date model_info_cli model_assimp_interop PROPERTIES LABELS "cpu;model")
