find_package(doctest CONFIG REQUIRED)

add_executable(stinr_tests helpers.cpp test_kernels.cpp test_forward_model.cpp test_fft.cpp test_io.cpp test_metrics.cpp test_noise.cpp test_simulate.cpp test_tv.cpp test_fista.cpp test_admm.cpp test_encode.cpp test_inr.cpp test_inr_e2e.cpp test_plan.cpp test_motion_field.cpp test_memory.cpp test_spirv_modes.cpp test_udn_layers.cpp test_udn.cpp test_procedural.cpp test_inr_range.cpp test_quality.cpp test_safe_output.cpp test_options.cpp test_windows.cpp test_space_time.cpp
  ${PROJECT_SOURCE_DIR}/src/host/spirv_modes.cpp)
target_link_libraries(stinr_tests PRIVATE stinr_core doctest::doctest TIFF::TIFF Vulkan::Headers)
add_dependencies(stinr_tests stinr_vulkan)
# The embedded SPIR-V modules' names, compared with the op list and the kernel-check cases.
get_property(spirv_dir GLOBAL PROPERTY STINR_SPIRV_INCLUDE_DIR)
target_include_directories(stinr_tests PRIVATE ${spirv_dir})
target_compile_definitions(stinr_tests PRIVATE
  STINR_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  STINR_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  STINR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Under ctest: Vulkan validation layer and robust buffer access on, lavapipe's shader cache in
# the build tree (the first dispatch of each shader compiles it).
set(STINR_TEST_ENV
  "STINR_VALIDATION=1"
  "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa_shader_cache")

# One ctest entry per source file's tests, so a failure names its area.
foreach(suite kernels forward_model fft io metrics noise simulate tv fista admm encode inr inr_e2e plan motion_field memory spirv_modes udn_layers udn procedural inr_range quality safe_output options windows space_time)
  add_test(NAME ${suite} COMMAND stinr_tests --source-file=*test_${suite}.cpp)
  set_tests_properties(${suite} PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}")
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake)

# The Python module's tests, with the built module on PYTHONPATH; skipped (exit 77) when the
# module was not built (pybind11-dev or python3-dev missing) or numpy is absent.
if(TARGET stinr_python)
  add_test(NAME python_module COMMAND ${STINR_PYTHON_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
  set_tests_properties(python_module PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT
    "${STINR_TEST_ENV};PYTHONPATH=${STINR_PYTHON_DIR};STINR_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
  # pip install . into a fresh venv and cmake --install, each run from elsewhere.
  add_test(NAME python_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/test_install.sh ${PROJECT_SOURCE_DIR}
           ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_tmp)
  set_tests_properties(python_install PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}" PASS_REGULAR_EXPRESSION "test_install: passed")
else()
  add_test(NAME python_module COMMAND sh -c "echo 'skipped: no Python module (install pybind11-dev python3-dev python3-numpy)'; exit 77")
  set_tests_properties(python_module PROPERTIES SKIP_RETURN_CODE 77)
endif()
