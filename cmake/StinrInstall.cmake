# Install rules. The default components: the command line into PREFIX/bin and its libraries
# (libstinr_core.so, the libstinr_vulkan.so plugin it loads from beside itself) into PREFIX/lib,
# found by RUNPATH relative to each file, so the tree can move. The `python` component (not in
# a plain install; setup.py installs it into a wheel): the module at PREFIX and its libraries
# in PREFIX/stinr.libs, again by relative RUNPATH.
set_target_properties(stinr PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
set_target_properties(stinr_vulkan PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS stinr RUNTIME DESTINATION bin COMPONENT cli)
install(TARGETS stinr_core stinr_vulkan LIBRARY DESTINATION lib COMPONENT cli)
if(TARGET stinr_python)
  set_target_properties(stinr_python PROPERTIES INSTALL_RPATH "$ORIGIN/stinr.libs")
  install(TARGETS stinr_python LIBRARY DESTINATION . COMPONENT python EXCLUDE_FROM_ALL)
  install(TARGETS stinr_core stinr_vulkan LIBRARY DESTINATION stinr.libs COMPONENT python EXCLUDE_FROM_ALL)
endif()
