#pragma once
// The command line's checkpoints of an INR run (reconstruct --method inr): the file
// (run/checkpoint_file.hpp: the library's options, the command line's own arguments, the state)
// in OUT.checkpoint/checkpoint.bin, the folder beside the output it belongs to, and resume. A run
// killed and resumed ends bit-identical to one never interrupted (tests/cli/robustness.sh).
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/inr_checkpoint.hpp"
#include "run/checkpoint_file.hpp"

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

void write_checkpoint(const std::string& out, const run::CheckpointRecord& r);
// Reads what write_checkpoint wrote; BadInput naming the file when it is missing or damaged.
run::CheckpointRecord read_checkpoint(const std::string& out);
// The arguments of a command line without the methods' options (those of the option table, and
// their values): what a checkpoint keeps as its caller's, beside the library's options.
std::vector<std::string> caller_args(const std::vector<std::string>& args);

// `reconstruct --resume DIR [--device D]` (the arguments after the program's name): `parse` is
// the checkpoint's caller arguments (the command line without the methods' options, which come
// from the checkpoint's options), plus --device D and --resume DIR; `recorded`
// is what later checkpoints of the resumed run record (without an overridden --device). BadInput
// when any other option is given.
struct ResumeCommandLine {
  std::vector<std::string> parse, recorded;
};
ResumeCommandLine resume_command_line(const std::vector<std::string>& given);

// Little-endian float32, as they are in memory (parameters.f32 of an INR output).
void write_floats(const std::string& path, const std::vector<float>& v);

}  // namespace stinr::cli
