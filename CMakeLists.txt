cmake_minimum_required(VERSION 3.22)
project(stinr VERSION 0.1.0 LANGUAGES C CXX)

# stinr: space-time implicit neural representations for lensless (DiffuserCam) video.
# Two backends share one algorithm layer: Vulkan compute (shaders/ + src/host/) and the CPU
# reference (src/cpu_ref/), which is also the CPU fallback.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STINR_BUILD_TESTS "Build the doctest suite" ${PROJECT_IS_TOP_LEVEL})
option(STINR_NATIVE "Tune the CPU backend for this machine (-march=native)" OFF)
# parallel_for on OpenMP (a static schedule over the same chunks) instead of stinr's own pool:
# the same bits either way; measured against each other in docs/architecture.md.
option(STINR_OPENMP "Run the CPU backend's parallel loops on OpenMP instead of stinr's thread pool" OFF)


# Bit-comparability contract: no fused multiply-add contraction and no fast-math anywhere, so
# the CPU reference performs exactly the operations written, in the order written.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off -fno-fast-math)
if(STINR_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
# Plots (io/plot.cpp): cairo, its antialiased lines and the system font (Debian: libcairo2-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(CLI11 CONFIG REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# The version and commit `stinr --version` and every run record report, refreshed at every build.
set(STINR_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/stinr_version.hpp)
add_custom_target(stinr_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${STINR_VERSION_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/StinrVersion.cmake
  BYPRODUCTS ${STINR_VERSION_HEADER}
  COMMENT "stinr version")

# Executables, libstinr_core.so and the libstinr_vulkan.so plugin side by side: stinr finds
# the plugin next to itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(StinrShaders)
include(PatchVkFFT)

stinr_patch_vkfft(VKFFT_PATCHED_INCLUDE_DIR)
file(GLOB STINR_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp)
stinr_add_shaders(stinr_shaders
  SOURCES ${STINR_SHADER_SOURCES}
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
  OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/spirv
  EMBED_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/stinr_spirv.hpp)

add_subdirectory(src)
add_subdirectory(tools/stinr)
add_subdirectory(python)
include(StinrInstall)

if(STINR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
