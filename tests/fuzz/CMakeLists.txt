# libFuzzer on the glTF loader (clang only; configure with -DATTITUDE_FUZZ=ON,
# in a build folder of its own: tools/check-sanitizers.sh uses build-fuzz).
# The top-level CMakeLists.txt compiles everything with
# -fsanitize=fuzzer-no-link,address,undefined in that build, so the loader,
# tinygltf and stb_image carry coverage instrumentation; this target links
# libFuzzer's main.
if(NOT ATTITUDE_FUZZ)
  return()
endif()

add_executable(fuzz_gltf_loader fuzz_gltf_loader.cpp)
target_link_libraries(fuzz_gltf_loader PRIVATE attitude_model attitude_warnings)
target_compile_options(fuzz_gltf_loader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_gltf_loader PRIVATE -fsanitize=fuzzer,address,undefined)
