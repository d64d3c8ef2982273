#pragma once
// An INR run's checkpoint as one file of sections, each "NAME BYTES CRC32" and its bytes, after
// the line "stinr checkpoint 7":
//   options  the library's options of the run ("method inr", then "NAME VALUE" for every option
//            given, from the option table: numbers as C99 hex floats, exact), so a resume runs
//            the same options whoever resumes it (the command line, Python)
//   caller   lines the caller keeps for itself (the command line: its input files,
//            preprocessing and outputs as arguments; Python: nothing)
//   state    "key value" lines: the inputs' hash, the window being fitted, the optimiser's
//            counters and frame order, the divergence guard's best loss, the early stops' and
//            validation's state, the sums of the windows already done (floats as C99 hex, exact)
//   arrays   little-endian float32: parameters, Adam m, Adam v, the EMA (when on), the rendered
//            frames and motion fields of the windows already done, validation's best parameters
// A fista-st run's state and arrays sections hold its own (pipeline/baseline_checkpoint.hpp):
// the weight, the window being fitted, the guard's state, the sums, FISTA's counters; x, x_prev,
// z (and the prox's dual when it warm-starts) of that window and the frames of the windows done.
// and "end CRC32" of everything before it. Written in one step (write_file_durably: fsync, one
// rename), so a kill or power cut at any moment leaves the previous checkpoint or this one,
// whole. Reading checks every checksum, every count against the bytes there, and every value
// against its range before anything is sized by it; damage is BadInput naming the file.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/video.hpp"
#include "pipeline/baseline_checkpoint.hpp"
#include "pipeline/inr_checkpoint.hpp"
#include "pipeline/reconstruct.hpp"

namespace stinr::run {

using pipeline::InrCheckpoint;

// 2: the plateau test's state; 3: dense motion fields, validation; 4: the loss history; 5: the
// output ceiling; 6: one file with a checksum per section, written in one rename; 7: the
// library's options instead of the command line that started the run.
constexpr int kCheckpointFormat = 8;

struct CheckpointRecord {
  pipeline::Options options;        // method and the options given (the rest are defaults or the plan's)
  std::vector<std::string> caller;  // the caller's own lines
  InrCheckpoint state;              // the INR's
  // fista-st's (--method fista-st, or the plan's solver under --method inr): when set, the state
  // and arrays sections hold this instead (their "kind fista-st" line says so).
  std::optional<pipeline::BaselineCheckpoint> baseline;
};

std::string encode_checkpoint(const CheckpointRecord& r);
// BadInput naming `path` when the bytes are not a whole checkpoint of this format.
CheckpointRecord decode_checkpoint(const std::string& bytes, const std::string& path);

// The file: written durably (the old file or the new, whole), read with every check above.
void write_checkpoint_file(const std::string& path, const CheckpointRecord& r);
CheckpointRecord read_checkpoint_file(const std::string& path);
// True when the file at `path` starts as a stinr checkpoint (of any format).
bool is_checkpoint_file(const std::string& path);

// FNV-1a over float arrays (a caller's inputs as arrays): ties a checkpoint to its data.
uint64_t hash_videos(const std::vector<const Video*>& videos);

}  // namespace stinr::run
