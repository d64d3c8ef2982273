// libFuzzer target for the checkpoint reader: each input is written as OUT.checkpoint/
// checkpoint.bin and read back as `reconstruct --resume OUT` reads it (its options, its caller's
// arguments and its state). The reader may refuse the input (BadInput naming the file), never crash, hang,
// allocate far beyond the file's size, or accept values a run cannot write. Built and run by
// tools/fuzz/run.sh.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "checkpoint.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string out = "/tmp/stinr_fuzz_ck_" + std::to_string(getpid());
  std::filesystem::create_directories(out + ".checkpoint");
  FILE* f = std::fopen((out + ".checkpoint/checkpoint.bin").c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const stinr::run::CheckpointRecord r = stinr::cli::read_checkpoint(out);
    const stinr::cli::InrCheckpoint& c = r.state;
    // What was accepted is what a run can write.
    const auto& s = c.state;
    if (s.k < 0 || c.holdout_step < 0 || c.holdout_step > s.k || c.plateau_step > s.k || !(s.lr_scale > 0) ||
        s.lr_scale > 1 || s.params.empty() || s.adam.m.size() != s.params.size() || s.order_pos > s.order.size() ||
        !std::isfinite(c.output_scale) || c.output_scale <= 0) {
      std::fprintf(stderr, "fuzz_checkpoint: accepted a state no run writes\n");
      std::abort();
    }
  } catch (const stinr::Error& e) {
    if (e.kind() != stinr::ErrorKind::BadInput) std::abort();
  }
  return 0;
}
