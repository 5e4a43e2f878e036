# cmake -DIN=src.vert -DOUT=out.glsl -DDIR=shaders -P expand_glsl_includes.cmake
# OpenGL drivers take no #include: paste each included file in place (one
# level, which is all the shaders use) and drop the include extension line.
file(READ "${IN}" text)
string(REGEX REPLACE "#extension GL_GOOGLE_include_directive[^\n]*\n" "" text "${text}")
string(REGEX MATCHALL "#include \"[^\"]+\"" includes "${text}")
foreach(inc IN LISTS includes)
  string(REGEX REPLACE "#include \"([^\"]+)\"" "\\1" name "${inc}")
  file(READ "${DIR}/${name}" body)
  string(REPLACE "${inc}" "${body}" text "${text}")
endforeach()
file(WRITE "${OUT}" "${text}")
