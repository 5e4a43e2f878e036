find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# CPU-only unit tests of the math library and the spec language. GLM is here
# only as an independent second opinion (test_glm_agreement.cpp); the library
# itself never sees it.
add_executable(attitude_unit_tests
  unit/test_helpers.hpp
  unit/test_chapter_examples.cpp
  unit/test_quaternion.cpp
  unit/test_conversions.cpp
  unit/test_interpolation.cpp
  unit/test_sequences.cpp
  unit/test_properties.cpp
  unit/test_glm_agreement.cpp
  unit/test_pipeline.cpp
  unit/test_error_considerations.cpp
  unit/test_numbers.cpp
  unit/test_orientation_spec.cpp
  unit/test_scenario.cpp
  unit/test_scenario_schema.cpp
  unit/test_scenario_sequences.cpp
  unit/test_atomic_file.cpp)
target_link_libraries(attitude_unit_tests PRIVATE attitude_core GTest::gtest_main attitude_warnings)
# The scenario fields' other spellings (the fuzz dictionary, docs/scenarios.md)
# are checked against the field table (test_scenario_schema.cpp).
target_compile_definitions(attitude_unit_tests PRIVATE ATTITUDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(attitude_unit_tests SYSTEM PRIVATE /usr/include/glm)
gtest_discover_tests(attitude_unit_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)

# Black-box tests of the command line: the contract of SPEC section 6.
add_test(NAME cli_contract
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py --attitude $<TARGET_FILE:attitude>)
# The independent Python implementation of SPEC agrees with the binary to 1e-9
# on random inputs.
add_test(NAME cli_agrees_with_reference
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/reference/compare_cli.py
          --attitude $<TARGET_FILE:attitude> --cases 400 --seed 20261213)
# attitude export: every file passes the Khronos glTF-Validator and reads back
# through attitude's loader to within the printed bound of the method.
find_program(ATTITUDE_NODE NAMES node nodejs DOC "Node.js, for the Khronos glTF-Validator")
add_test(NAME export_glb
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_export.py
          --attitude $<TARGET_FILE:attitude> --node ${ATTITUDE_NODE}
          --validator ${PROJECT_SOURCE_DIR}/tools/gltf-validator/validate.mjs)
set_tests_properties(export_glb PROPERTIES LABELS cpu)
add_test(NAME reference_self_test
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/reference/test_spec_reference.py)
# Each module includes only what it may (tools/check-module-deps.py), and the
# check reports a forbidden include it is shown.
add_test(NAME module_boundaries
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/modules/test_module_boundaries.py)
# Every C++ source is laid out by .clang-format (tools/check-format.py, which
# first shows it reports a file it spoiled).
add_test(NAME source_format COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check-format.py)
set_tests_properties(cli_contract cli_agrees_with_reference reference_self_test module_boundaries source_format
                     PROPERTIES LABELS cpu)

# The frame plan and the painter, on the CPU (label cpu).
add_subdirectory(scene)
# Headless rendering on Mesa (label gl).
add_subdirectory(render)
add_subdirectory(shot)
add_subdirectory(model)
add_subdirectory(fuzz)
add_subdirectory(golden)
# The viewer's state and commands, without a window (label viewer).
add_subdirectory(viewer)

# The .deb (cpack) and cmake --install, each installed into a scratch folder
# and used from outside the checkout (label package).
add_test(NAME package_installs_and_runs
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.py
          --build ${CMAKE_BINARY_DIR} --source ${PROJECT_SOURCE_DIR})
set_tests_properties(package_installs_and_runs PROPERTIES LABELS package TIMEOUT 600)
