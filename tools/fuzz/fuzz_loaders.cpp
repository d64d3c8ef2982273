// libFuzzer target for the image loaders (PNG, TIFF, .npy): each input is written to a file
// named by its first byte's choice of extension and read back with read_image. A loader may
// refuse the input (BadInput), never crash, hang or allocate far beyond the file's size.
// Built and run by tools/fuzz/run.sh with Debian's clang (-fsanitize=fuzzer,address).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "io/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* exts[] = {".npy", ".png", ".tif"};
  const std::string path = "/tmp/stinr_fuzz_" + std::to_string(getpid()) + exts[data[0] % 3];
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    stinr::Video v = stinr::read_image(path);
    (void)v;
  } catch (const stinr::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
