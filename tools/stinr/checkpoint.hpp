#pragma once
// Checkpoints of an INR run (reconstruct --method inr), in OUT.checkpoint/checkpoint.bin, one
// file of sections, each "NAME BYTES CRC32" and its bytes, after the line "stinr checkpoint 6":
//   args     the reconstruct command line it was started with, one argument per line
//   state    "key value" lines: the inputs' hash, the window being fitted, the optimiser's
//            counters and frame order, the divergence guard's best loss, the early stops' and
//            validation's state, the sums of the windows already done (floats as C99 hex, exact)
//   arrays   little-endian float32: parameters, Adam m, Adam v, the EMA (when on), the rendered
//            frames and motion fields of the windows already done, validation's best parameters
// and "end CRC32" of everything before it. Written in one step (write_file_durably: fsync, one
// rename), so a kill or power cut at any moment leaves the previous checkpoint or this one,
// whole. Reading checks every checksum, every count against the bytes there, and every value
// against its range before anything is sized by it; damage is BadInput naming the file. A
// run killed and resumed ends bit-identical to one never interrupted (tests/cli/robustness.sh).
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/inr_checkpoint.hpp"

namespace stinr::cli {

using pipeline::InrCheckpoint;

std::string checkpoint_dir(const std::string& out);
// What a checkpoint folder's kMarker names as its maker.
inline constexpr const char* kCheckpointMaker = "stinr reconstruct checkpoint";

// Before an INR run that writes `out` (not a resume): OUT.checkpoint must be absent, empty, or
// stinr's own checkpoint folder, and a checkpoint of an earlier run in it (one --resume could
// continue) is discarded only with force; anything else stinr did not make there is replaced
// only with force, and a file of that name never. BadInput naming the folder and the way out.
void plan_checkpoint(const std::string& out, const std::vector<std::string>& inputs, bool force);
// Removes checkpoint.bin.part-PID files of dead processes from OUT.checkpoint (a run killed
// while writing its checkpoint leaves one).
void clean_checkpoint_temporaries(const std::string& out);
// After a complete run: removes OUT.checkpoint when it is stinr's own checkpoint folder (never
// anything else that sits there).
void remove_checkpoint(const std::string& out);

// FNV-1a over the bytes of every input file (a folder: every file in it, sorted by name).
uint64_t hash_inputs(const std::vector<std::string>& paths);

void write_checkpoint(const std::string& out, const std::vector<std::string>& args, const InrCheckpoint& c);
// Reads what write_checkpoint wrote; BadInput naming the file when it is missing or damaged.
InrCheckpoint read_checkpoint(const std::string& out);
std::vector<std::string> read_checkpoint_args(const std::string& out);

// `reconstruct --resume DIR [--device D]` (the arguments after the program's name): `parse` is
// the command line the checkpoint was made with, plus --device D and --resume DIR; `recorded`
// is what later checkpoints of the resumed run record (without an overridden --device). BadInput
// when any other option is given.
struct ResumeCommandLine {
  std::vector<std::string> parse, recorded;
};
ResumeCommandLine resume_command_line(const std::vector<std::string>& given);

// Little-endian float32, as they are in memory (parameters.f32 of an INR output).
void write_floats(const std::string& path, const std::vector<float>& v);

}  // namespace stinr::cli
