# Micro-benchmarks of the math library, with GLM's equivalents beside ours on
# the same inputs (README.md in this folder). GLM is used here only as the
# yardstick; the library itself never sees it.
find_package(benchmark REQUIRED)
find_package(glm CONFIG REQUIRED)

add_executable(attitude_bench_math bench_math.cpp)
target_link_libraries(attitude_bench_math PRIVATE attitude_math benchmark::benchmark attitude_warnings)
# GLM's headers are not ours to keep free of our warnings: take its include
# directory as a system one.
get_target_property(ATTITUDE_GLM_INCLUDE_DIRS glm::glm INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(attitude_bench_math SYSTEM PRIVATE ${ATTITUDE_GLM_INCLUDE_DIRS})
# build/attitude_bench_math, next to build/attitude.
set_target_properties(attitude_bench_math PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Sampling keyframe sequences per curve, beside piecewise slerp (a plain
# program: each round times every curve once, interleaved).
add_executable(attitude_bench_sequences bench_sequences.cpp)
target_link_libraries(attitude_bench_sequences PRIVATE attitude_math attitude_warnings)
set_target_properties(attitude_bench_sequences PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Proves only that the program runs every benchmark once; it asserts nothing
# about speed.
if(BUILD_TESTING OR ATTITUDE_BUILD_TESTS)
  add_test(NAME bench_math_smoke
    COMMAND attitude_bench_math --benchmark_min_time=0.001 --benchmark_filter=.)
  add_test(NAME bench_sequences_smoke
    COMMAND attitude_bench_sequences --rounds 1 --samples 1000 --keys 20)
  set_tests_properties(bench_math_smoke bench_sequences_smoke PROPERTIES LABELS "bench")
endif()
