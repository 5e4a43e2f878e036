# The program that writes assets/aircraft.glb (SPEC section 8), and the checks
# on what it writes: the committed model is reproducible byte for byte, its
# geometry passes the program's own checks, and it validates with the Khronos
# glTF-Validator (tools/gltf-validator/) with no errors and no warnings.
find_package(nlohmann_json 3.10 REQUIRED)

add_executable(attitude_make_aircraft make_aircraft.cpp)
target_link_libraries(attitude_make_aircraft PRIVATE nlohmann_json::nlohmann_json attitude_warnings)
# Same bytes on every machine: never fuse a*b+c into an FMA, which rounds once
# instead of twice and so changes the last bit of some coordinates on CPUs that
# have one.
target_compile_options(attitude_make_aircraft PRIVATE -ffp-contract=off)
# build/attitude_make_aircraft, next to build/attitude.
set_target_properties(attitude_make_aircraft PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Rewrites the committed model after an intended change to the generator.
add_custom_target(regenerate_aircraft
  COMMAND attitude_make_aircraft ${PROJECT_SOURCE_DIR}/assets/aircraft.glb
  COMMENT "Regenerating assets/aircraft.glb"
  VERBATIM)

if(ATTITUDE_BUILD_TESTS)
  find_program(ATTITUDE_NODE NAMES node nodejs DOC "Node.js, for the Khronos glTF-Validator")
  set(validator ${PROJECT_SOURCE_DIR}/tools/gltf-validator/validate.mjs)

  add_test(NAME aircraft_geometry_self_check
    COMMAND attitude_make_aircraft --check)

  add_test(NAME aircraft_is_reproducible
    COMMAND ${CMAKE_COMMAND}
      -DGENERATOR=$<TARGET_FILE:attitude_make_aircraft>
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/aircraft.glb
      -DEXPECTED=${PROJECT_SOURCE_DIR}/assets/aircraft.glb
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reproducible.cmake)

  # validate.mjs exits 0 only with no errors and no warnings; infos and hints
  # are printed (ctest -V or --output-on-failure shows them).
  add_test(NAME aircraft_validates
    COMMAND ${CMAKE_COMMAND} -DEXPECT=0 "-DWHAT=glTF-Validator on assets/aircraft.glb"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake
      -- ${ATTITUDE_NODE} ${validator} ${PROJECT_SOURCE_DIR}/assets/aircraft.glb)

  # The validator step must be able to fail: a file with an accessor that names
  # a missing bufferView has to come back as exit status 1, invalid (not 2,
  # which would mean the validator never ran).
  add_test(NAME gltf_validator_rejects_a_broken_file
    COMMAND ${CMAKE_COMMAND} -DEXPECT=1 "-DWHAT=glTF-Validator on testdata/broken.gltf"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake
      -- ${ATTITUDE_NODE} ${validator} ${PROJECT_SOURCE_DIR}/tools/gltf-validator/testdata/broken.gltf)

  set_tests_properties(aircraft_geometry_self_check aircraft_is_reproducible aircraft_validates
                       gltf_validator_rejects_a_broken_file PROPERTIES LABELS cpu TIMEOUT 120)
endif()
