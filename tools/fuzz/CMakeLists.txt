# The libFuzzer targets, built with clang (fuzzer + AddressSanitizer) as a project of their own:
# stinr's build (tests/cli/cli_tests.cmake) adds it as an external project where clang++ is
# installed, so the instrumented builds are made once at build time, incrementally, and
# tools/fuzz/run.sh only runs them.
#   STINR_ROOT  the source tree; STINR_CORE  the libstinr_core.so the CLI targets link against
cmake_minimum_required(VERSION 3.22)
project(stinr_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Checks of a checksum the fuzzer cannot forge (a PNG chunk's CRC) are skipped, so its inputs
# reach the decoders behind them (the convention libpng and others use for fuzz builds).
add_compile_options(-O1 -g -fsanitize=fuzzer,address -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
include_directories(${STINR_ROOT}/src)

find_package(TIFF REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)

# The image loaders, compiled here so they are instrumented.
set(src ${STINR_ROOT}/src)
add_executable(fuzz_loaders ${STINR_ROOT}/tools/fuzz/fuzz_loaders.cpp
  ${src}/io/image_io.cpp ${src}/io/png_read.cpp ${src}/io/png_write.cpp ${src}/io/tiff_read.cpp ${src}/io/npy.cpp
  ${src}/io/video_read.cpp ${src}/io/subprocess.cpp ${src}/io/safe_output.cpp ${src}/io/durable_file.cpp
  ${src}/core/video.cpp ${src}/core/json.cpp ${src}/core/memory.cpp ${src}/core/threads.cpp)
find_package(Threads REQUIRED)
target_link_libraries(fuzz_loaders PRIVATE TIFF::TIFF PNG::PNG ZLIB::ZLIB Threads::Threads)
target_link_options(fuzz_loaders PRIVATE -fsanitize=fuzzer,address)

# The whole CLI (tools/stinr but its main) and the library's checkpoint reader, instrumented,
# against the library stinr built.
file(GLOB cli_sources ${STINR_ROOT}/tools/stinr/*.cpp)
list(FILTER cli_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(fuzz_cli OBJECT ${cli_sources} ${src}/run/checkpoint_file.cpp)
target_include_directories(fuzz_cli PRIVATE ${STINR_ROOT}/tools/stinr)
foreach(t fuzz_options fuzz_checkpoint)
  add_executable(${t} ${STINR_ROOT}/tools/fuzz/${t}.cpp $<TARGET_OBJECTS:fuzz_cli>)
  target_include_directories(${t} PRIVATE ${STINR_ROOT}/tools/stinr)
  target_link_libraries(${t} PRIVATE ${STINR_CORE} dl)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address)
  get_filename_component(core_dir ${STINR_CORE} DIRECTORY)
  set_target_properties(${t} PROPERTIES BUILD_RPATH ${core_dir})
endforeach()
