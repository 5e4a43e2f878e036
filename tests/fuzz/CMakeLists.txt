# libFuzzer targets (clang only; configure with -DATTITUDE_FUZZ=ON, in a build
# folder of its own: tools/fuzz.sh and tools/check-sanitizers.sh use
# build-fuzz). The top-level CMakeLists.txt compiles everything with
# -fsanitize=fuzzer-no-link,address,undefined in that build, so our code,
# tinygltf, nlohmann_json and stb_image carry coverage instrumentation; each
# target links libFuzzer's main. One per parser of what a user or a file
# supplies (tests/fuzz/README.md): TARGET.cpp here, its dictionary
# TARGET.dict, its seeds corpus/TARGET/, what earlier runs found found/TARGET/.
if(NOT ATTITUDE_FUZZ)
  return()
endif()

function(attitude_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} attitude_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

attitude_fuzz_target(gltf_loader attitude_model)
attitude_fuzz_target(orientation_spec attitude_core)
attitude_fuzz_target(scenario attitude_core)
attitude_fuzz_target(png attitude_device attitude_golden)
add_custom_target(fuzz_targets DEPENDS fuzz_gltf_loader fuzz_orientation_spec fuzz_scenario fuzz_png)
