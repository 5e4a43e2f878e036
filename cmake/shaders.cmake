# Shaders: GLSL sources in shaders/, compiled and validated by glslang at build
# time into the build tree, then embedded in the program.
#   - Vulkan: glslangValidator -V to SPIR-V (target Vulkan 1.1), VULKAN defined
#   - OpenGL: includes pasted in, then validated by glslangValidator as GLSL 450
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

function(attitude_embed_shaders target)
  set(src_dir ${PROJECT_SOURCE_DIR}/shaders)
  set(out_dir ${CMAKE_BINARY_DIR}/shaders)
  file(MAKE_DIRECTORY ${out_dir})
  set(outputs)
  foreach(name IN LISTS ARGN)
    set(src ${src_dir}/${name})
    get_filename_component(ext ${name} LAST_EXT)
    string(SUBSTRING "${ext}" 1 -1 stage)
    add_custom_command(
      OUTPUT ${out_dir}/${name}.spv ${out_dir}/${name}.gl.glsl
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 -I${src_dir} -o ${out_dir}/${name}.spv ${src}
      COMMAND ${CMAKE_COMMAND} -DIN=${src} -DOUT=${out_dir}/${name}.gl.glsl -DDIR=${src_dir}
              -P ${PROJECT_SOURCE_DIR}/cmake/expand_glsl_includes.cmake
      COMMAND ${GLSLANG_VALIDATOR} ${out_dir}/${name}.gl.glsl -S ${stage}
      DEPENDS ${src} ${src_dir}/pipeline.glsl ${PROJECT_SOURCE_DIR}/cmake/expand_glsl_includes.cmake
      COMMENT "glslang: ${name} to SPIR-V and validated GLSL"
      VERBATIM)
    list(APPEND outputs ${out_dir}/${name}.spv ${out_dir}/${name}.gl.glsl)
  endforeach()
  set(embedded ${CMAKE_BINARY_DIR}/generated/shaders_embedded.cpp)
  add_custom_command(
    OUTPUT ${embedded}
    COMMAND ${CMAKE_COMMAND} -DOUT=${embedded} "-DNAMES=${ARGN}" -DDIR=${out_dir}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${outputs} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    COMMENT "Embedding shaders"
    VERBATIM)
  target_sources(${target} PRIVATE ${embedded})
endfunction()
