cmake_minimum_required(VERSION 3.25)
project(attitude VERSION 0.1.0
        DESCRIPTION "See, teach and test 3D orientation interpolation"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ATTITUDE_WERROR "Treat warnings as errors" ON)
option(ATTITUDE_BUILD_TESTS "Build the tests" ON)
option(ATTITUDE_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(ATTITUDE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ATTITUDE_FUZZ "Build the libFuzzer target tests/fuzz (clang only)" OFF)

# tools/check-sanitizers.sh configures build-asan with ATTITUDE_SANITIZE and
# build-fuzz with ATTITUDE_FUZZ. Both apply to every target, so that the
# libraries the tests and the fuzzer call are instrumented too.
if(ATTITUDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
endif()
if(ATTITUDE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ATTITUDE_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; tests/fuzz links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# One place for the warning set; every target of ours links it.
add_library(attitude_warnings INTERFACE)
target_compile_options(attitude_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wdouble-promotion
  -Wimplicit-fallthrough -Wformat=2
  $<$<BOOL:${ATTITUDE_WERROR}>:-Werror>)

add_subdirectory(src)

if(ATTITUDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The program that writes assets/aircraft.glb, and the checks on what it writes.
add_subdirectory(tools/aircraft)

if(ATTITUDE_BUILD_BENCHMARKS)
  add_subdirectory(tools/bench)
endif()
