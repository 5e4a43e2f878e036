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

# Warnings as errors are for this project's own builds (tools/setup.sh, which
# the README and CI run, and the sanitizer build), not for a user's or a
# packager's: a newer compiler's new warning must not stop their build.
option(ATTITUDE_WERROR "Treat warnings as errors" OFF)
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
  # GCC 12 at -O3 (CMake's Release) reports std::string code inlined from
  # libstdc++ that is fine: -Wrestrict in operator+(const char*, string&&)
  # (GCC bug 105329) and -Wmaybe-uninitialized on the SSO buffer of a
  # temporary's string (GCC bug 105616). Both stay on at -O2 (RelWithDebInfo,
  # the build CI makes with -Werror), where GCC 12 reports neither falsely.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<CONFIG:Release>>:-Wno-restrict -Wno-maybe-uninitialized>
  $<$<BOOL:${ATTITUDE_WERROR}>:-Werror>)

include(GNUInstallDirs)
# Where an installed copy finds its data, relative to its executable
# (cli/data_folder.cpp): PREFIX/share/attitude from PREFIX/bin, whatever PREFIX.
set(ATTITUDE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/attitude)
file(RELATIVE_PATH ATTITUDE_DATA_FROM_BIN
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${ATTITUDE_INSTALL_DATADIR})
# And its video writer, the module attitude-media.so (media/animation.hpp).
set(ATTITUDE_INSTALL_MODULEDIR lib/attitude)
file(RELATIVE_PATH ATTITUDE_MEDIA_MODULE_FROM_BIN
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${ATTITUDE_INSTALL_MODULEDIR})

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

# ---- install and package ----
# cmake --install BUILD [--prefix P]: P/bin/attitude; P/lib/attitude/attitude-media.so
# (the video writer, opened at run time); P/share/attitude (the
# aircraft, the presets, an example golden suite copied from tests/golden);
# P/share/doc/attitude (the README, docs/). Shaders are compiled into the
# program. cpack -G DEB (in BUILD) makes attitude_VERSION_ARCH.deb, its
# dependencies found by dpkg-shlibdeps; tests/package checks both.
install(TARGETS attitude RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS attitude_media_module LIBRARY DESTINATION ${ATTITUDE_INSTALL_MODULEDIR})
install(FILES assets/aircraft.glb DESTINATION ${ATTITUDE_INSTALL_DATADIR})
install(DIRECTORY assets/scenarios DESTINATION ${ATTITUDE_INSTALL_DATADIR} FILES_MATCHING PATTERN "*.json")
set(ATTITUDE_EXAMPLE_GOLDENS gimbal-lock all-methods filmstrip)
foreach(name IN LISTS ATTITUDE_EXAMPLE_GOLDENS)
  foreach(backend gl vulkan)
    install(FILES tests/golden/${name}.${backend}.png tests/golden/${name}.${backend}.driver.json
            DESTINATION ${ATTITUDE_INSTALL_DATADIR}/examples/golden)
  endforeach()
  install(FILES tests/golden/${name}.json DESTINATION ${ATTITUDE_INSTALL_DATADIR}/examples/golden)
endforeach()
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_PACKAGE_NAME attitude)
set(CPACK_PACKAGE_VENDOR "the attitude project")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "attitude maintainers <attitude@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)  # the RelWithDebInfo program is ~65 MB with its debug info
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The program opens these with dlopen (no link-time dependency for
# dpkg-shlibdeps to see): the Vulkan loader and lavapipe, OSMesa, EGL.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libvulkan1, mesa-vulkan-drivers, libosmesa6, libegl1")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Loads a glTF aircraft and shows the orientations between two keys\n interpolated five ways, in a window or headless, with golden-image tests.")
include(CPack)
