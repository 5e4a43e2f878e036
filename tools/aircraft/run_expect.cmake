# Runs a command and passes only if it exits with the expected status, so a
# test can demand "exit 1 exactly" (WILL_FAIL would also accept a crash or a
# usage error). Its output is printed either way.
#
#   cmake -DEXPECT=N [-DWHAT=text] -P run_expect.cmake -- PROGRAM [ARG...]
cmake_minimum_required(VERSION 3.25)
set(cmd)
set(seen_separator FALSE)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE ${last})
  if(seen_separator)
    list(APPEND cmd "${CMAKE_ARGV${i}}")
  elseif(CMAKE_ARGV${i} STREQUAL "--")
    set(seen_separator TRUE)
  endif()
endforeach()
if(NOT DEFINED EXPECT OR NOT cmd)
  message(FATAL_ERROR "usage: cmake -DEXPECT=N -P run_expect.cmake -- PROGRAM [ARG...]")
endif()
list(GET cmd 0 program)
if(NOT program OR program MATCHES "-NOTFOUND$")
  message(FATAL_ERROR "${WHAT}: the program is not installed (${program}); run tools/setup.sh")
endif()
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc)
if(NOT rc STREQUAL "${EXPECT}")
  message(FATAL_ERROR "${WHAT}: expected exit status ${EXPECT}, got ${rc}")
endif()
message(STATUS "${WHAT}: exit status ${rc}, as expected")
