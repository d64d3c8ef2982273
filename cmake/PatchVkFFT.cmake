# VkFFT 1.2.26 (Debian libvkfft-dev) fills glslang's glslang_resource_t by position and lacks
# the nine mesh/task "_ext" limits that glslang 12 added after max_mesh_view_count_nv, so the
# brace initialiser no longer compiles (upstream VkFFT issue 81). We copy the system header
# into the build tree and insert those initialisers; the system header is never edited and no
# copy of VkFFT is committed.
function(stinr_patch_vkfft out_include_dir)
  find_file(VKFFT_HEADER vkFFT.h PATHS /usr/include /usr/local/include REQUIRED)
  set(dir ${CMAKE_BINARY_DIR}/vkfft_patched)
  set(out ${dir}/vkFFT.h)
  file(READ ${VKFFT_HEADER} text)
  set(anchor "/* .maxMeshViewCountNV = */ 4,")
  string(FIND "${text}" "${anchor}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "PatchVkFFT: '${anchor}' not found in ${VKFFT_HEADER}; "
                        "this VkFFT version needs a different patch")
  endif()
  # glslang's own defaults for these limits (glslang/ResourceLimits.cpp).
  set(extra "${anchor}\n\t\t\t\t/* max_mesh_output_vertices_ext */ 256,\n\t\t\t\t/* max_mesh_output_primitives_ext */ 256,\n\t\t\t\t/* max_mesh_work_group_size_x_ext */ 128,\n\t\t\t\t/* max_mesh_work_group_size_y_ext */ 128,\n\t\t\t\t/* max_mesh_work_group_size_z_ext */ 128,\n\t\t\t\t/* max_task_work_group_size_x_ext */ 128,\n\t\t\t\t/* max_task_work_group_size_y_ext */ 128,\n\t\t\t\t/* max_task_work_group_size_z_ext */ 128,\n\t\t\t\t/* max_mesh_view_count_ext */ 4,")
  string(REPLACE "${anchor}" "${extra}" text "${text}")
  file(MAKE_DIRECTORY ${dir})
  file(WRITE ${out}.tmp "${text}")
  file(COPY_FILE ${out}.tmp ${out} ONLY_IF_DIFFERENT)
  file(REMOVE ${out}.tmp)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VKFFT_HEADER})
  set(${out_include_dir} ${dir} PARENT_SCOPE)
endfunction()
