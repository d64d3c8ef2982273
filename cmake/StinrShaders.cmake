# stinr_add_shaders(target SOURCES a.comp ... INCLUDE_DIR dir OUTPUT_DIR dir EMBED_HEADER file)
# Compiles each compute shader to SPIR-V in the build tree with glslangValidator, tracking
# #include dependencies through a depfile, then embeds all modules into one generated header
# (a table name -> words) so the binary needs no shader files at run time. Nothing generated
# lands in the source tree.
function(stinr_add_shaders target)
  cmake_parse_arguments(A "" "INCLUDE_DIR;OUTPUT_DIR;EMBED_HEADER" "SOURCES" ${ARGN})
  file(MAKE_DIRECTORY ${A_OUTPUT_DIR})
  set(spvs)
  foreach(src ${A_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    set(spv ${A_OUTPUT_DIR}/${name}.spv)
    set(dep ${A_OUTPUT_DIR}/${name}.d)
    add_custom_command(
      OUTPUT ${spv}
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 -I${A_INCLUDE_DIR}
              --depfile ${dep} -o ${spv} ${src}
      DEPENDS ${src}
      DEPFILE ${dep}
      COMMENT "glslang: ${name}.comp -> SPIR-V"
      VERBATIM)
    list(APPEND spvs ${spv})
  endforeach()
  add_custom_command(
    OUTPUT ${A_EMBED_HEADER}
    COMMAND ${CMAKE_COMMAND} -DOUT=${A_EMBED_HEADER} "-DSPVS=${spvs}"
            -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/EmbedSpirv.cmake
    DEPENDS ${spvs} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/EmbedSpirv.cmake
    COMMENT "Embedding SPIR-V into ${A_EMBED_HEADER}"
    VERBATIM)
  add_custom_target(${target} DEPENDS ${A_EMBED_HEADER})
  get_filename_component(hdir ${A_EMBED_HEADER} DIRECTORY)
  set_property(GLOBAL PROPERTY STINR_SPIRV_INCLUDE_DIR ${hdir})
endfunction()
