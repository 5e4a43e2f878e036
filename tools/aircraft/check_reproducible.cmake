# Regenerates the aircraft into the build tree and demands the very bytes that
# are committed in assets/aircraft.glb.
#
#   cmake -DGENERATOR=... -DOUT=... -DEXPECTED=... -P check_reproducible.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var GENERATOR OUT EXPECTED)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_reproducible.cmake: -D${var}=... is required")
  endif()
endforeach()
execute_process(COMMAND "${GENERATOR}" "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the aircraft generator failed (exit status ${rc})")
endif()
if(NOT EXISTS "${EXPECTED}")
  message(FATAL_ERROR "${EXPECTED} is missing. Generate it with:\n  ${GENERATOR} ${EXPECTED}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${OUT}" "${EXPECTED}" RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  file(SIZE "${OUT}" new_size)
  file(SIZE "${EXPECTED}" old_size)
  file(SHA256 "${OUT}" new_hash)
  file(SHA256 "${EXPECTED}" old_hash)
  message(FATAL_ERROR
    "the generator's output differs from the committed model:\n"
    "  generated ${OUT}: ${new_size} bytes, sha256 ${new_hash}\n"
    "  committed ${EXPECTED}: ${old_size} bytes, sha256 ${old_hash}\n"
    "If the change to tools/aircraft/make_aircraft.cpp is intended, rerun the generator and commit the result:\n"
    "  ${GENERATOR} ${EXPECTED}\n"
    "(or: cmake --build <build-dir> --target regenerate_aircraft)")
endif()
message(STATUS "the generator reproduces ${EXPECTED} byte for byte")
