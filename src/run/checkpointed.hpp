#pragma once
// reconstruct() with checkpoints and resume, for callers that hold their inputs as arrays (the
// Python module): the INR's state written to one checkpoint file every so many steps and when
// interrupted, and a later call continuing from it, ending bit-identical to a run never
// interrupted. The file is never one the caller had: an existing path is refused unless it is a
// stinr checkpoint being resumed; it is removed when the run completes.
#include <cstdint>
#include <optional>
#include <string>

#include "backend/backend.hpp"
#include "pipeline/reconstruct.hpp"

namespace stinr::run {

struct CheckpointSpec {
  std::string path;         // the checkpoint file ("" : no checkpoints)
  std::optional<int> every; // steps between checkpoints (0: never); none: about every `seconds` of work
  double seconds = 60;
  bool resume = false;      // continue from `path`: its options replace the method's options given
  uint64_t inputs_hash = 0; // of the inputs (hash_videos): a resume refuses other data
};

// BadInput (naming the path) before any work: a checkpoint needs the INR; without resume the
// path must not exist; with resume it must hold a checkpoint of this method and these inputs.
// `o`'s method options become the checkpoint's on resume.
void plan_checkpoint_file(const CheckpointSpec& c, pipeline::Options& o);

// plan_checkpoint_file, then pipeline::reconstruct with the checkpoint hooks set. An interrupt
// leaves the checkpoint (InrInterrupted is rethrown); a checkpoint that cannot be written is noted
// once through the observer and the run goes on.
pipeline::Result reconstruct_checkpointed(Backend& be, const Video& psf, const Video& meas, pipeline::Options o,
                                          const CheckpointSpec& c, const pipeline::Observer& obs = {});

}  // namespace stinr::run
