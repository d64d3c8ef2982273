#pragma once
// The summary of a whole video that lets a shard read only its own frames
// (pipeline::VideoSummary), as a file: `reconstruct --check-only --summary-out FILE` writes it,
// `reconstruct --shard K/N --summary FILE` reads it. Every number is exact (C99 hex floats), the
// plan whole, beside the inputs' checksums the shards record as theirs.
#include <cstdint>
#include <string>
#include <vector>

#include "core/json.hpp"
#include "pipeline/reconstruct.hpp"

namespace stinr::cli {

struct SummaryFile {
  pipeline::VideoSummary summary;
  Json inputs = Json::object();  // as input_checksums: key -> {path, fnv1a64}
  // Each prepared frame's FNV-1a 64 (run::hash_videos of it): a shard checks the frames it read
  // against them, so a summary of other data or other preprocessing is refused.
  std::vector<uint64_t> frame_checksums;
  Json options = Json::object();  // the method's options it was made with (name -> text), the method included
};
// The frames' checksums as SummaryFile keeps them.
std::vector<uint64_t> frame_checksums(const Video& meas);

std::string summary_text(const SummaryFile& s);
// BadInput naming the file and the key when it is not one, or damaged.
SummaryFile read_summary(const std::string& path);

}  // namespace stinr::cli
