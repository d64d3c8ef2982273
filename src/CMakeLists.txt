# stinr_core: everything that runs without Vulkan (core, io, cpu_ref, the CPU backend,
# operators, checks, built-in data). Shared, so the Vulkan plugin and the executables use one
# copy of it.
# The CPU reference: every cpu_ref/*.cpp (one per kernel op, the FFT and helpers), so a new op's
# CPU twin joins the build without an edit here.
file(GLOB STINR_CPU_REF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpu_ref/*.cpp)
add_library(stinr_core SHARED
  core/video.cpp core/version.cpp core/display.cpp core/fft_size.cpp core/json.cpp core/memory.cpp core/threads.cpp core/preprocess.cpp core/metrics.cpp
  io/image_io.cpp io/png_read.cpp io/png_write.cpp io/tiff_read.cpp io/npy.cpp io/video_read.cpp io/subprocess.cpp io/montage.cpp io/plot.cpp io/plot_draw.cpp io/plot_tracks.cpp io/dataset.cpp io/prepare_settings.cpp io/safe_output.cpp io/durable_file.cpp io/sealed_json.cpp io/sealed_json.cpp
  ${STINR_CPU_REF_SOURCES}
  backend/backend_checks.cpp backend/counting_backend.cpp backend/cpu_backend.cpp backend/select.cpp
  recon/operator.cpp recon/diffuser_model.cpp recon/weighted_operator.cpp recon/tv_prox.cpp recon/tv_gradient.cpp plan/plan.cpp recon/fista.cpp recon/admm.cpp recon/wiener.cpp inr/inr.cpp inr/inr_checks.cpp inr/inr_step.cpp inr/inr_loss.cpp inr/inr_motion_priors.cpp inr/inr_flops.cpp inr/mlp.cpp inr/encoding.cpp optim/adam.cpp inr/inr_config.cpp inr/output_range.cpp inr/motion_field.cpp udn/udn.cpp
  pipeline/history.cpp pipeline/baselines.cpp pipeline/udn_run.cpp pipeline/inr_run.cpp pipeline/inr_window.cpp pipeline/inr_services.cpp pipeline/inr_options.cpp pipeline/windows.cpp pipeline/result_check.cpp pipeline/reconstruct.cpp pipeline/option_names.cpp pipeline/option_table.cpp pipeline/result_json.cpp pipeline/method_step.cpp
  run/checkpoint_file.cpp run/checkpointed.cpp pipeline/tv_choice.cpp pipeline/space_time.cpp
  quality/cases.cpp quality/score.cpp quality/scene_bench.cpp quality/summary.cpp
  check/kernel_check.cpp check/kernel_cases.cpp check/cases_basic.cpp check/cases_tv.cpp check/cases_encoding.cpp check/cases_mlp.cpp check/cases_udn.cpp check/cases_fft.cpp check/adjoint_check.cpp check/gradient_check.cpp check/gradient_check_udn.cpp check/selftest.cpp
  sim/builtin.cpp sim/noise.cpp sim/scenes.cpp sim/procedural.cpp sim/simulate.cpp sim/optics.cpp)
target_include_directories(stinr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(stinr_core stinr_version)
get_filename_component(stinr_generated_dir ${STINR_VERSION_HEADER} DIRECTORY)
set_source_files_properties(core/version.cpp PROPERTIES INCLUDE_DIRECTORIES ${stinr_generated_dir})
# shaders/common/sincos_turns.glsl is compiled as C++ too (cpu_ref/encode.cpp cpu_ref/mlp.cpp cpu_ref/sum_partials.cpp cpu_ref/inr_output.cpp cpu_ref/adam.cpp): one source of sin/cos.
target_include_directories(stinr_core PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
if(STINR_OPENMP)
  find_package(OpenMP REQUIRED)
  target_link_libraries(stinr_core PRIVATE OpenMP::OpenMP_CXX)
  set_source_files_properties(core/threads.cpp PROPERTIES COMPILE_DEFINITIONS STINR_OPENMP=1)
endif()
target_link_libraries(stinr_core
  PUBLIC Threads::Threads
  PRIVATE TIFF::TIFF PNG::PNG ZLIB::ZLIB PkgConfig::CAIRO ${CMAKE_DL_LIBS})

# libstinr_vulkan.so: the Vulkan backend, loaded at run time (src/backend/select.cpp) so that
# stinr still starts, on the CPU backend, where no Vulkan loader is installed.
add_library(stinr_vulkan MODULE
  host/vk_check.cpp host/context.cpp host/float_controls.cpp host/spirv_modes.cpp host/pipelines.cpp host/vk_backend.cpp host/vk_memory.cpp host/vk_ops.cpp host/vkfft_plan.cpp
  host/plugin.cpp)
add_dependencies(stinr_vulkan stinr_shaders)
get_property(spirv_dir GLOBAL PROPERTY STINR_SPIRV_INCLUDE_DIR)
target_include_directories(stinr_vulkan PRIVATE ${spirv_dir})
target_include_directories(stinr_vulkan SYSTEM PRIVATE ${VKFFT_PATCHED_INCLUDE_DIR})
target_compile_definitions(stinr_vulkan PRIVATE VKFFT_BACKEND=0)
# VkFFT's single header is third-party code: do not drown our warnings in its own.
set_source_files_properties(host/vkfft_plan.cpp PROPERTIES COMPILE_OPTIONS "-w")
# The FFT passes pass 32-byte vectors between always-inlined helpers in both target clones.
set_source_files_properties(cpu_ref/fft_plan.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi")
# The encoding's sin/cos loops vectorise only where GCC may assume FP operations do not trap
# (its vector floor). -fno-trapping-math changes no value (no reassociation, no contraction:
# -ffp-contract=off still holds); the kernel check compares these bits with lavapipe's.
set_source_files_properties(cpu_ref/encode.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
# FGP's dual step vectorises only without errno for sqrt (a value of sqrt is the same either way).
set_source_files_properties(cpu_ref/fgp.cpp cpu_ref/fgp_st.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
target_link_libraries(stinr_vulkan PRIVATE stinr_core Vulkan::Vulkan
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits)
set_target_properties(stinr_vulkan PROPERTIES PREFIX "lib" OUTPUT_NAME stinr_vulkan)
